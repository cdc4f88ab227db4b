//! Analytic derivatives of inverse and forward dynamics: every key of the Pinocchio
//! reference (`tests/data/reference/derivatives/`), and identities on seeded random robots
//! (both conventions, prismatic joints, base/tool, reflected and full rotors, friction)
//! against central differences of this crate's own `rnea`, `gravity_torques` and forward
//! dynamics.

use dh_model::{Robot, RotorModel, load_reference};
use linalg::{AutoBackend, DenseBackend, Mat, MatRef};
use rnea_dynamics::{
    DerivativesWorkspace, DynamicsError, DynamicsWorkspace, Motors, RneaOptions, bias_torques, coriolis_matrix, crba,
    forward_dynamics_derivatives, gravity_torques, linearize, rnea, rnea_derivatives,
};
use test_kit::{RandomRobotOptions, SplitMix64, random_configuration, random_robot, random_vector};

// ---------------------------------------------------------------------------------------
// helpers

fn owned(m: MatRef<'_>) -> Mat {
    m.to_owned()
}

fn max_abs(m: &Mat) -> f64 {
    let mut a = 0.0f64;
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            a = a.max(m[(i, j)].abs());
        }
    }
    a
}

/// `max|a − b| / max|b|` over the matrix (`max|a − b|` if b = 0): relative to the matrix's
/// largest entry.
fn rel_max(a: &Mat, b: &Mat) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let d = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] - b[(i, j)]);
    let s = max_abs(b);
    if s == 0.0 { max_abs(&d) } else { max_abs(&d) / s }
}

/// `max|a − b| / (1 + max|b|)`, the reference data's measure: relative for matrices with
/// entries of order 1 and above, absolute below (finite differences of a matrix that
/// vanishes are rounding noise).
fn rel(a: &Mat, b: &Mat) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let d = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] - b[(i, j)]);
    max_abs(&d) / (1.0 + max_abs(b))
}

/// Five-point central difference of `f: x ↦ Rⁿ` along each coordinate of `x` (columns).
fn jacobian_fd(x: &[f64], m: usize, h: f64, mut f: impl FnMut(&[f64]) -> Vec<f64>) -> Mat {
    let mut out = Mat::zeros(m, x.len());
    let mut y = x.to_vec();
    for j in 0..x.len() {
        let mut at = |d: f64| {
            y[j] = x[j] + d;
            let v = f(&y);
            y[j] = x[j];
            v
        };
        let (p2, p1, m1, m2) = (at(2.0 * h), at(h), at(-h), at(-2.0 * h));
        for i in 0..m {
            out[(i, j)] = (-p2[i] + 8.0 * p1[i] - 8.0 * m1[i] + m2[i]) / (12.0 * h);
        }
    }
    out
}

/// [`jacobian_fd`] at h and h/2, Richardson-extrapolated: truncation error O(h⁶).
fn jacobian_richardson(x: &[f64], m: usize, h: f64, mut f: impl FnMut(&[f64]) -> Vec<f64>) -> Mat {
    let a = jacobian_fd(x, m, h, &mut f);
    let b = jacobian_fd(x, m, 0.5 * h, &mut f);
    Mat::from_fn(m, x.len(), |i, j| (16.0 * b[(i, j)] - a[(i, j)]) / 15.0)
}

fn robot(seed: u64, n: usize, modified: bool, drives: bool, full: bool) -> Robot {
    random_robot(seed, n, RandomRobotOptions::dynamics(modified, drives, full))
}

/// Random robots of every kind: (robot, label).
fn random_robots() -> Vec<(Robot, String)> {
    let mut v = Vec::new();
    let mut seed = 0xde21_u64;
    for n in [1usize, 2, 3, 4, 6, 9] {
        for modified in [false, true] {
            for (drives, full) in [(false, false), (true, false), (true, true), (true, true)] {
                seed += 1;
                let label = format!("seed {seed} n {n} modified {modified} drives {drives} full {full}");
                v.push((robot(seed, n, modified, drives, full), label));
            }
        }
    }
    v
}

/// A state with every |q̇_i| ≥ 0.2 (away from the Coulomb kinks).
fn state(r: &Robot, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = SplitMix64::new(seed ^ 0x00d5_7a7e);
    let n = r.dof();
    let q = random_configuration(r, &mut rng);
    let qd = random_vector(n, -2.0, 2.0, &mut rng).into_iter().map(|x| x + 0.2f64.copysign(x)).collect();
    let qdd = random_vector(n, -2.0, 2.0, &mut rng);
    (q, qd, qdd)
}

const OPTIONS: [RneaOptions; 4] = [
    RneaOptions::FULL,
    RneaOptions::RIGID,
    RneaOptions::INERTIAL,
    RneaOptions { gravity: true, friction: true, motors: Motors::None },
];

/// Forward dynamics of our own: CRBA, bias torques, Cholesky.
fn fd(r: &Robot, q: &[f64], qd: &[f64], tau: &[f64], opts: RneaOptions) -> Vec<f64> {
    let mut ws = DynamicsWorkspace::new(r);
    let n = r.dof();
    let b = bias_torques(r, &mut ws, q, qd, opts).unwrap().to_vec();
    let mut chol = AutoBackend::with_capacity(n);
    chol.cholesky(crba(r, &mut ws, q, opts.motors).unwrap()).unwrap();
    let mut x: Vec<f64> = tau.iter().zip(&b).map(|(t, b)| t - b).collect();
    chol.cholesky_solve_in_place(&mut x).unwrap();
    x
}

// ---------------------------------------------------------------------------------------
// reference data

/// Tolerance of the reference comparison, relative to the matrix's largest entry.
const REFERENCE_TOL: f64 = 1e-10;
/// The position and velocity derivatives of the full rotor model in the reference come from
/// Pinocchio's augmented model and are noisier: up to 8.6e-10 of the matrix's largest entry,
/// where ours agree with exact differences of our own `rnea` to ~1e-13
/// ([`full_rotor_reference_cases_against_exact_differences_of_our_rnea`]).
const REFERENCE_TOL_FULL_ROTOR: f64 = 1e-9;

#[test]
fn every_key_of_every_reference_case() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference");
    let mut files: Vec<_> = std::fs::read_dir(dir.join("derivatives"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".derivatives.json"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 8);
    let mut worst: Vec<(String, f64)> = Vec::new();
    let mut compared = 0;
    let mut failures = Vec::new();
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let d: serde_json::Value = serde_json::from_str(&text).unwrap();
        let robot_file = d["robot_file"].as_str().unwrap();
        let reference = load_reference(dir.join(robot_file)).unwrap();
        let (r, name) = (&reference.robot, d["name"].as_str().unwrap().to_owned());
        let n = r.dof();
        let full = r.rotor_model() == RotorModel::Full;
        let cases = d["cases"].as_array().unwrap();
        assert_eq!(cases.len(), reference.cases.len(), "{name}");
        let mut ws = DerivativesWorkspace::new(r);
        for (k, (dc, c)) in cases.iter().zip(&reference.cases).enumerate() {
            let matrix = |key: &str| -> Option<Mat> {
                let rows = dc.get(key)?.as_array().unwrap();
                assert_eq!(rows.len(), n);
                Some(Mat::from_fn(n, n, |i, j| rows[i][j].as_f64().unwrap()))
            };
            let mut check = |key: &str, got: MatRef<'_>| {
                if let Some(want) = matrix(key) {
                    let e = rel_max(&owned(got), &want);
                    let augmented = full && !key.ends_with("_rigid") && !key.starts_with("dqdd_dtau");
                    if e >= if augmented { REFERENCE_TOL_FULL_ROTOR } else { REFERENCE_TOL } {
                        failures.push(format!("{name} case {k} {key}: rel {e:e}\n got {got:?}\n want {want:?}"));
                    }
                    let id = format!("{name}/{key}");
                    match worst.iter_mut().find(|(q, _)| *q == id) {
                        Some((_, w)) => *w = w.max(e),
                        None => worst.push((id, e)),
                    }
                    compared += 1;
                }
            };
            for (suffix, opts) in [("_rigid", RneaOptions::RIGID), ("", RneaOptions::FULL)] {
                let id = rnea_derivatives(r, &mut ws, &c.q, &c.qd, &c.qdd, opts).unwrap();
                check(&format!("dtau_dq{suffix}"), id.dtau_dq);
                check(&format!("dtau_dqd{suffix}"), id.dtau_dqd);
                let fwd = forward_dynamics_derivatives(r, &mut ws, &c.q, &c.qd, &c.tau_in, opts).unwrap();
                check(&format!("dqdd_dq{suffix}"), fwd.dqdd_dq);
                check(&format!("dqdd_dqd{suffix}"), fwd.dqdd_dqd);
                check(&format!("dqdd_dtau{suffix}"), fwd.dqdd_dtau);
            }
            // every key of the case is one of the ten above
            for key in dc.as_object().unwrap().keys() {
                let known = ["dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd", "dqdd_dtau"];
                assert!(known.iter().any(|b| key == b || *key == format!("{b}_rigid")), "{name}: unknown key {key}");
            }
        }
    }
    // 8 files × 20 cases × (8 or 10 keys)
    assert!(compared >= 8 * 20 * 8, "{compared}");
    eprintln!("worst relative error per file and key (max|Δ| / max|ref| of the matrix):");
    for (id, e) in &worst {
        eprintln!("  {id:40} {e:.2e}");
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

// ---------------------------------------------------------------------------------------
// identities on random robots

#[test]
fn inverse_dynamics_derivatives_are_central_differences_of_rnea() {
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        let (q, qd, qdd) = state(r, k as u64);
        let mut ws = DerivativesWorkspace::new(r);
        let mut dw = DynamicsWorkspace::new(r);
        for opts in OPTIONS {
            let d = rnea_derivatives(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
            let (dq, dqd, tau) = (owned(d.dtau_dq), owned(d.dtau_dqd), d.tau.to_vec());
            assert!(!d.has_coulomb_kink());
            let want_tau = rnea(r, &mut dw, &q, &qd, &qdd, opts).unwrap().to_vec();
            let e = tau.iter().zip(&want_tau).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(e < 1e-12 * (1.0 + want_tau.iter().fold(0.0f64, |m, x| m.max(x.abs()))), "{label}: tau {e:e}");
            let fq = jacobian_fd(&q, n, 1e-3, |x| rnea(r, &mut dw, x, &qd, &qdd, opts).unwrap().to_vec());
            let fqd = jacobian_fd(&qd, n, 1e-3, |x| rnea(r, &mut dw, &q, x, &qdd, opts).unwrap().to_vec());
            assert!(rel(&dq, &fq) < 1e-7, "{label} {opts:?}: dtau/dq {:e}", rel(&dq, &fq));
            assert!(rel(&dqd, &fqd) < 1e-7, "{label} {opts:?}: dtau/dqd {:e}", rel(&dqd, &fqd));
        }
    }
}

#[test]
fn forward_dynamics_derivatives_are_central_differences_of_forward_dynamics() {
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        let (q, qd, tau) = state(r, 100 + k as u64);
        let mut ws = DerivativesWorkspace::new(r);
        let mut dw = DynamicsWorkspace::new(r);
        for opts in OPTIONS {
            let d = forward_dynamics_derivatives(r, &mut ws, &q, &qd, &tau, opts).unwrap();
            let (dq, dqd, dtau, qdd) = (owned(d.dqdd_dq), owned(d.dqdd_dqd), owned(d.dqdd_dtau), d.qdd.to_vec());
            let want = fd(r, &q, &qd, &tau, opts);
            let e = qdd.iter().zip(&want).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(e < 1e-10 * (1.0 + want.iter().fold(0.0f64, |m, x| m.max(x.abs()))), "{label}: qdd {e:e}");
            let fq = jacobian_fd(&q, n, 1e-3, |x| fd(r, x, &qd, &tau, opts));
            let fqd = jacobian_fd(&qd, n, 1e-3, |x| fd(r, &q, x, &tau, opts));
            let ftau = jacobian_fd(&tau, n, 1e-2, |x| fd(r, &q, &qd, x, opts));
            assert!(rel(&dq, &fq) < 1e-6, "{label} {opts:?}: dqdd/dq {:e}", rel(&dq, &fq));
            assert!(rel(&dqd, &fqd) < 1e-6, "{label} {opts:?}: dqdd/dqd {:e}", rel(&dqd, &fqd));
            assert!(rel(&dtau, &ftau) < 1e-8, "{label} {opts:?}: dqdd/dtau {:e}", rel(&dtau, &ftau));
            // ∂q̈/∂τ·M = I
            let m = owned(crba(r, &mut dw, &q, opts.motors).unwrap());
            let p = Mat::from_fn(n, n, |i, j| (0..n).map(|l| dtau[(i, l)] * m[(l, j)]).sum());
            let eye = Mat::from_fn(n, n, |i, j| f64::from(u8::from(i == j)));
            assert!(rel(&p, &eye) < 1e-10, "{label}: M⁻¹·M {:e}", rel(&p, &eye));
        }
    }
}

/// The dense part of the forward derivatives (the sweep for M⁻¹ and q̈, the SIMD products)
/// against the textbook path to 1e-12: M⁻¹ column by column from Cholesky solves of e_j
/// (faer / the native backend), q̈ by a Cholesky solve, −M⁻¹·∂τ/∂x by plain sums, with the
/// workspace's own ∂τ/∂x at that q̈. The Pinocchio comparison robots (planar20: the
/// products' row and column tails at n = 20) and the random robots.
#[test]
fn forward_dynamics_derivatives_equal_cholesky_solves_and_plain_products() {
    let mut robots: Vec<(Robot, String)> = ["puma560", "panda", "planar20"]
        .iter()
        .map(|name| (Robot::builtin(name).unwrap(), (*name).to_string()))
        .collect();
    robots.extend(random_robots());
    for (k, (r, label)) in robots.iter().enumerate() {
        let n = r.dof();
        let (q, qd, tau) = state(r, 300 + k as u64);
        let mut ws = DerivativesWorkspace::new(r);
        let mut dw = DynamicsWorkspace::new(r);
        for opts in OPTIONS {
            let d = forward_dynamics_derivatives(r, &mut ws, &q, &qd, &tau, opts).unwrap();
            let (dq, dqd, dtau, qdd) = (owned(d.dqdd_dq), owned(d.dqdd_dqd), owned(d.dqdd_dtau), d.qdd.to_vec());
            let (tq, tqd) = (owned(ws.dtau_dq()), owned(ws.dtau_dqd()));
            let mut chol = AutoBackend::with_capacity(n);
            chol.cholesky(crba(r, &mut dw, &q, opts.motors).unwrap()).unwrap();
            let mut minv = Mat::zeros(n, n);
            for j in 0..n {
                let mut e: Vec<f64> = (0..n).map(|i| f64::from(u8::from(i == j))).collect();
                chol.cholesky_solve_in_place(&mut e).unwrap();
                for i in 0..n {
                    minv[(i, j)] = e[i];
                }
            }
            assert!(rel_max(&dtau, &minv) < 1e-12, "{label} {opts:?}: M⁻¹ {:e}", rel_max(&dtau, &minv));
            let want = fd(r, &q, &qd, &tau, opts);
            let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let e = qdd.iter().zip(&want).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(e < 1e-12 * scale, "{label} {opts:?}: qdd {e:e}");
            for (got, t, what) in [(&dq, &tq, "dqdd/dq"), (&dqd, &tqd, "dqdd/dqd")] {
                let want = Mat::from_fn(n, n, |i, j| -(0..n).map(|l| minv[(i, l)] * t[(l, j)]).sum::<f64>());
                assert!(rel_max(got, &want) < 1e-12, "{label} {opts:?}: {what} {:e}", rel_max(got, &want));
            }
        }
    }
}

#[test]
fn without_friction_the_velocity_derivative_vanishes_at_rest() {
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        let (q, _, qdd) = state(r, 200 + k as u64);
        let mut ws = DerivativesWorkspace::new(r);
        for opts in [RneaOptions::RIGID, RneaOptions::INERTIAL, RneaOptions { friction: false, ..RneaOptions::FULL }] {
            let d = rnea_derivatives(r, &mut ws, &q, &vec![0.0; n], &qdd, opts).unwrap();
            let e = max_abs(&owned(d.dtau_dqd));
            assert!(e < 1e-13, "{label} {opts:?}: |dtau/dqd| = {e:e} at qd = 0");
        }
    }
}

#[test]
fn at_rest_the_position_derivative_is_the_gravity_gradient() {
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        let (q, _, _) = state(r, 300 + k as u64);
        let (zero, mut ws, mut dw) = (vec![0.0; n], DerivativesWorkspace::new(r), DynamicsWorkspace::new(r));
        for motors in [Motors::None, Motors::Model] {
            let opts = RneaOptions { gravity: true, friction: false, motors };
            let d = owned(rnea_derivatives(r, &mut ws, &q, &zero, &zero, opts).unwrap().dtau_dq);
            let g = jacobian_fd(&q, n, 1e-3, |x| gravity_torques(r, &mut dw, x, motors).unwrap().to_vec());
            assert!(rel(&d, &g) < 1e-8, "{label} {motors:?}: dtau/dq vs dg/dq {:e}", rel(&d, &g));
        }
    }
}

#[test]
fn velocity_derivative_is_twice_the_christoffel_coriolis_matrix() {
    // without friction τ(q, q̇, q̈) − τ(q, 0, q̈) = Σ_jk c_ijk·q̇_j·q̇_k with c symmetric in j, k,
    // so ∂τ/∂q̇ = 2·C(q, q̇); with Ṁ = C + Cᵀ, also ∂τ/∂q̇ + ∂τ/∂q̇ᵀ = 2·Ṁ (differences of M)
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        let (q, qd, qdd) = state(r, 400 + k as u64);
        let (mut ws, mut dw) = (DerivativesWorkspace::new(r), DynamicsWorkspace::new(r));
        for motors in [Motors::None, Motors::Model] {
            let opts = RneaOptions { gravity: true, friction: false, motors };
            let d = owned(rnea_derivatives(r, &mut ws, &q, &qd, &qdd, opts).unwrap().dtau_dqd);
            let c = owned(coriolis_matrix(r, &mut dw, &q, &qd, motors).unwrap());
            let c2 = Mat::from_fn(n, n, |i, j| 2.0 * c[(i, j)]);
            assert!(rel(&d, &c2) < 1e-12, "{label} {motors:?}: dtau/dqd vs 2C {:e}", rel(&d, &c2));
            // Ṁ by a five-point difference of the CRBA along q̇
            let h = 1e-3;
            let mut at = |s: f64| {
                let x: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
                owned(crba(r, &mut dw, &x, motors).unwrap())
            };
            let (p2, p1, m1, m2) = (at(2.0 * h), at(h), at(-h), at(-2.0 * h));
            let mdot = Mat::from_fn(n, n, |i, j| {
                (-p2[(i, j)] + 8.0 * p1[(i, j)] - 8.0 * m1[(i, j)] + m2[(i, j)]) / (12.0 * h) * 2.0
            });
            let sym = Mat::from_fn(n, n, |i, j| d[(i, j)] + d[(j, i)]);
            assert!(rel(&sym, &mdot) < 1e-7, "{label} {motors:?}: dtau/dqd + ᵀ vs 2Ṁ {:e}", rel(&sym, &mdot));
        }
    }
}

#[test]
fn inverse_dynamics_derivatives_are_affine_in_qdd_with_the_mass_matrix_gradient() {
    // ∂τ/∂q(q, q̇, q̈) − ∂τ/∂q(q, q̇, 0) = ∂(M(q)·q̈)/∂q, by differences of the CRBA
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        let (q, qd, qdd) = state(r, 500 + k as u64);
        let (mut ws, mut dw) = (DerivativesWorkspace::new(r), DynamicsWorkspace::new(r));
        let opts = RneaOptions::FULL;
        let a = owned(rnea_derivatives(r, &mut ws, &q, &qd, &qdd, opts).unwrap().dtau_dq);
        let b = owned(rnea_derivatives(r, &mut ws, &q, &qd, &vec![0.0; n], opts).unwrap().dtau_dq);
        let diff = Mat::from_fn(n, n, |i, j| a[(i, j)] - b[(i, j)]);
        let mq = jacobian_fd(&q, n, 1e-3, |x| {
            let m = crba(r, &mut dw, x, opts.motors).unwrap();
            (0..n).map(|i| (0..n).map(|j| m[(i, j)] * qdd[j]).sum()).collect()
        });
        assert!(rel(&diff, &mq) < 1e-7, "{label}: {:e}", rel(&diff, &mq));
    }
}

#[test]
fn linearization_is_assembled_from_the_pieces() {
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        let (q, qd, tau) = state(r, 600 + k as u64);
        let mut ws = DerivativesWorkspace::new(r);
        let f = forward_dynamics_derivatives(r, &mut ws, &q, &qd, &tau, RneaOptions::FULL).unwrap();
        let (dq, dqd, minv, qdd) = (owned(f.dqdd_dq), owned(f.dqdd_dqd), owned(f.dqdd_dtau), f.qdd.to_vec());
        let lin = linearize(r, &mut ws, &q, &qd, &tau, RneaOptions::FULL).unwrap();
        assert_eq!((lin.a.nrows(), lin.a.ncols(), lin.b.nrows(), lin.b.ncols()), (2 * n, 2 * n, 2 * n, n));
        assert_eq!(lin.qdd, &qdd[..], "{label}");
        for i in 0..n {
            for j in 0..n {
                assert_eq!(lin.a[(i, j)], 0.0);
                assert_eq!(lin.a[(i, n + j)], f64::from(u8::from(i == j)));
                assert_eq!(lin.a[(n + i, j)], dq[(i, j)]);
                assert_eq!(lin.a[(n + i, n + j)], dqd[(i, j)]);
                assert_eq!(lin.b[(i, j)], 0.0);
                assert_eq!(lin.b[(n + i, j)], minv[(i, j)]);
            }
        }
    }
}

#[test]
fn pendulum_linearised_at_rest_is_stable_hanging_and_unstable_upright() {
    // one-link pendulum about a horizontal axis: ẍ = −(m·g·l / J)·sin… : A = [[0, 1], [k, −c]]
    let r = Robot::builtin("pendulum1").unwrap();
    let mut ws = DerivativesWorkspace::new(&r);
    let mut dw = DynamicsWorkspace::new(&r);
    for (q, stable) in [(-std::f64::consts::FRAC_PI_2, true), (std::f64::consts::FRAC_PI_2, false)] {
        let g = gravity_torques(&r, &mut dw, &[q], Motors::Model).unwrap().to_vec();
        let lin = linearize(&r, &mut ws, &[q], &[0.0], &g, RneaOptions::FULL).unwrap();
        assert!(lin.qdd[0].abs() < 1e-12, "equilibrium: qdd = {}", lin.qdd[0]);
        // the stiffness term ∂q̈/∂q: negative hanging, positive upright
        let k = lin.a[(1, 0)];
        assert_eq!(k < 0.0, stable, "q = {q}: dqdd/dq = {k}");
    }
}

#[test]
fn coulomb_kinks_are_flagged_and_get_the_one_sided_derivative() {
    for (k, (r, label)) in random_robots().iter().enumerate() {
        let n = r.dof();
        if r.joints().iter().all(|j| j.coulomb_link_side() == [0.0, 0.0]) {
            continue;
        }
        let (q, mut qd, qdd) = state(r, 700 + k as u64);
        let stopped = k % n;
        qd[stopped] = 0.0;
        let (mut ws, mut dw) = (DerivativesWorkspace::new(r), DynamicsWorkspace::new(r));
        let d = rnea_derivatives(r, &mut ws, &q, &qd, &qdd, RneaOptions::FULL).unwrap();
        let kinks: Vec<bool> = (0..n).map(|i| i == stopped).collect();
        assert_eq!(d.coulomb_kink, &kinks[..], "{label}");
        assert!(d.has_coulomb_kink());
        let dqd = owned(d.dtau_dqd);
        // the right-sided difference: both points on the side q̇ > 0, where Coulomb is flat
        let s = 1e-6;
        let mut at = |v: f64| {
            let mut x = qd.clone();
            x[stopped] = v;
            rnea(r, &mut dw, &q, &x, &qdd, RneaOptions::FULL).unwrap().to_vec()
        };
        let (a, b) = (at(s), at(2.0 * s));
        let col: Vec<f64> = (0..n).map(|i| dqd[(i, stopped)]).collect();
        let e = (0..n).fold(0.0f64, |m, i| m.max(((b[i] - a[i]) / s - col[i]).abs()));
        let scale = col.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        assert!(e < 1e-4 * scale, "{label}: one-sided {e:e}");
        // without friction no flag
        let d = rnea_derivatives(r, &mut ws, &q, &qd, &qdd, RneaOptions::RIGID).unwrap();
        assert!(!d.has_coulomb_kink());
        // forward dynamics carries the flag
        let f = forward_dynamics_derivatives(r, &mut ws, &q, &qd, &qdd, RneaOptions::FULL).unwrap();
        assert_eq!(f.coulomb_kink, &kinks[..]);
    }
}

#[test]
fn inputs_are_checked() {
    let r = Robot::builtin("puma560").unwrap();
    let mut ws = DerivativesWorkspace::new(&r);
    let z = [0.0; 6];
    let e = rnea_derivatives(&r, &mut ws, &[0.0; 5], &z, &z, RneaOptions::FULL).unwrap_err();
    assert!(matches!(e, DynamicsError::Input(_)), "{e}");
    let mut bad = z;
    bad[3] = f64::NAN;
    assert!(matches!(
        forward_dynamics_derivatives(&r, &mut ws, &z, &bad, &z, RneaOptions::FULL),
        Err(DynamicsError::Input(_))
    ));
    assert!(matches!(linearize(&r, &mut ws, &z, &z, &bad, RneaOptions::FULL), Err(DynamicsError::Input(_))));
    let other = Robot::builtin("planar3").unwrap();
    assert!(matches!(
        rnea_derivatives(&other, &mut ws, &[0.0; 3], &[0.0; 3], &[0.0; 3], RneaOptions::FULL),
        Err(DynamicsError::Input(linalg::InputError::WorkspaceMismatch { .. }))
    ));
}

/// Where the full-rotor-model reference (Pinocchio's augmented model) and this crate differ
/// by more than 1e-10, an independent derivative of this crate's `rnea` and forward dynamics
/// decides. τ and q̈ are quadratic in q̇ (friction linear, Coulomb flat while no q̇_i changes
/// sign), so a central difference in q̇ with a large step is exact up to rounding; in q a
/// Richardson-extrapolated five-point difference is good to ~1e-10 (rounding and truncation). (`rnea` matches the reference's `tau` to 1e-10,
/// and the reference generator's Lagrange check of `tau` agreed with Pinocchio to 3e-15.)
/// Ours agree with those differences to ~1e-13; the reference's full-model derivatives are
/// off by up to a few 1e-10 (e.g. pendulum3_rotor case 2, ∂τ₃/∂q̇₃: all axes parallel, so
/// exactly G²·B = 0.05, where the reference has 0.0500000120686).
#[test]
fn full_rotor_reference_cases_against_exact_differences_of_our_rnea() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference");
    for name in ["pendulum1_rotor", "pendulum3_rotor", "puma560_rotor"] {
        let reference = load_reference(dir.join(format!("{name}.json"))).unwrap();
        let text = std::fs::read_to_string(dir.join(format!("derivatives/{name}.derivatives.json"))).unwrap();
        let d: serde_json::Value = serde_json::from_str(&text).unwrap();
        let r = &reference.robot;
        let n = r.dof();
        let opts = RneaOptions::FULL;
        let (mut ws, mut dw) = (DerivativesWorkspace::new(r), DynamicsWorkspace::new(r));
        let mut worst = [(0.0f64, 0.0f64); 4];
        for (dc, c) in d["cases"].as_array().unwrap().iter().zip(&reference.cases) {
            if c.qd.contains(&0.0) {
                continue;
            }
            let h = c.qd.iter().fold(0.1f64, |m, x| m.min(0.5 * x.abs()));
            let exact_qd = |f: &mut dyn FnMut(&[f64]) -> Vec<f64>| {
                let mut out = Mat::zeros(n, n);
                let mut x = c.qd.clone();
                for j in 0..n {
                    x[j] = c.qd[j] + h;
                    let p = f(&x);
                    x[j] = c.qd[j] - h;
                    let m = f(&x);
                    x[j] = c.qd[j];
                    for i in 0..n {
                        out[(i, j)] = (p[i] - m[i]) / (2.0 * h);
                    }
                }
                out
            };
            let id = rnea_derivatives(r, &mut ws, &c.q, &c.qd, &c.qdd, opts).unwrap();
            let (dq, dqd) = (owned(id.dtau_dq), owned(id.dtau_dqd));
            let fwd = forward_dynamics_derivatives(r, &mut ws, &c.q, &c.qd, &c.tau_in, opts).unwrap();
            let (fq, fqd) = (owned(fwd.dqdd_dq), owned(fwd.dqdd_dqd));
            let independent = [
                jacobian_richardson(&c.q, n, 1e-2, |x| rnea(r, &mut dw, x, &c.qd, &c.qdd, opts).unwrap().to_vec()),
                exact_qd(&mut |x| rnea(r, &mut dw, &c.q, x, &c.qdd, opts).unwrap().to_vec()),
                jacobian_richardson(&c.q, n, 1e-2, |x| fd(r, x, &c.qd, &c.tau_in, opts)),
                exact_qd(&mut |x| fd(r, &c.q, x, &c.tau_in, opts)),
            ];
            for (k, (key, ours)) in
                [("dtau_dq", dq), ("dtau_dqd", dqd), ("dqdd_dq", fq), ("dqdd_dqd", fqd)].into_iter().enumerate()
            {
                let rows = dc[key].as_array().unwrap();
                let want = Mat::from_fn(n, n, |i, j| rows[i][j].as_f64().unwrap());
                let (eo, er) = (rel_max(&ours, &independent[k]), rel_max(&want, &independent[k]));
                worst[k] = (worst[k].0.max(eo), worst[k].1.max(er));
            }
        }
        for (key, (eo, er)) in ["dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd"].iter().zip(worst) {
            eprintln!("{name} {key}: vs independent differences, ours {eo:.1e}, reference {er:.1e}");
            // exact differences in q̇; in q the differences themselves are good to ~1e-10 only
            let tol = if key.ends_with("_dqd") { 1e-11 } else { 1e-9 };
            assert!(eo < tol, "{name} {key}: {eo:e}");
        }
    }
}
