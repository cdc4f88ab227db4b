//! Forward dynamics against the reference data: every file, every case, every method that
//! supports the file's model.

use dh_model::{
    RandomRobotOptions, RotorModel, SplitMix64, load_reference, random_configuration, random_robot, random_vector,
};
use fdyn_sim::{DynamicsError, FdMethod, FdWorkspace, RneaOptions, SimError, forward_dynamics};
use linalg::InputError;
use rnea_dynamics::{DynamicsWorkspace, aba_supports, rnea};

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

fn reference_files() -> Vec<std::path::PathBuf> {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    v
}

const METHODS: [FdMethod; 4] = [FdMethod::RneaColumns, FdMethod::Crba, FdMethod::Aba, FdMethod::Auto];

#[test]
fn every_method_matches_qdd_fd_and_qdd_fd_rigid() {
    let files = reference_files();
    assert!(files.len() >= 8, "reference files missing: {files:?}");
    let mut checked_full = 0;
    for path in files {
        let r = load_reference(&path).unwrap();
        let robot = &r.robot;
        let mut ws = FdWorkspace::new(robot);
        for (k, case) in r.cases.iter().enumerate() {
            for method in METHODS {
                for (opts, key) in [(RneaOptions::RIGID, "qdd_fd_rigid"), (RneaOptions::FULL, "qdd_fd")] {
                    let want = case.vector(key).unwrap();
                    let got = forward_dynamics(robot, &mut ws, method, &case.q, &case.qd, &case.tau_in, opts);
                    if method == FdMethod::Aba && !aba_supports(robot, opts) {
                        assert!(
                            matches!(got, Err(SimError::Dynamics(DynamicsError::Unsupported { .. }))),
                            "{}: {got:?}",
                            path.display()
                        );
                        continue;
                    }
                    let got = got.unwrap();
                    let e = rel(got, want);
                    assert!(e < 1e-10, "{} case {k} {method:?} {key}: {e:e}", path.display());
                    if key == "qdd_fd" && robot.has_rotor_coupling() {
                        checked_full += 1;
                    }
                }
            }
        }
    }
    assert!(checked_full > 0);
}

#[test]
fn methods_agree_and_round_trip_through_rnea_on_random_robots() {
    let mut rng = SplitMix64::new(17);
    for seed in 0..24u64 {
        let n = 1 + (seed as usize % 9);
        let opts_robot = RandomRobotOptions {
            convention: if seed % 2 == 0 { dh_model::Convention::Standard } else { dh_model::Convention::Modified },
            drives: seed % 3 != 0,
            rotor_model: if seed % 4 == 1 { RotorModel::Full } else { RotorModel::Reflected },
            ..RandomRobotOptions::default()
        };
        let robot = random_robot(seed, n, opts_robot);
        let mut ws = FdWorkspace::new(&robot);
        let mut dyn_ws = DynamicsWorkspace::new(&robot);
        for _ in 0..5 {
            let q = random_configuration(&robot, &mut rng);
            let qd = random_vector(n, -2.0, 2.0, &mut rng);
            let tau = random_vector(n, -20.0, 20.0, &mut rng);
            for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
                let base = forward_dynamics(&robot, &mut ws, FdMethod::Crba, &q, &qd, &tau, opts).unwrap().to_vec();
                // τ = RNEA(q, q̇, FD(q, q̇, τ))
                let back = rnea(&robot, &mut dyn_ws, &q, &qd, &base, opts).unwrap();
                assert!(rel(back, &tau) < 1e-10, "seed {seed}: round trip {:e}", rel(back, &tau));
                for method in [FdMethod::RneaColumns, FdMethod::Aba] {
                    match forward_dynamics(&robot, &mut ws, method, &q, &qd, &tau, opts) {
                        Ok(qdd) => assert!(rel(qdd, &base) < 1e-10, "seed {seed} {method:?}: {:e}", rel(qdd, &base)),
                        Err(SimError::Dynamics(DynamicsError::Unsupported { .. })) => {
                            assert!(method == FdMethod::Aba && !aba_supports(&robot, opts));
                        }
                        Err(e) => panic!("seed {seed} {method:?}: {e}"),
                    }
                }
            }
        }
    }
}

#[test]
fn bad_inputs_are_errors() {
    let robot = dh_model::Robot::builtin("puma560").unwrap();
    let mut ws = FdWorkspace::new(&robot);
    let z = [0.0; 6];
    for method in METHODS {
        assert!(matches!(
            forward_dynamics(&robot, &mut ws, method, &[0.0; 5], &z, &z, RneaOptions::FULL),
            Err(SimError::Input(InputError::DimensionMismatch { what: "q", expected: 6, got: 5 }))
        ));
        let mut nan = z;
        nan[3] = f64::NAN;
        assert!(matches!(
            forward_dynamics(&robot, &mut ws, method, &z, &nan, &z, RneaOptions::FULL),
            Err(SimError::Input(InputError::NonFinite { what: "qd", index: 3, .. }))
        ));
        let other = dh_model::Robot::builtin("planar3").unwrap();
        assert!(matches!(
            forward_dynamics(&other, &mut ws, method, &[0.0; 3], &[0.0; 3], &[0.0; 3], RneaOptions::FULL),
            Err(SimError::Input(InputError::WorkspaceMismatch { workspace: 6, robot: 3 }))
        ));
    }
    // the full rotor model with coupling: ABA refuses, the others handle it
    let pendulum = dh_model::Robot::builtin("pendulum3").unwrap();
    let mut ws = FdWorkspace::new(&pendulum);
    let z = [0.0; 3];
    let e = forward_dynamics(&pendulum, &mut ws, FdMethod::Aba, &z, &z, &z, RneaOptions::FULL).unwrap_err();
    assert!(matches!(e, SimError::Dynamics(DynamicsError::Unsupported { algorithm: "aba", .. })), "{e:?}");
    assert!(e.to_string().contains("full rotor model"), "{e}");
    assert_eq!(FdMethod::Auto.resolve(&pendulum, RneaOptions::FULL), FdMethod::Crba);
    assert!(forward_dynamics(&pendulum, &mut ws, FdMethod::Aba, &z, &z, &z, RneaOptions::RIGID).is_ok());
}
