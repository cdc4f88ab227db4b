//! Every batch function equals its scalar kernel, row by row, on every reference robot and on
//! random robots of every kind, for N = 0, 1, lane-width remainders and several chunks.

use batch::{BatchModel, Lanes};
use dh_model::Robot;
use kinematics::KinematicsWorkspace;
use rnea_dynamics::{DynamicsWorkspace, FdMethod, FdWorkspace, Motors, RneaOptions};

use crate::support::{ROWS, States, all_lanes, assert_rows_close, robots, states};

/// The scalar kernels' results for every row, concatenated; `Err(row)` at the first row the
/// scalar kernel refuses.
fn scalar_rows(
    robot: &Robot,
    s: &States,
    width: usize,
    mut f: impl FnMut(&[f64], &[f64], &[f64], &[f64], &mut Vec<f64>) -> bool,
) -> Result<Vec<f64>, usize> {
    let n = robot.dof();
    let rows = s.q.len() / n;
    let mut out = Vec::with_capacity(rows * width);
    for row in 0..rows {
        let r = row * n..(row + 1) * n;
        if !f(&s.q[r.clone()], &s.qd[r.clone()], &s.qdd[r.clone()], &s.tau[r], &mut out) {
            return Err(row);
        }
    }
    Ok(out)
}

/// The poses (by `fk` and `fk_jacobian`) and Jacobians of every row of `s` equal the scalar
/// kernels'.
fn assert_kinematics(
    at: &dyn Fn(&str) -> String,
    robot: &Robot,
    m: &BatchModel,
    s: &States,
    kin: &mut KinematicsWorkspace,
) {
    let n = robot.dof();
    let want_t = scalar_rows(robot, s, 16, |q, _, _, _, out| {
        out.extend(linalg::affine_to_rows(kinematics::forward_kinematics(robot, kin, q).unwrap()).concat());
        true
    })
    .unwrap();
    let mut t = vec![f64::NAN; want_t.len()];
    batch::fk(m, &s.q, &mut t).unwrap();
    assert_rows_close(&at("fk"), &t, &want_t, 16);
    let want_j = scalar_rows(robot, s, 6 * n, |q, _, _, _, out| {
        mat_rows(kinematics::jacobian(robot, kin, q).unwrap(), out);
        true
    })
    .unwrap();
    let (mut t, mut j) = (vec![f64::NAN; want_t.len()], vec![f64::NAN; want_j.len()]);
    batch::fk_jacobian(m, &s.q, &mut t, &mut j).unwrap();
    assert_rows_close(&at("fk_jacobian poses"), &t, &want_t, 16);
    assert_rows_close(&at("fk_jacobian"), &j, &want_j, 6 * n);
}

/// The mass matrices (with and without rotors) of every row of `s` equal the scalar CRBA's.
fn assert_mass_matrices(
    at: &dyn Fn(&str) -> String,
    robot: &Robot,
    m: &BatchModel,
    s: &States,
    dynw: &mut DynamicsWorkspace,
) {
    let n = robot.dof();
    for motors in [Motors::Model, Motors::None] {
        let want = scalar_rows(robot, s, n * n, |q, _, _, _, out| {
            mat_rows(rnea_dynamics::crba(robot, dynw, q, motors).unwrap(), out);
            true
        })
        .unwrap();
        let mut mm = vec![f64::NAN; want.len()];
        if motors == Motors::Model {
            batch::mass_matrix(m, &s.q, &mut mm).unwrap();
        } else {
            batch::mass_matrix_rigid(m, &s.q, &mut mm).unwrap();
        }
        assert_rows_close(&at(&format!("mass_matrix {motors:?}")), &mm, &want, n * n);
    }
}

/// Runs `f` on every reference robot (name, robot, its batch model) with [`MANY`] random
/// states.
fn on_many_states(mut f: impl FnMut(&str, &Robot, &BatchModel, &States)) {
    for r in test_kit::reference::reference_data() {
        let robot = r.robot();
        f(&r.name, robot, &BatchModel::new(robot).unwrap(), &states(robot, MANY, 11));
    }
}

/// States per reference robot of the `…_on_many_states_…` tests.
const MANY: usize = 2000;

fn mat_rows(m: linalg::MatRef<'_>, out: &mut Vec<f64>) {
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            out.push(m[(r, c)]);
        }
    }
}

fn check(label: &str, robot: &Robot, rows: usize, lanes: Lanes) {
    let m = BatchModel::new(robot).unwrap().with_lanes(lanes);
    let n = m.dof();
    let s = states(robot, rows, 7 + rows as u64);
    let at = |what: &str| format!("{label} {lanes:?} N = {rows}: {what}");
    let mut kin = KinematicsWorkspace::new(robot);
    let mut dynw = DynamicsWorkspace::new(robot);
    let mut fdw = FdWorkspace::new(robot);

    assert_kinematics(&at, robot, &m, &s, &mut kin);

    // torques: full and rigid, gravity, bias
    for (name, opts) in [("rnea", RneaOptions::FULL), ("rnea_rigid", RneaOptions::RIGID)] {
        let want = scalar_rows(robot, &s, n, |q, qd, qdd, _, out| {
            out.extend(rnea_dynamics::rnea(robot, &mut dynw, q, qd, qdd, opts).unwrap());
            true
        })
        .unwrap();
        let mut tau = vec![f64::NAN; rows * n];
        if opts == RneaOptions::FULL {
            batch::rnea(&m, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
        } else {
            batch::rnea_rigid(&m, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
        }
        assert_rows_close(&at(name), &tau, &want, n);
    }
    let want_g = scalar_rows(robot, &s, n, |q, _, _, _, out| {
        out.extend(rnea_dynamics::gravity_torques(robot, &mut dynw, q, Motors::Model).unwrap());
        true
    })
    .unwrap();
    let mut g = vec![f64::NAN; rows * n];
    batch::gravity(&m, &s.q, &mut g).unwrap();
    assert_rows_close(&at("gravity"), &g, &want_g, n);
    let want_b = scalar_rows(robot, &s, n, |q, qd, _, _, out| {
        out.extend(rnea_dynamics::bias_torques(robot, &mut dynw, q, qd, RneaOptions::FULL).unwrap());
        true
    })
    .unwrap();
    let mut b = vec![f64::NAN; rows * n];
    batch::bias(&m, &s.q, &s.qd, &mut b).unwrap();
    assert_rows_close(&at("bias"), &b, &want_b, n);

    assert_mass_matrices(&at, robot, &m, &s, &mut dynw);

    // forward dynamics; where the scalar kernel refuses a row, the batch names that row
    for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
        let want = scalar_rows(robot, &s, n, |q, qd, _, tau, out| {
            match rnea_dynamics::forward_dynamics(robot, &mut fdw, FdMethod::Auto, q, qd, tau, opts) {
                Ok(a) => {
                    out.extend(a);
                    true
                }
                Err(_) => false,
            }
        });
        let mut qdd = vec![f64::NAN; rows * n];
        let got = if opts == RneaOptions::FULL {
            batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut qdd)
        } else {
            batch::forward_dynamics_rigid(&m, &s.q, &s.qd, &s.tau, &mut qdd)
        };
        match want {
            Ok(want) => {
                got.unwrap();
                assert_rows_close(&at(&format!("forward_dynamics {opts:?}")), &qdd, &want, n);
            }
            Err(row) => assert_eq!(got.unwrap_err().row(), Some(row), "{}", at("forward_dynamics refusal")),
        }
    }
}

#[test]
fn every_function_equals_the_scalar_kernel_on_every_robot_and_row_count() {
    for (label, robot) in robots() {
        for &rows in ROWS {
            for lanes in all_lanes() {
                check(&label, &robot, rows, lanes);
            }
        }
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let robot = Robot::builtin("panda").unwrap();
    let m = BatchModel::new(&robot).unwrap();
    let n = m.dof();
    let rows = 300;
    let s = states(&robot, rows, 3);
    let run = || {
        let mut tau = vec![0.0; rows * n];
        batch::rnea(&m, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
        let mut mm = vec![0.0; rows * n * n];
        batch::mass_matrix(&m, &s.q, &mut mm).unwrap();
        (tau, mm)
    };
    let all = run();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(run);
    let three = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap().install(run);
    assert_eq!(all, one);
    assert_eq!(all, three);
}

#[test]
fn forward_dynamics_agrees_on_many_states_of_every_reference_robot() {
    // q̈ is where rounding differences grow (by 1/D of a light end link in the ABA, by M's
    // condition number in a Cholesky solve): 2000 random states per reference robot, not the
    // few rows of the test above (stanford's rigid model at state 1116 of these was 2.4e-13
    // off while the ABA lanes fused their first pass's cross products)
    on_many_states(|name, robot, m, s| {
        let n = robot.dof();
        let mut fdw = FdWorkspace::new(robot);
        for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
            let want = scalar_rows(robot, s, n, |q, qd, _, tau, out| {
                out.extend(rnea_dynamics::forward_dynamics(robot, &mut fdw, FdMethod::Auto, q, qd, tau, opts).unwrap());
                true
            })
            .unwrap();
            let mut qdd = vec![f64::NAN; want.len()];
            if opts == RneaOptions::FULL {
                batch::forward_dynamics(m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap();
            } else {
                batch::forward_dynamics_rigid(m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap();
            }
            assert_rows_close(&format!("{name} {opts:?}"), &qdd, &want, n);
        }
    });
}

#[test]
fn kinematics_torques_and_mass_matrices_agree_on_many_states_of_every_reference_robot() {
    // 2000 random states per reference robot, where the test above has a few rows: the lanes'
    // fused multiply-adds round differently from the scalar kernels, so agreement is
    // measured against the size of the terms a result sums. A torque with rotors is the rigid
    // links' torque plus the rotor and friction terms, which can cancel (pendulum1_rotor at
    // state 1404: τ = −0.0033 from a rigid part of 28.8 and a reflected inertia term of
    // −27.9, 1.4e-14 apart = 4 ulps of 28.8): its scale is the largest of τ, τ_rigid and
    // τ − τ_rigid.
    on_many_states(|name, robot, m, s| {
        let n = robot.dof();
        let rows = MANY;
        let mut kin = KinematicsWorkspace::new(robot);
        let mut dynw = DynamicsWorkspace::new(robot);
        let at = |what: &str| format!("{name} N = {rows}: {what}");

        assert_kinematics(&at, robot, m, s, &mut kin);

        let mut torques = |opts| {
            scalar_rows(robot, s, n, |q, qd, qdd, _, out| {
                out.extend(rnea_dynamics::rnea(robot, &mut dynw, q, qd, qdd, opts).unwrap());
                true
            })
            .unwrap()
        };
        let (want, want_rigid) = (torques(RneaOptions::FULL), torques(RneaOptions::RIGID));
        let mut tau = vec![f64::NAN; rows * n];
        batch::rnea_rigid(m, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
        assert_rows_close(&at("rnea_rigid"), &tau, &want_rigid, n);
        batch::rnea(m, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
        for (row, ((g, w), wr)) in tau.chunks(n).zip(want.chunks(n)).zip(want_rigid.chunks(n)).enumerate() {
            let parts = w.iter().zip(wr).map(|(a, b)| a.abs().max(b.abs()).max((a - b).abs()));
            let scale = 1.0 + parts.fold(0.0, f64::max);
            let e = test_kit::max_abs_diff(g, w) / scale;
            assert!(e <= 1e-14, "{}: row {row} differs by {e:e} of {scale}\n got {g:?}\nwant {w:?}", at("rnea"));
        }

        assert_mass_matrices(&at, robot, m, s, &mut dynw);
    });
}
