//! `compute`, the one entry point: every quantity equals the function of its own at every
//! lane setting, one state runs the scalar kernels, and the stream's set parses names.

use batch::{BatchError, BatchModel, Lanes, Quantities, Quantity, RneaOptions, States, Terms, compute, compute_one};

use crate::support::{ROWS, all_lanes, assert_rows_close, states};

/// `quantity` at the states `s` by the function of its own, each part N × width.
fn by_its_function(m: &BatchModel, quantity: Quantity, s: States<'_>, out: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = s.q.len() / n;
    let mut scratch = vec![0.0; rows * n];
    let mut kink = vec![false; rows * n];
    match quantity {
        Quantity::Pose => batch::fk(m, s.q, out),
        Quantity::Jacobian => batch::fk_jacobian(m, s.q, &mut vec![0.0; rows * 16], out),
        Quantity::Torque(t) => batch::rnea_with(m, s.q, s.qd, s.qdd, out, RneaOptions::of(t)),
        Quantity::Gravity => batch::gravity(m, s.q, out),
        Quantity::Bias(Terms::Full) => batch::bias(m, s.q, s.qd, out),
        Quantity::Bias(Terms::Rigid) => batch::rnea_with(m, s.q, s.qd, &scratch.clone(), out, RneaOptions::RIGID),
        Quantity::MassMatrix(Terms::Full) => batch::mass_matrix(m, s.q, out),
        Quantity::MassMatrix(Terms::Rigid) => batch::mass_matrix_rigid(m, s.q, out),
        Quantity::Acceleration(Terms::Full) => batch::forward_dynamics(m, s.q, s.qd, s.tau, out),
        Quantity::Acceleration(Terms::Rigid) => batch::forward_dynamics_rigid(m, s.q, s.qd, s.tau, out),
        Quantity::TorqueDerivatives(t) => {
            let (a, b) = out.split_at_mut(rows * n * n);
            let o = batch::RneaDerivativesOut { tau: &mut scratch, dtau_dq: a, dtau_dqd: b, coulomb_kink: &mut kink };
            batch::rnea_derivatives(m, s.q, s.qd, s.qdd, RneaOptions::of(t), o)
        }
        Quantity::AccelerationDerivatives(t) => {
            let (a, rest) = out.split_at_mut(rows * n * n);
            let (b, c) = rest.split_at_mut(rows * n * n);
            let o = batch::ForwardDynamicsDerivativesOut {
                qdd: &mut scratch,
                dqdd_dq: a,
                dqdd_dqd: b,
                dqdd_dtau: c,
                coulomb_kink: &mut kink,
            };
            batch::forward_dynamics_derivatives(m, s.q, s.qd, s.tau, RneaOptions::of(t), o)
        }
    }
}

#[test]
fn every_quantity_equals_its_own_function_at_every_lane_setting() {
    for robot in ["puma560", "stanford", "pendulum3"] {
        for lanes in all_lanes() {
            let m = BatchModel::builtin(robot).unwrap().with_lanes(lanes);
            let n = m.dof();
            for &rows in ROWS {
                let s = states(m.robot(), rows, 7);
                let inputs = States { q: &s.q, qd: &s.qd, qdd: &s.qdd, tau: &s.tau };
                for quantity in Quantity::ALL {
                    let at = format!("{robot} {lanes:?} {rows} rows {quantity}");
                    let width = quantity.width(n);
                    let (mut got, mut want) = (vec![f64::NAN; rows * width], vec![f64::NAN; rows * width]);
                    compute(&m, quantity, inputs, &mut got).unwrap_or_else(|e| panic!("{at}: {e}"));
                    by_its_function(&m, quantity, inputs, &mut want).unwrap();
                    let part = quantity.shape(n).len();
                    assert_rows_close(&at, &got, &want, part.max(1));
                }
            }
        }
    }
}

#[test]
fn one_state_runs_the_scalar_kernels() {
    // bit for bit the scalar path of `Lanes::PerRow`, whatever the lane setting
    let m = BatchModel::builtin("panda").unwrap();
    let per_row = m.clone().with_lanes(Lanes::PerRow);
    let s = states(m.robot(), 1, 8);
    let inputs = States { q: &s.q, qd: &s.qd, qdd: &s.qdd, tau: &s.tau };
    for quantity in Quantity::ALL {
        let width = quantity.width(m.dof());
        let (mut got, mut want) = (vec![0.0; width], vec![1.0; width]);
        compute_one(&m, quantity, inputs, &mut got).unwrap();
        compute(&per_row, quantity, inputs, &mut want).unwrap();
        assert_eq!(got, want, "{quantity}");
    }
    // one state, not two
    let two = states(m.robot(), 2, 8);
    let e = compute_one(&m, Quantity::Pose, States { q: &two.q, ..States::default() }, &mut [0.0; 16]).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "q", got: 14, width: 7, rows: Some(1) }), "{e:?}");
    assert_eq!(e.to_string(), "`q` has 14 values, expected 7 (1 rows of 7)");
}

#[test]
fn compute_checks_what_it_reads_and_what_it_writes() {
    let m = BatchModel::builtin("puma560").unwrap();
    let n = m.dof();
    let mut s = states(m.robot(), 3, 9);
    let mut out = vec![0.0; 3 * n];
    // q̈ is not read by forward dynamics: a NaN there is no error
    s.qdd[4] = f64::NAN;
    let fd = Quantity::Acceleration(Terms::Full);
    compute(&m, fd, States { q: &s.q, qd: &s.qd, qdd: &s.qdd, tau: &s.tau }, &mut out).unwrap();
    let e = compute(&m, Quantity::Torque(Terms::Full), States { q: &s.q, qd: &s.qd, qdd: &s.qdd, tau: &[] }, &mut out)
        .unwrap_err();
    assert_eq!(e.to_string(), "row 0: `qdd[4]` is not finite (NaN)");
    let e = compute(&m, fd, States { q: &s.q, qd: &s.qd, ..States::default() }, &mut out).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "tau", got: 0, rows: Some(3), width: 6 }), "{e:?}");
    let e = compute(&m, Quantity::Pose, States { q: &s.q, ..States::default() }, &mut out).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "poses", rows: Some(3), width: 16, .. }), "{e:?}");
    // one state that overflows: the error of the scalar kernels' result, row 0
    s.qd[1] = 1e200;
    let one = States { q: &s.q[..n], qd: &s.qd[..n], ..States::default() };
    let e = compute_one(&m, Quantity::Bias(Terms::Rigid), one, &mut out[..n]).unwrap_err();
    assert!(matches!(e, BatchError::NonFinite { row: 0, quantity: None, .. }), "{e:?}");
}

#[test]
fn the_streams_set_parses_names_in_any_order_once_each() {
    let all = Quantities::parse("dqdd, dtau,qdd,J,T,M,tau").unwrap();
    assert_eq!(all.iter().collect::<Vec<_>>(), Quantities::STREAMED);
    assert!(all.contains(Quantity::Pose) && !all.contains(Quantity::Torque(Terms::Rigid)));
    let what = Quantities::parse("T").unwrap();
    assert_eq!(what, Quantities { pose: true, ..Quantities::default() });
    assert!(!what.needs_qd() && !what.needs_qdd() && !what.needs_tau_in());
    let err = |text: &str| Quantities::parse(text).unwrap_err().to_string();
    assert_eq!(err("tau,,M"), "an empty key; give one or more of tau, M, T, J, qdd, dtau, dqdd separated by commas");
    assert_eq!(err("tau_rigid"), "unknown key `tau_rigid`; the keys are tau, M, T, J, qdd, dtau, dqdd");
    assert_eq!(err("dM"), "unknown key `dM`; the keys are tau, M, T, J, qdd, dtau, dqdd");
    assert_eq!(err("M, M"), "`M` is given twice");
}
