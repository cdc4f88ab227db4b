//! Forward dynamics against the reference data: every file, every case, every method that
//! supports the file's model.

use dh_model::RotorModel;
use linalg::InputError;
use rnea_dynamics::{
    DynamicsError, DynamicsWorkspace, FdMethod, FdWorkspace, RneaOptions, aba_supports, forward_dynamics, rnea,
};
use test_kit::quantity::{Checked, Tol, Via, for_each_case};
use test_kit::{RandomRobotOptions, SplitMix64, max_rel_err, random_configuration, random_robot, random_vector};

const METHODS: [FdMethod; 4] = [FdMethod::RneaColumns, FdMethod::Crba, FdMethod::Aba, FdMethod::Auto];

#[test]
fn every_method_matches_qdd_fd_and_qdd_fd_rigid() {
    let mut checked_full = 0;
    for_each_case(|case, eval| {
        for method in METHODS {
            for (opts, key) in [(RneaOptions::RIGID, "qdd_fd_rigid"), (RneaOptions::FULL, "qdd_fd")] {
                // ABA refuses the full rotor model with coupling (and only ABA, only that model)
                let refused = method == FdMethod::Aba && !aba_supports(case.robot, opts);
                match eval.check(case, key, Via::ForwardDynamics(method), Tol::Rel(1e-10)) {
                    Checked::Passed(_) => assert!(!refused, "{}: ABA must refuse this model", case.at(key)),
                    Checked::Unsupported(why) => assert!(refused, "{}: {why}", case.at(key)),
                    Checked::Absent => panic!("{}: missing from the reference file", case.at(key)),
                }
                if key == "qdd_fd" && !refused && case.robot.has_rotor_coupling() {
                    checked_full += 1;
                }
            }
        }
    });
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
                assert!(max_rel_err(back, &tau) < 1e-10, "seed {seed}: round trip {:e}", max_rel_err(back, &tau));
                for method in [FdMethod::RneaColumns, FdMethod::Aba] {
                    match forward_dynamics(&robot, &mut ws, method, &q, &qd, &tau, opts) {
                        Ok(qdd) => assert!(
                            max_rel_err(qdd, &base) < 1e-10,
                            "seed {seed} {method:?}: {:e}",
                            max_rel_err(qdd, &base)
                        ),
                        Err(DynamicsError::Unsupported { .. }) => {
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
            Err(DynamicsError::Input(InputError::DimensionMismatch { what: "q", expected: 6, got: 5 }))
        ));
        let mut nan = z;
        nan[3] = f64::NAN;
        assert!(matches!(
            forward_dynamics(&robot, &mut ws, method, &z, &nan, &z, RneaOptions::FULL),
            Err(DynamicsError::Input(InputError::NonFinite { what: "qd", index: 3, .. }))
        ));
        let other = dh_model::Robot::builtin("planar3").unwrap();
        assert!(matches!(
            forward_dynamics(&other, &mut ws, method, &[0.0; 3], &[0.0; 3], &[0.0; 3], RneaOptions::FULL),
            Err(DynamicsError::Input(InputError::WorkspaceMismatch { workspace: 6, robot: 3 }))
        ));
    }
    // the full rotor model with coupling: ABA refuses, the others handle it
    let pendulum = dh_model::Robot::builtin("pendulum3").unwrap();
    let mut ws = FdWorkspace::new(&pendulum);
    let z = [0.0; 3];
    let e = forward_dynamics(&pendulum, &mut ws, FdMethod::Aba, &z, &z, &z, RneaOptions::FULL).unwrap_err();
    assert!(matches!(e, DynamicsError::Unsupported { algorithm: "aba", .. }), "{e:?}");
    assert!(e.to_string().contains("full rotor model"), "{e}");
    assert_eq!(FdMethod::Auto.resolve(&pendulum, RneaOptions::FULL), FdMethod::Crba);
    assert!(forward_dynamics(&pendulum, &mut ws, FdMethod::Aba, &z, &z, &z, RneaOptions::RIGID).is_ok());
}
