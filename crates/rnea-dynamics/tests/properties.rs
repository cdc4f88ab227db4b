//! Cross-algorithm identities on seeded random robots: both DH conventions, mixed revolute
//! and prismatic joints, off-diagonal inertias, random base/tool, with and without rotors
//! (both rotor models) and friction.

use dh_model::{Convention, Robot};
use linalg::{AutoBackend, DenseBackend, InputError, Mat};
use proptest::prelude::*;
use rnea_dynamics::{
    DynamicsError, DynamicsWorkspace, Motors, RneaOptions, aba, aba_supports, aba_unchecked, bias_torques,
    coriolis_matrix, coriolis_torques, crba, friction_torques, gravity_torques, kinetic_energy, mass_matrix_rnea,
    potential_energy, rnea,
};
use test_kit::{
    RandomRobotOptions, SplitMix64, max_abs_mat, max_rel_err, max_rel_err_mat, random_configuration, random_robot,
    random_vector,
};

fn robot(seed: u64, n: usize, modified: bool, drives: bool, full: bool) -> Robot {
    random_robot(seed, n, RandomRobotOptions::dynamics(modified, drives, full))
}

struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

fn state(r: &Robot, seed: u64) -> State {
    let mut rng = SplitMix64::new(seed ^ 0x5eed);
    let n = r.dof();
    State {
        q: random_configuration(r, &mut rng),
        qd: random_vector(n, -2.0, 2.0, &mut rng),
        qdd: random_vector(n, -2.0, 2.0, &mut rng),
    }
}

fn motors_cases(drives: bool) -> &'static [Motors] {
    if drives { &[Motors::None, Motors::Model] } else { &[Motors::Model] }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0xd7a_2026),
        ..ProptestConfig::default()
    })]

    #[test]
    fn rnea_columns_equal_crba_symmetric_positive_definite(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        let mut chol = AutoBackend::with_capacity(n);
        for &motors in motors_cases(drives) {
            let a = mass_matrix_rnea(&r, &mut ws, &s.q, motors).unwrap().to_owned();
            let b = crba(&r, &mut ws, &s.q, motors).unwrap().to_owned();
            prop_assert!(max_rel_err_mat(a.as_ref(), b.as_ref()) < 1e-12, "rnea columns vs crba {:e}", max_rel_err_mat(a.as_ref(), b.as_ref()));
            prop_assert!(max_rel_err_mat(b.as_ref(), b.transpose()) == 0.0);
            prop_assert!(chol.cholesky(b.as_ref()).is_ok());
        }
    }

    #[test]
    fn mass_matrix_columns_are_rnea_calls_at_the_current_q_with_zero_velocity(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        for &motors in motors_cases(drives) {
            let m = mass_matrix_rnea(&r, &mut ws, &s.q, motors).unwrap().to_owned();
            let opts = RneaOptions { gravity: false, friction: false, motors };
            for i in 0..n {
                let mut e = vec![0.0; n];
                e[i] = 1.0;
                let col = rnea(&r, &mut ws, &s.q, &vec![0.0; n], &e, opts).unwrap();
                let mcol: Vec<f64> = (0..n).map(|k| m[(k, i)]).collect();
                prop_assert!(max_rel_err(&mcol, col) < 1e-14, "{:e}", max_rel_err(&mcol, col));
            }
        }
    }

    #[test]
    fn aba_inverts_rnea(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        // aba(q, q̇, rnea(q, q̇, q̈)) = q̈, wherever the ABA supports the model
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        for opts in [RneaOptions::FULL, RneaOptions::RIGID, RneaOptions::INERTIAL] {
            if !aba_supports(&r, opts) {
                continue;
            }
            let tau = rnea(&r, &mut ws, &s.q, &s.qd, &s.qdd, opts).unwrap().to_vec();
            let qdd = aba(&r, &mut ws, &s.q, &s.qd, &tau, opts).unwrap().to_vec();
            prop_assert!(max_rel_err(&qdd, &s.qdd) < 1e-10, "{:e}", max_rel_err(&qdd, &s.qdd));
            prop_assert_eq!(aba_unchecked(&r, &mut ws, &s.q, &s.qd, &tau, opts), qdd.as_slice());
            prop_assert_eq!(ws.qdd(), qdd.as_slice());
        }
    }

    #[test]
    fn tau_is_mass_times_qdd_plus_bias(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        for opts in [RneaOptions::FULL, RneaOptions::RIGID, RneaOptions::INERTIAL] {
            let tau = rnea(&r, &mut ws, &s.q, &s.qd, &s.qdd, opts).unwrap().to_vec();
            let bias = bias_torques(&r, &mut ws, &s.q, &s.qd, opts).unwrap().to_vec();
            let m = crba(&r, &mut ws, &s.q, opts.motors).unwrap();
            let want: Vec<f64> = (0..n).map(|i| (0..n).map(|j| m[(i, j)] * s.qdd[j]).sum::<f64>() + bias[i]).collect();
            prop_assert!(max_rel_err(&tau, &want) < 1e-12, "{:e}", max_rel_err(&tau, &want));
        }
    }

    #[test]
    fn bias_is_coriolis_plus_gravity_plus_friction(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>(), full in any::<bool>()
    ) {
        let r = robot(seed, n, modified, true, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        let mut f = vec![0.0; n];
        friction_torques(&r, &s.qd, &mut f).unwrap();
        let c = coriolis_torques(&r, &mut ws, &s.q, &s.qd, Motors::Model).unwrap().to_vec();
        let g = gravity_torques(&r, &mut ws, &s.q, Motors::Model).unwrap().to_vec();
        let b = bias_torques(&r, &mut ws, &s.q, &s.qd, RneaOptions::FULL).unwrap();
        let want: Vec<f64> = (0..n).map(|i| c[i] + g[i] + f[i]).collect();
        prop_assert!(max_rel_err(b, &want) < 1e-12);
    }

    #[test]
    fn coriolis_matrix_reproduces_the_coriolis_vector_and_mdot_minus_2c_is_skew(
        seed in any::<u64>(), n in 1usize..8, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        for &motors in motors_cases(drives) {
            let c = coriolis_matrix(&r, &mut ws, &s.q, &s.qd, motors).unwrap().to_owned();
            let cqd: Vec<f64> = (0..n).map(|i| (0..n).map(|j| c[(i, j)] * s.qd[j]).sum()).collect();
            let h = coriolis_torques(&r, &mut ws, &s.q, &s.qd, motors).unwrap();
            prop_assert!(max_rel_err(&cqd, h) < 1e-12, "C·q̇ {:e}", max_rel_err(&cqd, h));
            // Ṁ along q̇ by a central difference (step 1e-6: error ~1e-11 relative)
            let eps = 1e-6;
            let qp: Vec<f64> = s.q.iter().zip(&s.qd).map(|(q, v)| q + eps * v).collect();
            let qm: Vec<f64> = s.q.iter().zip(&s.qd).map(|(q, v)| q - eps * v).collect();
            let mp = crba(&r, &mut ws, &qp, motors).unwrap().to_owned();
            let mm = crba(&r, &mut ws, &qm, motors).unwrap().to_owned();
            let n_mat = Mat::from_fn(n, n, |i, j| (mp[(i, j)] - mm[(i, j)]) / (2.0 * eps) - 2.0 * c[(i, j)]);
            let skew_err = Mat::from_fn(n, n, |i, j| n_mat[(i, j)] + n_mat[(j, i)]);
            prop_assert!(max_abs_mat(skew_err.as_ref()) < 1e-6 * (1.0 + max_abs_mat(c.as_ref())), "skew {:e}", max_abs_mat(skew_err.as_ref()));
        }
    }

    #[test]
    fn kinetic_energy_is_half_qd_m_qd(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        for &motors in motors_cases(drives) {
            let m = crba(&r, &mut ws, &s.q, motors).unwrap();
            let want: f64 = (0..n).map(|i| (0..n).map(|j| 0.5 * s.qd[i] * m[(i, j)] * s.qd[j]).sum::<f64>()).sum();
            let t = kinetic_energy(&r, &mut ws, &s.q, &s.qd, motors).unwrap();
            prop_assert!((t - want).abs() < 1e-12 * (1.0 + want.abs()));
        }
    }

    #[test]
    fn gravity_torques_are_the_gradient_of_the_potential_energy(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        for &motors in motors_cases(drives) {
            let g = gravity_torques(&r, &mut ws, &s.q, motors).unwrap().to_vec();
            let eps = 1e-6;
            let grad: Vec<f64> = (0..n).map(|i| {
                let (mut qp, mut qm) = (s.q.clone(), s.q.clone());
                qp[i] += eps;
                qm[i] -= eps;
                (potential_energy(&r, &mut ws, &qp, motors).unwrap() - potential_energy(&r, &mut ws, &qm, motors).unwrap())
                    / (2.0 * eps)
            }).collect();
            prop_assert!(max_rel_err(&grad, &g) < 1e-8, "{:e}", max_rel_err(&grad, &g));
        }
    }

    #[test]
    fn power_balance(
        seed in any::<u64>(), n in 1usize..8, modified in any::<bool>(), drives in any::<bool>(), full in any::<bool>()
    ) {
        // q̇ᵀτ = dE/dt + q̇ᵀτ_f along q(t) = q + q̇·t + ½·q̈·t², E = T + V
        let r = robot(seed, n, modified, drives, full);
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        let tau = rnea(&r, &mut ws, &s.q, &s.qd, &s.qdd, RneaOptions::FULL).unwrap().to_vec();
        let mut f = vec![0.0; n];
        friction_torques(&r, &s.qd, &mut f).unwrap();
        let mut energy = |t: f64| {
            let q: Vec<f64> = (0..n).map(|i| s.q[i] + s.qd[i] * t + 0.5 * s.qdd[i] * t * t).collect();
            let qd: Vec<f64> = (0..n).map(|i| s.qd[i] + s.qdd[i] * t).collect();
            kinetic_energy(&r, &mut ws, &q, &qd, Motors::Model).unwrap() + potential_energy(&r, &mut ws, &q, Motors::Model).unwrap()
        };
        let h = 1e-5;
        let de_dt = (energy(h) - energy(-h)) / (2.0 * h);
        let power: f64 = s.qd.iter().zip(&tau).map(|(v, t)| v * t).sum();
        let friction_power: f64 = s.qd.iter().zip(&f).map(|(v, t)| v * t).sum();
        prop_assert!((power - de_dt - friction_power).abs() < 1e-6 * (1.0 + power.abs()), "{power} {de_dt} {friction_power}");
    }

    #[test]
    fn rotor_free_model_equals_rigid_plus_reflected_diagonal(
        seed in any::<u64>(), n in 1usize..9, modified in any::<bool>()
    ) {
        // rotors with inertia but no mass in the reflected model: M = M_rigid + diag(G²·Jm)
        let mut spec = test_kit::random_robot_spec(seed, n, RandomRobotOptions {
            convention: if modified { Convention::Modified } else { Convention::Standard },
            drives: true, ..RandomRobotOptions::default()
        });
        for j in &mut spec.joints { j.motor_mass = 0.0; }
        let r = Robot::new(&spec).unwrap();
        let s = state(&r, seed);
        let mut ws = DynamicsWorkspace::new(&r);
        prop_assert!(!ws.has_rotor_coupling());
        let m = crba(&r, &mut ws, &s.q, Motors::Model).unwrap().to_owned();
        let mr = crba(&r, &mut ws, &s.q, Motors::None).unwrap().to_owned();
        let want = Mat::from_fn(n, n, |i, j| mr[(i, j)] + if i == j { r.joints()[i].reflected_inertia() } else { 0.0 });
        prop_assert!(max_rel_err_mat(m.as_ref(), want.as_ref()) < 1e-14);
    }
}

#[test]
fn static_joint_reactions_carry_the_weight() {
    // at rest, joint 1 carries the whole arm: its force is −Σm·g (in its frame)
    for modified in [false, true] {
        for seed in 0..10 {
            let r = robot(seed, 6, modified, false, false);
            let s = state(&r, seed);
            let mut ws = DynamicsWorkspace::new(&r);
            let zeros = vec![0.0; 6];
            let tau = rnea(&r, &mut ws, &s.q, &zeros, &zeros, RneaOptions::RIGID).unwrap().to_vec();
            let total: f64 = r.joints().iter().map(|j| j.link().mass).sum();
            let f0 = ws.joint_forces()[0];
            // joint 1's frame is {0} (standard) or {1} (modified): map the weight into it
            let g0 = r.base().matrix3.transpose() * r.gravity();
            let weight = if modified {
                let j = &r.joints()[0];
                let (theta, _) = j.dh_variables(s.q[0]);
                let rot = linalg::DMat3::from_rotation_x(j.alpha()) * linalg::DMat3::from_rotation_z(theta);
                rot.transpose() * g0 * -total
            } else {
                g0 * -total
            };
            assert!((f0 - weight).length() < 1e-10 * (1.0 + weight.length()), "{f0} vs {weight}");
            for (i, j) in r.joints().iter().enumerate() {
                let z = if j.is_revolute() { ws.joint_moments()[i].z } else { ws.joint_forces()[i].z };
                assert!((z - tau[i]).abs() < 1e-12 * (1.0 + tau[i].abs()));
            }
        }
    }
}

#[test]
fn inputs_are_checked() {
    let r = Robot::builtin("puma560").unwrap();
    let mut ws = DynamicsWorkspace::new(&r);
    let ok = [0.0; 6];
    let bad_len = [0.0; 5];
    let nan = [0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0];
    assert!(matches!(
        rnea(&r, &mut ws, &bad_len, &ok, &ok, RneaOptions::FULL),
        Err(rnea_dynamics::DynamicsError::Input(_))
    ));
    assert!(matches!(
        rnea(&r, &mut ws, &ok, &nan, &ok, RneaOptions::FULL),
        Err(rnea_dynamics::DynamicsError::Input(_))
    ));
    assert!(matches!(
        rnea(&r, &mut ws, &ok, &ok, &nan, RneaOptions::FULL),
        Err(rnea_dynamics::DynamicsError::Input(_))
    ));
    assert!(crba(&r, &mut ws, &nan, Motors::Model).is_err());
    assert!(mass_matrix_rnea(&r, &mut ws, &bad_len, Motors::Model).is_err());
    assert!(coriolis_matrix(&r, &mut ws, &ok, &bad_len, Motors::Model).is_err());
    assert!(kinetic_energy(&r, &mut ws, &ok, &nan, Motors::Model).is_err());
    assert!(potential_energy(&r, &mut ws, &nan, Motors::Model).is_err());
    let mut out = [0.0; 5];
    assert!(friction_torques(&r, &ok, &mut out).is_err());
    let other = Robot::builtin("panda").unwrap();
    let e = rnea(&other, &mut ws, &[0.0; 7], &[0.0; 7], &[0.0; 7], RneaOptions::FULL).unwrap_err();
    assert_eq!(e, DynamicsError::Input(InputError::WorkspaceMismatch { workspace: 6, robot: 7 }));
    assert!(e.to_string().contains("6 joints"));
    let e = aba(&r, &mut ws, &ok, &ok, &bad_len, RneaOptions::FULL).unwrap_err();
    assert_eq!(e, DynamicsError::Input(InputError::DimensionMismatch { what: "tau", expected: 6, got: 5 }));
    assert!(matches!(
        aba(&r, &mut ws, &nan, &ok, &ok, RneaOptions::FULL),
        Err(DynamicsError::Input(InputError::NonFinite { what: "q", index: 1, .. }))
    ));
    assert!(aba(&other, &mut ws, &[0.0; 7], &[0.0; 7], &[0.0; 7], RneaOptions::FULL).is_err());
    let wrench =
        rnea_dynamics::EndEffectorWrench { force: linalg::DVec3::new(0.0, f64::NAN, 0.0), ..Default::default() };
    assert!(matches!(
        rnea_dynamics::rnea_with_wrench(&r, &mut ws, &ok, &ok, &ok, RneaOptions::FULL, &wrench),
        Err(DynamicsError::Input(InputError::NonFinite { what: "wrench", index: 1, .. }))
    ));
}

#[test]
fn aba_refuses_what_it_cannot_model() {
    // the full rotor model with rotor inertias on moving links
    let r = robot(11, 4, false, true, true);
    assert!(r.has_rotor_coupling() && !aba_supports(&r, RneaOptions::FULL) && aba_supports(&r, RneaOptions::RIGID));
    let mut ws = DynamicsWorkspace::new(&r);
    let z = [0.0; 4];
    assert!(matches!(
        aba(&r, &mut ws, &z, &z, &z, RneaOptions::FULL),
        Err(DynamicsError::Unsupported { algorithm: "aba", .. })
    ));
    assert!(aba(&r, &mut ws, &z, &z, &z, RneaOptions::RIGID).is_ok());
    // a massless tip link without rotor inertia has no inertia at all
    let r = Robot::from_toml_str("[[joints]]\na = 1.0\nmass = 1.0\n[[joints]]\na = 1.0\nmass = 0.0\n").unwrap();
    let mut ws = DynamicsWorkspace::new(&r);
    let e = aba(&r, &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 2], RneaOptions::RIGID).unwrap_err();
    assert!(matches!(e, DynamicsError::Singular { joint: 1, .. }), "{e:?}");
    assert!(e.to_string().starts_with("joint 2 has no effective inertia"), "{e}");
}

#[test]
fn long_chains_crba_in_the_base_frame_equals_rnea_columns() {
    // chains from rnea_dynamics::BASE_FRAME_FROM joints on take the base-frame CRBA
    for (k, n) in [rnea_dynamics::BASE_FRAME_FROM, 13, 24, 40].into_iter().enumerate() {
        for modified in [false, true] {
            for (drives, full) in [(false, false), (true, false), (true, true)] {
                let seed = 100 + k as u64;
                let r = robot(seed, n, modified, drives, full);
                let s = state(&r, seed);
                let mut ws = DynamicsWorkspace::new(&r);
                for &motors in motors_cases(drives) {
                    let a = mass_matrix_rnea(&r, &mut ws, &s.q, motors).unwrap().to_owned();
                    let b = crba(&r, &mut ws, &s.q, motors).unwrap().to_owned();
                    assert!(
                        max_rel_err_mat(a.as_ref(), b.as_ref()) < 1e-12,
                        "n {n} modified {modified} {motors:?}: {:e}",
                        max_rel_err_mat(a.as_ref(), b.as_ref())
                    );
                }
            }
        }
    }
}
