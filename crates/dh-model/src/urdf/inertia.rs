//! Mass properties of URDF links re-expressed in the DH frame they ride on, and rigidly
//! attached links combined (parallel-axis theorem).

use linalg::{DAffine3, DMat3, DVec3};

use crate::symmetric_eigenvalues;

/// One rigid piece: mass (kg), centre of mass (m) and inertia about it (kg·m²), all in the
/// coordinates of the DH frame it rides on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    pub(crate) mass: f64,
    pub(crate) com: DVec3,
    pub(crate) inertia: DMat3,
}

impl Piece {
    /// A URDF `<inertial>` (mass, inertia about the COM in the inertial frame) whose inertial
    /// frame has pose `frame` in the DH frame: `I' = R·I·Rᵀ`, COM at the frame's origin.
    pub(crate) fn new(mass: f64, inertia: &DMat3, frame: &DAffine3) -> Self {
        let r = frame.matrix3;
        Self { mass, com: frame.translation, inertia: r * *inertia * r.transpose() }
    }
}

/// Inertia of a point mass m at offset `c` from the reference point:
/// `m·(|c|²·E − c·cᵀ)`.
fn point_mass(m: f64, c: DVec3) -> DMat3 {
    let cc = c.dot(c);
    DMat3::from_cols(
        DVec3::new(cc - c.x * c.x, -c.x * c.y, -c.x * c.z),
        DVec3::new(-c.y * c.x, cc - c.y * c.y, -c.y * c.z),
        DVec3::new(-c.z * c.x, -c.z * c.y, cc - c.z * c.z),
    ) * m
}

/// The pieces as one rigid body: total mass, common centre of mass (the frame origin when
/// massless) and inertia about it. Each term is taken about the common COM (two passes, no
/// cancellation between |I about the origin| and m·|c|²); the sum is symmetrised, entries
/// below 8 ulps of the largest become 0, and a negative principal moment that is rounding (≥ −1e−13 of the largest entry) is lifted to
/// zero by adding its magnitude to the diagonal, so the result passes dh-model's validation
/// wherever the pieces are physical.
pub(crate) fn combine(pieces: &[Piece]) -> Piece {
    let mass: f64 = pieces.iter().map(|p| p.mass).sum();
    let com = if mass > 0.0 { pieces.iter().map(|p| p.com * p.mass).sum::<DVec3>() / mass } else { DVec3::ZERO };
    let mut inertia = DMat3::ZERO;
    for p in pieces {
        inertia += p.inertia + point_mass(p.mass, p.com - com);
    }
    let mut inertia = (inertia + inertia.transpose()) * 0.5;
    let scale = inertia.to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // entries that are rounding (a rotation by a few ulps of a diagonal inertia) become exact
    // zeros: the closed-form eigenvalues that validation uses lose half the digits on
    // near-repeated eigenvalues, and a diagonal with exact zeros keeps them exact
    let tiny = 8.0 * f64::EPSILON * scale;
    let snap = |v: DVec3| DVec3::select(v.abs().cmple(DVec3::splat(tiny)), DVec3::ZERO, v);
    inertia = DMat3::from_cols(snap(inertia.x_axis), snap(inertia.y_axis), snap(inertia.z_axis));
    if scale > 0.0 {
        let ev = symmetric_eigenvalues(&(inertia * (1.0 / scale)))[0] * scale;
        if ev < 0.0 && ev >= -1e-13 * scale {
            inertia += DMat3::from_diagonal(DVec3::splat(-ev));
        }
    }
    Piece { mass, com, inertia }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_point_masses_make_a_dumbbell() {
        let a = Piece { mass: 1.0, com: DVec3::new(1.0, 0.0, 0.0), inertia: DMat3::ZERO };
        let b = Piece { mass: 1.0, com: DVec3::new(-1.0, 0.0, 0.0), inertia: DMat3::ZERO };
        let c = combine(&[a, b]);
        assert_eq!(c.mass, 2.0);
        assert_eq!(c.com, DVec3::ZERO);
        assert_eq!(c.inertia, DMat3::from_diagonal(DVec3::new(0.0, 2.0, 2.0)));
    }

    #[test]
    fn massless_pieces_keep_their_rotational_inertia() {
        let a = Piece { mass: 0.0, com: DVec3::new(5.0, 0.0, 0.0), inertia: DMat3::from_diagonal(DVec3::ONE) };
        let c = combine(&[a]);
        assert_eq!((c.mass, c.com), (0.0, DVec3::ZERO));
        assert_eq!(c.inertia, DMat3::from_diagonal(DVec3::ONE));
    }

    #[test]
    fn rotated_inertial_frames() {
        let i = DMat3::from_diagonal(DVec3::new(1.0, 2.0, 3.0));
        let f = DAffine3::from_rotation_z(std::f64::consts::FRAC_PI_2);
        let p = Piece::new(1.0, &i, &f);
        let want = DMat3::from_diagonal(DVec3::new(2.0, 1.0, 3.0));
        assert!((p.inertia - want).to_cols_array().iter().all(|v| v.abs() < 1e-15));
    }
}
