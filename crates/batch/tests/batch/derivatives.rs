//! The batch derivatives: every row the scalar kernel's, bit for bit, on every robot, row
//! count and thread count; bad input and overflow naming the row; wrong sizes.

use batch::{BatchError, BatchModel, ForwardDynamicsDerivativesOut, RneaDerivativesOut, RneaOptions};
use dh_model::{InertiaSpec, Robot};
use rnea_dynamics::DerivativesWorkspace;
use test_kit::random::{RandomRobotOptions, random_robot_spec};

use crate::support::{ROWS, States, robots, states};

/// The outputs of one call: the vector (τ or q̈), the matrices (two or three), the kinks.
#[derive(Debug, PartialEq)]
struct Derivs {
    vector: Vec<f64>,
    matrices: Vec<Vec<f64>>,
    kink: Vec<bool>,
}

impl Derivs {
    fn zeros(rows: usize, n: usize, matrices: usize) -> Self {
        Self {
            vector: vec![0.0; rows * n],
            matrices: vec![vec![0.0; rows * n * n]; matrices],
            kink: vec![false; rows * n],
        }
    }

    /// The buffers as `rnea_derivatives`' outputs (two matrices).
    fn inverse_out(&mut self) -> RneaDerivativesOut<'_> {
        let [a, b] = &mut self.matrices[..] else { panic!("two matrices") };
        RneaDerivativesOut { tau: &mut self.vector, dtau_dq: a, dtau_dqd: b, coulomb_kink: &mut self.kink }
    }

    /// The buffers as `forward_dynamics_derivatives`' outputs (three matrices).
    fn forward_out(&mut self) -> ForwardDynamicsDerivativesOut<'_> {
        let [a, b, c] = &mut self.matrices[..] else { panic!("three matrices") };
        ForwardDynamicsDerivativesOut {
            qdd: &mut self.vector,
            dqdd_dq: a,
            dqdd_dqd: b,
            dqdd_dtau: c,
            coulomb_kink: &mut self.kink,
        }
    }
}

fn inverse(m: &BatchModel, s: &States, opts: RneaOptions) -> Result<Derivs, BatchError> {
    let mut d = Derivs::zeros(s.q.len() / m.dof(), m.dof(), 2);
    batch::rnea_derivatives(m, &s.q, &s.qd, &s.qdd, opts, d.inverse_out())?;
    Ok(d)
}

fn forward(m: &BatchModel, s: &States, opts: RneaOptions) -> Result<Derivs, BatchError> {
    let mut d = Derivs::zeros(s.q.len() / m.dof(), m.dof(), 3);
    batch::forward_dynamics_derivatives(m, &s.q, &s.qd, &s.tau, opts, d.forward_out())?;
    Ok(d)
}

/// A matrix's entries row by row.
fn rows_of(m: linalg::MatRef<'_>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

/// The scalar kernels row by row, into the batch layout.
fn scalar(robot: &Robot, s: &States, opts: RneaOptions) -> (Derivs, Derivs) {
    let n = robot.dof();
    let rows = s.q.len() / n;
    let mut ws = DerivativesWorkspace::new(robot);
    let (mut inv, mut fwd) = (Derivs::zeros(0, n, 2), Derivs::zeros(0, n, 3));
    for r in 0..rows {
        let at = |v: &[f64]| v[r * n..(r + 1) * n].to_vec();
        let d = rnea_dynamics::rnea_derivatives(robot, &mut ws, &at(&s.q), &at(&s.qd), &at(&s.qdd), opts).unwrap();
        inv.vector.extend(d.tau);
        inv.matrices[0].extend(rows_of(d.dtau_dq));
        inv.matrices[1].extend(rows_of(d.dtau_dqd));
        inv.kink.extend(d.coulomb_kink);
        let d = rnea_dynamics::forward_dynamics_derivatives(robot, &mut ws, &at(&s.q), &at(&s.qd), &at(&s.tau), opts)
            .unwrap();
        fwd.vector.extend(d.qdd);
        for (k, m) in [d.dqdd_dq, d.dqdd_dqd, d.dqdd_dtau].into_iter().enumerate() {
            fwd.matrices[k].extend(rows_of(m));
        }
        fwd.kink.extend(d.coulomb_kink);
    }
    (inv, fwd)
}

#[test]
fn every_row_is_the_scalar_kernels_bit_for_bit_on_every_robot_row_and_thread_count() {
    let pools: Vec<rayon::ThreadPool> =
        [1, 3].iter().map(|&k| rayon::ThreadPoolBuilder::new().num_threads(k).build().unwrap()).collect();
    for (label, robot) in robots() {
        let m = BatchModel::new(&robot).unwrap();
        for &rows in ROWS {
            let mut s = states(&robot, rows, 7 + rows as u64);
            // a joint at rest: the Coulomb kink flag where friction is modelled
            if rows > 2 {
                s.qd[2 * robot.dof()] = 0.0;
            }
            for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
                let (inv, fwd) = scalar(&robot, &s, opts);
                for pool in &pools {
                    let got = pool.install(|| (inverse(&m, &s, opts).unwrap(), forward(&m, &s, opts).unwrap()));
                    assert_eq!(got.0, inv, "{label}: {rows} rows, {opts:?}, inverse");
                    assert_eq!(got.1, fwd, "{label}: {rows} rows, {opts:?}, forward");
                }
            }
        }
    }
}

#[test]
fn bad_input_names_the_lowest_row_and_wrong_sizes_are_typed_errors() {
    let m = BatchModel::builtin("puma560").unwrap();
    let n = m.dof();
    let rows = 1500;
    let mut s = states(m.robot(), rows, 3);
    s.qd[1234 * n + 2] = f64::NAN;
    s.qd[1400 * n] = f64::INFINITY;
    for _ in 0..5 {
        let e = inverse(&m, &s, RneaOptions::FULL).unwrap_err();
        assert_eq!(e.to_string(), "row 1234: `qd[2]` is not finite (NaN)");
        assert_eq!(forward(&m, &s, RneaOptions::FULL).unwrap_err().row(), Some(1234));
    }
    s.qd[1234 * n + 2] = 0.0;
    s.qd[1400 * n] = 0.0;
    s.tau[9 * n + 1] = f64::NAN;
    assert_eq!(forward(&m, &s, RneaOptions::RIGID).unwrap_err().to_string(), "row 9: `tau[1]` is not finite (NaN)");
    s.tau[9 * n + 1] = 0.0;
    // finite inputs whose results overflow
    s.qd[700 * n + 1] = 1e200;
    for e in [inverse(&m, &s, RneaOptions::FULL).unwrap_err(), forward(&m, &s, RneaOptions::FULL).unwrap_err()] {
        assert!(matches!(e, BatchError::NonFinite { row: 700, .. }), "{e:?}");
    }
    // sizes
    let s = states(m.robot(), 3, 4);
    let mut d = Derivs::zeros(3, n, 2);
    let mut out = d.inverse_out();
    out.dtau_dqd = &mut std::mem::take(&mut out.dtau_dqd)[..3 * n * n - 1];
    let e = batch::rnea_derivatives(&m, &s.q, &s.qd, &s.qdd, RneaOptions::FULL, out).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "dtau_dqd", rows: Some(3), .. }), "{e:?}");
    let mut d = Derivs::zeros(3, n, 3);
    let mut out = d.forward_out();
    out.coulomb_kink = &mut std::mem::take(&mut out.coulomb_kink)[..1];
    let e = batch::forward_dynamics_derivatives(&m, &s.q, &s.qd, &s.tau, RneaOptions::FULL, out).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "coulomb_kink", .. }), "{e:?}");
    let e = inverse(&m, &States { q: vec![0.0; 7], ..s }, RneaOptions::FULL).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "q", rows: None, .. }), "{e:?}");
}

#[test]
fn a_singular_mass_matrix_is_an_algorithm_error_naming_the_row() {
    // the tip link massless and without rotor: M(q) singular in every row
    let opts = RandomRobotOptions { drives: true, ..RandomRobotOptions::default() };
    let mut spec = random_robot_spec(12, 4, opts);
    let tip = spec.joints.last_mut().unwrap();
    (tip.mass, tip.inertia, tip.motor_inertia, tip.motor_mass) = (0.0, InertiaSpec::default(), 0.0, 0.0);
    let robot = Robot::new(&spec).unwrap();
    let m = BatchModel::new(&robot).unwrap();
    let s = states(&robot, 9, 8);
    let e = forward(&m, &s, RneaOptions::FULL).unwrap_err();
    assert!(matches!(e, BatchError::Algorithm { row: 0, .. }), "{e:?}");
    assert!(e.to_string().starts_with("row 0: "), "{e}");
    // the inverse dynamics' derivatives need no inverse of M
    inverse(&m, &s, RneaOptions::FULL).unwrap();
}
