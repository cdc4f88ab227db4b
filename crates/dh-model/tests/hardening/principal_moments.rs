//! Item 1: principal moments are computed accurately, so rotated singular or repeated inertias
//! load, and only moments below −1e-10 × the largest are refused.

use dh_model::{JointSpec, Location, ModelError, ModelWarning, Robot, RobotSpec, symmetric_eigenvalues};
use linalg::{DMat3, mat3_from_rows, mat3_to_rows};

use crate::{Rng, robot_text, temp_dir};

/// The inertia of issue 11: a rotated diag(0, 0, 0.35) with rounding residue, from a Puma 560
/// re-expressed in modified DH by another library. Smith's formula gave −2.007411e-9.
const ISSUE_INERTIA: [[f64; 3]; 3] =
    [[0.0, 0.0, 0.0], [0.0, 1.3122898098291254e-33, 2.143131898507868e-17], [0.0, 2.143131898507868e-17, 0.35]];

/// The tolerance the loader documents, relative to the largest principal moment.
const TOL: f64 = 1e-10;

/// A uniformly distributed rotation (Shoemake 1992: a unit quaternion from three uniforms).
fn random_rotation(rng: &mut Rng) -> [[f64; 3]; 3] {
    let (u1, u2, u3) = (rng.uniform(), rng.uniform(), rng.uniform());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (x, y, z, w) = (a * (tau * u2).sin(), a * (tau * u2).cos(), b * (tau * u3).sin(), b * (tau * u3).cos());
    [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ]
}

/// R·diag(d)·Rᵀ, exactly symmetric (the upper triangle mirrored), as an exporter writes it.
fn rotated(r: &[[f64; 3]; 3], d: [f64; 3]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in i..3 {
            m[i][j] = (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum();
            m[j][i] = m[i][j];
        }
    }
    m
}

fn one_link(inertia: [[f64; 3]; 3]) -> Result<Robot, ModelError> {
    let joint = JointSpec::revolute(1.0, 0.0, 0.0).with_inertia(2.0, [0.0; 3], inertia);
    Robot::new(&RobotSpec::new("one-link", Default::default(), vec![joint]))
}

/// Principal moments with one or two zeros, repeated, clustered to 1e-12, or slightly negative
/// within the tolerance, at scale `s`.
fn moment_cases(rng: &mut Rng) -> Vec<(&'static str, [f64; 3])> {
    let s = 10f64.powf(rng.uniform() * 12.0 - 8.0);
    let a = s * (0.05 + 0.95 * rng.uniform());
    vec![
        ("one zero", [0.0, a, s]),
        ("two zeros", [0.0, 0.0, s]),
        ("thin rod", [0.0, s, s]),
        ("repeated pair below", [a, a, s]),
        ("repeated pair above", [a, s, s]),
        ("sphere", [s, s, s]),
        ("flat plate", [a, s - a, s]),
        ("1e-12 cluster", [s, s * (1.0 + 1e-12), s * (1.0 + 2e-12)]),
        ("1e-12 above zero", [0.0, 1e-12 * s, s]),
        ("-1e-12 below zero", [-1e-12 * s, a, s]),
    ]
}

/// Sorted copy.
fn sorted(mut d: [f64; 3]) -> [f64; 3] {
    d.sort_by(f64::total_cmp);
    d
}

#[test]
fn rotated_singular_repeated_and_clustered_inertias_load() {
    let mut rng = Rng(0x5EED_0011);
    let mut loaded = 0;
    for _ in 0..4000 {
        let r = random_rotation(&mut rng);
        for (case, d) in moment_cases(&mut rng) {
            let m = rotated(&r, d);
            let robot = one_link(m).unwrap_or_else(|e| panic!("{case} {d:?}: {e}\n{m:?}"));
            loaded += 1;
            // the moments are accurate to rounding of R·diag(d)·Rᵀ itself
            let want = sorted(d);
            let got = symmetric_eigenvalues(&mat3_from_rows(&m));
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() <= 1e-14 * want[2], "{case} {d:?}: {got:?}");
            }
            // a warning exactly when the exact moments break the triangle inequality
            let margin = want[2] - want[0] - want[1] - TOL * want[2];
            if margin.abs() > 1e-12 * want[2] {
                assert_eq!(!robot.warnings().is_empty(), margin > 0.0, "{case} {d:?}: {:?}", robot.warnings());
            }
        }
    }
    assert_eq!(loaded, 40_000);
}

#[test]
fn a_negative_moment_beyond_rounding_is_refused() {
    let mut rng = Rng(0x5EED_0012);
    for _ in 0..2000 {
        let r = random_rotation(&mut rng);
        let s = 10f64.powf(rng.uniform() * 12.0 - 8.0);
        for d in [[-1e-6 * s, 0.5 * s, s], [-1e-6 * s, 0.0, s], [-1e-6 * s, s, s], [-1e-9 * s, s, s]] {
            match one_link(rotated(&r, d)) {
                Err(ModelError::InertiaNotPositiveSemidefinite { at: Location::Joint(0), eigenvalue }) => {
                    assert!((eigenvalue - d[0]).abs() <= 1e-14 * s, "{d:?}: {eigenvalue:e}")
                }
                other => panic!("{d:?}: {other:?}"),
            }
        }
    }
    let e = one_link(rotated(&random_rotation(&mut rng), [-1e-6, 0.5, 1.0])).unwrap_err();
    let text = e.to_string();
    assert!(text.starts_with("joint 1: `inertia` has a negative principal moment (-1.0000"), "{text}");
    assert!(text.ends_with("kg·m²), below the tolerance -1e-10 × the largest moment"), "{text}");
    // a largest moment that overflows (entries near f64::MAX) does not make the tolerance ∞
    let big = f64::MAX / 2.0;
    let e = one_link([[big, big, 0.0], [big, big, 0.0], [0.0, 0.0, -big]]).unwrap_err();
    assert!(matches!(e, ModelError::InertiaNotPositiveSemidefinite { eigenvalue, .. } if eigenvalue == -big), "{e:?}");
    // the tolerance is relative to the largest moment: −1e-11 × it loads at every scale
    for s in [1e-300, 1e-8, 1.0, 1e8, 1e300] {
        assert!(one_link(rotated(&random_rotation(&mut rng), [-1e-11 * s, 0.5 * s, s])).is_ok(), "{s:e}");
    }
}

#[test]
fn issue_inertia_loads_from_toml_and_json_files() {
    let dir = temp_dir("issue-inertia");
    for json in [false, true] {
        let text = robot_text(json, &ISSUE_INERTIA);
        let path = dir.join(if json { "puma-link.json" } else { "puma-link.toml" });
        std::fs::write(&path, &text).unwrap();
        let from_file = Robot::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let loaded = Robot::load(path.to_str().unwrap()).unwrap();
        let from_str = if json { Robot::from_json_str(&text) } else { Robot::from_toml_str(&text) }.unwrap();
        assert_eq!(from_file, loaded);
        assert_eq!(from_file, from_str);
        // stored unchanged
        assert_eq!(mat3_to_rows(&from_file.joints()[0].link().inertia), ISSUE_INERTIA);
        // diag(0, 0, 0.35) breaks the triangle inequality: warned, with the accurate moments
        match from_file.warnings() {
            [ModelWarning::TriangleInequality { joint: 0, principal_moments: [p0, p1, p2] }] => {
                assert!(p0.abs() <= 1e-30 && p1.abs() <= 1e-30, "{p0:e} {p1:e}");
                assert!((p2 - 0.35).abs() <= 1e-16, "{p2:e}");
            }
            other => panic!("{other:?}"),
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Smith's trigonometric formula, as dh-model computed principal moments before issue 11.
fn smith(m: &[[f64; 3]; 3]) -> [f64; 3] {
    let m = mat3_from_rows(m);
    let (a, b, c) = (m.x_axis.x, m.y_axis.y, m.z_axis.z);
    let (d, e, f) = (m.y_axis.x, m.z_axis.y, m.z_axis.x);
    let p1 = d * d + e * e + f * f;
    let q = (a + b + c) / 3.0;
    let p2 = (a - q).powi(2) + (b - q).powi(2) + (c - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let bm = (m - DMat3::from_diagonal(linalg::DVec3::splat(q))) * (1.0 / p);
    let phi = (bm.determinant() / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    sorted([e1, 3.0 * q - e1 - e3, e3])
}

#[test]
fn triangle_warning_uses_the_accurate_moments() {
    // the issue's matrix: Smith's formula is off by √ε, the moments used now by ε
    let old = smith(&ISSUE_INERTIA);
    assert!(old[0] < -1e-9, "{old:?}");
    let now = symmetric_eigenvalues(&mat3_from_rows(&ISSUE_INERTIA));
    assert!(now[0].abs() <= 1e-30 && now[1].abs() <= 1e-30 && (now[2] - 0.35).abs() <= 1e-16, "{now:?}");
    // thin rods diag(0, s, s) sit on the triangle inequality's edge (s = 0 + s): no warning for
    // any rotation, although Smith's moments, off by ~√ε at the repeated pair, break it
    let mut rng = Rng(0x5EED_0013);
    let mut smith_would_warn = 0;
    for _ in 0..2000 {
        let m = rotated(&random_rotation(&mut rng), [0.0, 1.0, 1.0]);
        let robot = one_link(m).unwrap();
        assert!(robot.warnings().is_empty(), "{m:?}: {:?}", robot.warnings());
        let p = smith(&m);
        if p[2] > p[0] + p[1] + TOL * p[2] {
            smith_would_warn += 1;
        }
    }
    assert!(smith_would_warn > 100, "the rods no longer test the moments: Smith warns {smith_would_warn} times");
}
