//! Spec → validated [`Robot`]: every check of a robot file or a robot built in code.

use linalg::{DAffine3, DMat3, DVec3, mat3_from_rows};

use crate::principal;
pub use crate::principal::symmetric_eigenvalues;
use crate::spec::{CoulombSpec, InertiaSpec, JointSpec, RobotSpec};
use crate::{Drive, Joint, JointType, LinkInertia, Location, ModelError, ModelWarning, Robot};

fn finite(at: Location, field: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() { Ok(value) } else { Err(ModelError::NonFinite { at, field, value }) }
}

/// A name without control characters ([`ModelError::ControlCharacter`]).
fn plain_name(at: Location, field: &'static str, name: &str) -> Result<(), ModelError> {
    match name.chars().find(|c| c.is_control()) {
        Some(c) => Err(ModelError::ControlCharacter { at, field, name: name.to_string(), code: c.into() }),
        None => Ok(()),
    }
}

fn fixed<const N: usize>(at: Location, field: &'static str, v: &[f64]) -> Result<[f64; N], ModelError> {
    if v.len() != N {
        return Err(ModelError::WrongLength { at, field, expected: N, got: v.len() });
    }
    let mut out = [0.0; N];
    for (o, &x) in out.iter_mut().zip(v) {
        *o = finite(at, field, x)?;
    }
    Ok(out)
}

fn non_negative(at: Location, field: &'static str, value: f64) -> Result<f64, ModelError> {
    let v = finite(at, field, value)?;
    if v < 0.0 {
        return Err(ModelError::InvalidParameter { at, field, value: v, reason: "must be >= 0" });
    }
    Ok(v)
}

fn coulomb(at: Location, field: &'static str, c: &CoulombSpec) -> Result<[f64; 2], ModelError> {
    let pair = match c {
        CoulombSpec::Symmetric(v) => {
            let v = non_negative(at, field, *v)?;
            [v, -v]
        }
        CoulombSpec::Pair(p) => fixed::<2>(at, field, p)?,
    };
    if pair[0] < 0.0 {
        return Err(ModelError::InvalidParameter { at, field, value: pair[0], reason: "Tc+ must be >= 0" });
    }
    if pair[1] > 0.0 {
        return Err(ModelError::InvalidParameter { at, field, value: pair[1], reason: "Tc- must be <= 0" });
    }
    Ok(pair)
}

fn matrix<const R: usize, const C: usize>(
    at: Location,
    field: &'static str,
    rows: &[Vec<f64>],
) -> Result<[[f64; C]; R], ModelError> {
    if rows.len() != R {
        return Err(ModelError::WrongLength { at, field, expected: R, got: rows.len() });
    }
    let mut out = [[0.0; C]; R];
    for (o, r) in out.iter_mut().zip(rows) {
        *o = fixed::<C>(at, field, r)?;
    }
    Ok(out)
}

/// Principal moments down to −`PRINCIPAL_MOMENT_TOLERANCE` × the largest one are accepted as
/// rounding of a positive semi-definite inertia; the triangle-inequality warning allows the
/// same relative slack.
///
/// 1e-10: far above what exact data carries (an inertia written with 17 significant digits, or
/// rotated in f64, is off by a few ε ≈ 1e-16 relative, and the principal moments are computed
/// to a few ε more), above data printed with 11 significant digits and the 1e-12 asymmetry the
/// symmetry check accepts, and far below anything physical: a moment of −1e-6 × the largest is
/// refused.
pub(crate) const PRINCIPAL_MOMENT_TOLERANCE: f64 = 1e-10;

/// A link inertia: a diagonal or a 3×3 matrix, symmetric to 1e-12 × its largest entry, whose
/// principal moments λ₁ ≤ λ₂ ≤ λ₃ (accurate eigenvalues, [`principal::symmetric_eigen`]) have
/// λ₁ ≥ −1e-10·λ₃ ([`PRINCIPAL_MOMENT_TOLERANCE`]); a [`ModelWarning::TriangleInequality`] when
/// λ₃ > λ₁ + λ₂ + 1e-10·λ₃.
fn inertia(at: Location, spec: &InertiaSpec, warnings: &mut Vec<ModelWarning>) -> Result<DMat3, ModelError> {
    let rows = match spec {
        InertiaSpec::Diagonal(d) => {
            let d = fixed::<3>(at, "inertia", d)?;
            [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
        }
        InertiaSpec::Matrix(m) => matrix::<3, 3>(at, "inertia", m)?,
    };
    let scale = rows.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    for r in 0..3 {
        for c in r + 1..3 {
            let (upper, lower) = (rows[r][c], rows[c][r]);
            if (upper - lower).abs() > 1e-12 * scale.max(1e-300) {
                return Err(ModelError::InertiaNotSymmetric { at, row: r, col: c, upper, lower });
            }
        }
    }
    let m = mat3_from_rows(&rows);
    // accurate principal moments (Jacobi, a few ε·‖I‖ even for repeated moments): Smith's
    // closed form is off by ~√ε near a repeated moment and refused valid inertias
    let ev = principal::symmetric_eigen(&rows).values;
    // (an overflowed largest moment, ∞ for entries near f64::MAX, must not make tol ∞)
    let tol = PRINCIPAL_MOMENT_TOLERANCE * ev[2].clamp(0.0, f64::MAX);
    if ev[0] < -tol {
        return Err(ModelError::InertiaNotPositiveSemidefinite { at, eigenvalue: ev[0] });
    }
    if ev[2] > ev[0] + ev[1] + tol
        && let Location::Joint(joint) = at
    {
        warnings.push(ModelWarning::TriangleInequality { joint, principal_moments: ev });
    }
    Ok(m)
}

fn rigid_transform(field: &'static str, rows: &Option<Vec<Vec<f64>>>) -> Result<DAffine3, ModelError> {
    let Some(rows) = rows else { return Ok(DAffine3::IDENTITY) };
    let m = matrix::<4, 4>(Location::Robot, field, rows)?;
    if m[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(ModelError::NotRigidTransform { field, reason: "last row must be [0, 0, 0, 1]" });
    }
    let t = linalg::rows_to_affine(&m);
    let r = t.matrix3;
    let rtr = r.transpose() * r;
    let err = (rtr - DMat3::IDENTITY).to_cols_array().iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if err > 1e-9 {
        return Err(ModelError::NotRigidTransform { field, reason: "rotation part is not orthonormal" });
    }
    if r.determinant() < 0.0 {
        return Err(ModelError::NotRigidTransform { field, reason: "rotation part is a reflection (det < 0)" });
    }
    Ok(t)
}

fn joint(i: usize, s: &JointSpec, warnings: &mut Vec<ModelWarning>) -> Result<Joint, ModelError> {
    let at = Location::Joint(i);
    let a = finite(at, "a", s.a)?;
    let alpha = finite(at, "alpha", s.alpha)?;
    let d = finite(at, "d", s.d)?;
    let theta = finite(at, "theta", s.theta)?;
    let offset = finite(at, "offset", s.offset)?;
    match s.kind {
        JointType::Revolute if theta != 0.0 => {
            return Err(ModelError::InvalidParameter {
                at,
                field: "theta",
                value: theta,
                reason: "the angle of a revolute joint is q + offset: put a constant angle in `offset`",
            });
        }
        JointType::Prismatic if d != 0.0 => {
            return Err(ModelError::InvalidParameter {
                at,
                field: "d",
                value: d,
                reason: "the length of a prismatic joint is q + offset: put a constant length in `offset`",
            });
        }
        _ => {}
    }
    let qlim = match &s.qlim {
        None => None,
        Some(v) => {
            let [min, max] = fixed::<2>(at, "qlim", v)?;
            if min > max {
                return Err(ModelError::InvalidLimits { at, min, max });
            }
            Some([min, max])
        }
    };
    let positive = |field: &'static str, v: Option<f64>| -> Result<Option<f64>, ModelError> {
        match v {
            Some(x) if finite(at, field, x)? <= 0.0 => {
                Err(ModelError::InvalidParameter { at, field, value: x, reason: "must be > 0 (absent for none)" })
            }
            v => Ok(v),
        }
    };
    let velocity_limit = positive("velocity_limit", s.velocity_limit)?;
    let effort_limit = positive("effort_limit", s.effort_limit)?;
    let mass = finite(at, "mass", s.mass)?;
    if mass < 0.0 {
        return Err(ModelError::NegativeMass { at, mass });
    }
    let com = DVec3::from_array(fixed::<3>(at, "com", &s.com)?);
    let inertia = inertia(at, &s.inertia, warnings)?;
    let gear_ratio = finite(at, "gear_ratio", s.gear_ratio)?;
    if gear_ratio == 0.0 {
        return Err(ModelError::InvalidParameter {
            at,
            field: "gear_ratio",
            value: 0.0,
            reason: "must be non-zero (1 for a direct drive)",
        });
    }
    let drive = Drive {
        motor_inertia: non_negative(at, "motor_inertia", s.motor_inertia)?,
        motor_mass: non_negative(at, "motor_mass", s.motor_mass)?,
        gear_ratio,
        viscous: non_negative(at, "viscous", s.viscous)?,
        coulomb: coulomb(at, "coulomb", &s.coulomb)?,
        link_viscous: non_negative(at, "link_viscous", s.link_viscous)?,
        link_coulomb: coulomb(at, "link_coulomb", &s.link_coulomb)?,
    };
    let g = gear_ratio;
    let viscous_total = g * g * drive.viscous + drive.link_viscous;
    let coulomb_total =
        [g.abs() * drive.coulomb[0] + drive.link_coulomb[0], g.abs() * drive.coulomb[1] + drive.link_coulomb[1]];
    // the link-side values every algorithm uses must be finite too: a huge gear ratio makes
    // G²·Jm or G²·B overflow (and ∞·0 = NaN) even when every field is finite by itself
    let reflected = g * g * drive.motor_inertia;
    let derived = [g * g, reflected, viscous_total, coulomb_total[0], coulomb_total[1]];
    if derived.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::InvalidParameter {
            at,
            field: "gear_ratio",
            value: g,
            reason: "too large: the reflected inertia G²·Jm or friction G²·B, |G|·Tc overflows",
        });
    }
    let (sin_alpha, cos_alpha) = alpha.sin_cos();
    Ok(Joint {
        name: s.name.clone().unwrap_or_else(|| format!("q{}", i + 1)),
        kind: s.kind,
        a,
        alpha,
        d,
        theta,
        offset,
        qlim,
        velocity_limit,
        effort_limit,
        link: LinkInertia { mass, com, inertia },
        drive,
        cos_alpha,
        sin_alpha,
        viscous_total,
        coulomb_total,
    })
}

pub(crate) fn build(spec: &RobotSpec) -> Result<Robot, ModelError> {
    if spec.joints.is_empty() {
        return Err(ModelError::NoJoints);
    }
    plain_name(Location::Robot, "name", &spec.name)?;
    for (i, j) in spec.joints.iter().enumerate() {
        if let Some(name) = &j.name {
            plain_name(Location::Joint(i), "name", name)?;
        }
    }
    let gravity = DVec3::from_array(fixed::<3>(Location::Robot, "gravity", &spec.gravity)?);
    let base = rigid_transform("base", &spec.base)?;
    let tool = rigid_transform("tool", &spec.tool)?;
    let mut warnings = Vec::new();
    let joints = spec.joints.iter().enumerate().map(|(i, j)| joint(i, j, &mut warnings)).collect::<Result<_, _>>()?;
    Ok(Robot {
        name: spec.name.clone(),
        convention: spec.convention,
        rotor_model: spec.rotor_model,
        gravity,
        base,
        tool,
        joints,
        warnings,
    })
}
