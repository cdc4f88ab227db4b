//! The CRBA and ABA lane kernels (`mass_matrix`, `forward_dynamics`): bad entries named at
//! every lane position, the lowest bad row whatever the argument, the scalar kernel's errors,
//! exact symmetry, the lane widths against each other, and the long-chain fallback.

use batch::{BatchError, BatchModel, Lanes};
use dh_model::{Convention, InertiaSpec, Robot, RotorModel};
use rnea_dynamics::{DynamicsWorkspace, Motors};
use test_kit::random::{RandomRobotOptions, random_robot, random_robot_spec};

use crate::support::{all_lanes, assert_rows_close, robots, simd_lanes, states};

fn test_robots() -> Vec<Robot> {
    let modified = RandomRobotOptions {
        convention: Convention::Modified,
        drives: true,
        rotor_model: RotorModel::Reflected,
        ..RandomRobotOptions::default()
    };
    vec![Robot::builtin("panda").unwrap(), random_robot(31, 5, modified)]
}

/// `mass_matrix`, `mass_matrix_rigid` and `forward_dynamics` on `s`, their errors.
fn errors(m: &BatchModel, s: &crate::support::States) -> [BatchError; 3] {
    let n = m.dof();
    let rows = s.q.len() / n;
    let mut mm = vec![0.0; rows * n * n];
    let mut qdd = vec![0.0; rows * n];
    [
        batch::mass_matrix(m, &s.q, &mut mm).unwrap_err(),
        batch::mass_matrix_rigid(m, &s.q, &mut mm).unwrap_err(),
        batch::forward_dynamics(m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap_err(),
    ]
}

#[test]
fn a_bad_entry_is_named_at_every_lane_position() {
    // 17 rows: every position in lane groups of 1, 2, 4 and 8, and a partial last group
    let rows = 17;
    for robot in test_robots() {
        let n = robot.dof();
        for pos in 0..rows {
            let col = pos % n;
            let mut s = states(&robot, rows, 5);
            s.q[pos * n + col] = f64::NAN;
            for lanes in all_lanes() {
                let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
                for e in errors(&m, &s) {
                    assert_eq!(e.to_string(), format!("row {pos}: `q[{col}]` is not finite (NaN)"), "{lanes:?}");
                }
            }
            let mut s = states(&robot, rows, 5);
            s.qd[pos * n + col] = f64::INFINITY;
            s.tau[pos * n + (col + 1) % n] = f64::NAN;
            for lanes in all_lanes() {
                let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
                let mut qdd = vec![0.0; rows * n];
                let e = batch::forward_dynamics_rigid(&m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap_err();
                // q̇ before τ within a row, as the scalar kernel checks them
                assert_eq!(e.to_string(), format!("row {pos}: `qd[{col}]` is not finite (inf)"), "{lanes:?}");
            }
        }
    }
}

#[test]
fn the_lowest_bad_row_wins_whatever_the_argument() {
    let rows = 40;
    for robot in test_robots() {
        let n = robot.dof();
        let mut s = states(&robot, rows, 6);
        s.q[30 * n] = f64::NAN;
        s.qd[20 * n + 1] = f64::NAN;
        s.tau[11 * n + 2] = f64::NEG_INFINITY;
        for lanes in all_lanes() {
            let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
            let mut qdd = vec![0.0; rows * n];
            let e = batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap_err();
            assert_eq!(e.to_string(), "row 11: `tau[2]` is not finite (-inf)", "{lanes:?}");
            // the RNEA's third argument is q̈: its bad entry in row 11 comes first too
            let mut tau = vec![0.0; rows * n];
            let e = batch::rnea(&m, &s.q, &s.qd, &s.tau, &mut tau).unwrap_err();
            assert_eq!(e.to_string(), "row 11: `qdd[2]` is not finite (-inf)", "{lanes:?}");
            let e = batch::bias(&m, &s.q, &s.qd, &mut tau).unwrap_err();
            assert_eq!(e.to_string(), "row 20: `qd[1]` is not finite (NaN)", "{lanes:?}");
        }
    }
}

#[test]
fn a_joint_without_inertia_is_the_scalar_kernels_error() {
    // the tip link massless and without rotor: D = 0 at the last joint in every row
    let opts = RandomRobotOptions { drives: true, ..RandomRobotOptions::default() };
    for convention in [Convention::Standard, Convention::Modified] {
        let mut spec = random_robot_spec(12, 4, RandomRobotOptions { convention, ..opts });
        let tip = spec.joints.last_mut().unwrap();
        (tip.mass, tip.inertia, tip.motor_inertia, tip.motor_mass) = (0.0, InertiaSpec::default(), 0.0, 0.0);
        let robot = Robot::new(&spec).unwrap();
        let n = robot.dof();
        let rows = 9;
        let s = states(&robot, rows, 8);
        let mut qdd = vec![0.0; rows * n];
        let per_row = BatchModel::new(&robot).unwrap().with_lanes(Lanes::PerRow);
        let want = batch::forward_dynamics(&per_row, &s.q, &s.qd, &s.tau, &mut qdd).unwrap_err();
        assert_eq!(want.row(), Some(0), "{want}");
        for lanes in simd_lanes() {
            let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
            let got = batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap_err();
            assert_eq!(got, want, "{convention:?} {lanes:?}");
        }
    }
}

#[test]
fn mass_matrices_are_exactly_symmetric() {
    for (label, robot) in robots() {
        let n = robot.dof();
        let rows = 11;
        let s = states(&robot, rows, 9);
        for lanes in simd_lanes() {
            let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
            let mut mm = vec![0.0; rows * n * n];
            batch::mass_matrix(&m, &s.q, &mut mm).unwrap();
            for (row, a) in mm.chunks(n * n).enumerate() {
                for r in 0..n {
                    for c in 0..r {
                        assert_eq!(a[r * n + c].to_bits(), a[c * n + r].to_bits(), "{label} {lanes:?} row {row}");
                    }
                }
            }
        }
    }
}

#[test]
fn the_lane_widths_agree() {
    for (label, robot) in robots() {
        let n = robot.dof();
        let rows = 37;
        let s = states(&robot, rows, 10);
        let run = |lanes: Lanes| {
            let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
            let (mut mm, mut mr) = (vec![0.0; rows * n * n], vec![0.0; rows * n * n]);
            let (mut fd, mut fr) = (vec![0.0; rows * n], vec![0.0; rows * n]);
            batch::mass_matrix(&m, &s.q, &mut mm).unwrap();
            batch::mass_matrix_rigid(&m, &s.q, &mut mr).unwrap();
            batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut fd).unwrap();
            batch::forward_dynamics_rigid(&m, &s.q, &s.qd, &s.tau, &mut fr).unwrap();
            (mm, mr, fd, fr)
        };
        let per_row = run(Lanes::PerRow);
        for lanes in simd_lanes() {
            let got = run(lanes);
            let at = |what: &str| format!("{label} {lanes:?}: {what}");
            assert_rows_close(&at("mass_matrix"), &got.0, &per_row.0, n * n);
            assert_rows_close(&at("mass_matrix_rigid"), &got.1, &per_row.1, n * n);
            assert_rows_close(&at("forward_dynamics"), &got.2, &per_row.2, n);
            assert_rows_close(&at("forward_dynamics_rigid"), &got.3, &per_row.3, n);
        }
    }
}

#[test]
fn long_chains_equal_the_scalar_kernel() {
    // from rnea_dynamics::BASE_FRAME_FROM joints on, the lane kernel's base-frame variant (as
    // the scalar kernel's); past 32 joints the scalar kernel per row
    let mut seed = 76;
    for n in [rnea_dynamics::BASE_FRAME_FROM + 2, 32, 33] {
        for convention in [Convention::Standard, Convention::Modified] {
            seed += 1;
            let opts =
                RandomRobotOptions { convention, drives: true, rotor_model: RotorModel::Full, ..Default::default() };
            let robot = random_robot(seed, n, opts);
            let rows = 13;
            let s = states(&robot, rows, 11);
            let mut ws = DynamicsWorkspace::new(&robot);
            for motors in [Motors::Model, Motors::None] {
                let mut want = Vec::new();
                for q in s.q.chunks(n) {
                    let mm = rnea_dynamics::crba(&robot, &mut ws, q, motors).unwrap();
                    for r in 0..n {
                        for c in 0..n {
                            want.push(mm[(r, c)]);
                        }
                    }
                }
                for lanes in all_lanes() {
                    let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
                    let mut mm = vec![0.0; rows * n * n];
                    if motors == Motors::Model {
                        batch::mass_matrix(&m, &s.q, &mut mm).unwrap();
                    } else {
                        batch::mass_matrix_rigid(&m, &s.q, &mut mm).unwrap();
                    }
                    assert_rows_close(&format!("n = {n} {convention:?} {motors:?} {lanes:?}"), &mm, &want, n * n);
                }
            }
        }
    }
}

#[test]
fn each_lane_choice_runs_at_its_width_and_the_narrower_ones_match_the_scalar_kernel() {
    assert_eq!(Lanes::One.width(), 1);
    assert_eq!(Lanes::PerRow.width(), 1);
    assert!(Lanes::Sse42.width() <= Lanes::Avx2.width() && Lanes::Avx2.width() <= Lanes::Auto.width());
    #[cfg(target_arch = "x86_64")]
    {
        let has = |f: &[bool]| f.iter().all(|&x| x);
        let v2 = has(&[
            is_x86_feature_detected!("sse4.2"),
            is_x86_feature_detected!("ssse3"),
            is_x86_feature_detected!("popcnt"),
        ]);
        let v3 = v2
            && has(&[
                is_x86_feature_detected!("avx2"),
                is_x86_feature_detected!("fma"),
                is_x86_feature_detected!("bmi1"),
                is_x86_feature_detected!("bmi2"),
                is_x86_feature_detected!("lzcnt"),
            ]);
        assert_eq!(Lanes::Avx2.width(), if v3 { 4 } else { Lanes::Auto.width() });
        assert_eq!(Lanes::Sse42.width(), if v2 { 2 } else { Lanes::Auto.width() });
        // pulp detects AVX-512 and AVX2; SSE 4.2 is the batch crate's own step below them
        let least = if v3 {
            4
        } else if v2 {
            2
        } else {
            1
        };
        assert!(Lanes::Auto.width() >= least);
    }
    // each choice runs its own dispatch: FK, RNEA, the mass matrix and the ABA through it,
    // against the scalar path, 13 rows (a partial last group at 2, 4 and 8 lanes)
    let robot = Robot::builtin("panda").unwrap();
    let n = robot.dof();
    let rows = 13;
    let s = states(&robot, rows, 12);
    let run = |lanes: Lanes| {
        let m = BatchModel::new(&robot).unwrap().with_lanes(lanes);
        let (mut t, mut tau) = (vec![0.0; rows * 16], vec![0.0; rows * n]);
        let (mut mm, mut qdd) = (vec![0.0; rows * n * n], vec![0.0; rows * n]);
        batch::fk(&m, &s.q, &mut t).unwrap();
        batch::rnea(&m, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
        batch::mass_matrix(&m, &s.q, &mut mm).unwrap();
        batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap();
        (t, tau, mm, qdd)
    };
    let want = run(Lanes::PerRow);
    for lanes in [Lanes::Avx2, Lanes::Sse42] {
        let got = run(lanes);
        assert_rows_close(&format!("fk {lanes:?}"), &got.0, &want.0, 16);
        assert_rows_close(&format!("rnea {lanes:?}"), &got.1, &want.1, n);
        assert_rows_close(&format!("mass_matrix {lanes:?}"), &got.2, &want.2, n * n);
        assert_rows_close(&format!("forward_dynamics {lanes:?}"), &got.3, &want.3, n);
    }
}
