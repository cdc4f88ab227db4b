//! Inverse dynamics of many configurations: τ (full and rigid), gravity and bias torques.

use std::ops::Range;

use rnea_dynamics::{DynamicsWorkspace, Motors, RneaOptions, bias_torques, gravity_torques};

use crate::drive::{RowCost, drive1};
use crate::lanes::Lanes;
use crate::model::check_len;
use crate::rnea_lanes::RneaLanes;
use crate::workspaces::variant;
use crate::{BatchError, BatchModel};

/// Inverse dynamics τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) + τ_f(q̇) of the **full model**: gravity,
/// friction and the robot's rotors ([`RneaOptions::FULL`], the reference key `tau`, what
/// `rnea_dynamics::rnea` computes by default).
///
/// `q`, `qd`, `qdd`: N × n (rad, rad/s, rad/s², or m … for prismatic joints); `tau`: N × n
/// (N·m or N, link side).
///
/// # Errors
/// [`BatchError::Shape`]/[`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row and the argument for a NaN/∞.
pub fn rnea(m: &BatchModel, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    rnea_with(m, q, qd, qdd, tau, RneaOptions::FULL)
}

/// Inverse dynamics of the **rigid links alone** with gravity, no rotors, no friction
/// ([`RneaOptions::RIGID`], the reference key `tau_rigid`). Arguments as [`rnea`].
///
/// # Errors
/// As [`rnea`].
pub fn rnea_rigid(m: &BatchModel, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    rnea_with(m, q, qd, qdd, tau, RneaOptions::RIGID)
}

/// Gravity torques g(q) with the rotor masses, without friction (the reference key
/// `gravity_torque`, `rnea_dynamics::gravity_torques` with [`Motors::Model`]).
/// `q`, `tau`: N × n.
///
/// # Errors
/// As [`rnea`].
pub fn gravity(m: &BatchModel, q: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("tau", tau, rows, n)?;
    let robot = m.robot();
    let opts = RneaOptions { gravity: true, friction: false, motors: Motors::Model };
    inverse_dynamics(m, rows, [q, &[], &[]], tau, opts, |ws, row, out| {
        let r = row * n..(row + 1) * n;
        out.copy_from_slice(
            gravity_torques(robot, ws, &q[r], Motors::Model).map_err(|e| BatchError::dynamics(row, e))?,
        );
        Ok(())
    })
}

/// Bias torques τ′ = C(q, q̇)·q̇ + g(q) + τ_f(q̇) of the full model (rotors, friction:
/// `rnea_dynamics::bias_torques` with [`RneaOptions::FULL`], [`rnea`] at q̈ = 0).
/// `q`, `qd`, `tau`: N × n.
///
/// # Errors
/// As [`rnea`].
pub fn bias(m: &BatchModel, q: &[f64], qd: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("qd", qd, rows, n)?;
    check_len("tau", tau, rows, n)?;
    let robot = m.robot();
    inverse_dynamics(m, rows, [q, qd, &[]], tau, RneaOptions::FULL, |ws, row, out| {
        let r = row * n..(row + 1) * n;
        let t = bias_torques(robot, ws, &q[r.clone()], &qd[r], RneaOptions::FULL)
            .map_err(|e| BatchError::dynamics(row, e))?;
        out.copy_from_slice(t);
        Ok(())
    })
}

/// [`rnea`] with explicit options (gravity, friction, rotors).
///
/// # Errors
/// As [`rnea`].
pub fn rnea_with(
    m: &BatchModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
    opts: RneaOptions,
) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("qd", qd, rows, n)?;
    check_len("qdd", qdd, rows, n)?;
    check_len("tau", tau, rows, n)?;
    let robot = m.robot();
    inverse_dynamics(m, rows, [q, qd, qdd], tau, opts, |ws, row, out| {
        let r = row * n..(row + 1) * n;
        let t = rnea_dynamics::rnea(robot, ws, &q[r.clone()], &qd[r.clone()], &qdd[r], opts)
            .map_err(|e| BatchError::dynamics(row, e))?;
        out.copy_from_slice(t);
        Ok(())
    })
}

/// Rows `r` of a state block, `None` for a block not given (empty).
fn part(v: &[f64], r: Range<usize>) -> Option<&[f64]> {
    (!v.is_empty()).then(|| &v[r])
}

/// The inverse-dynamics family over `rows` states `[q, qd, qdd]` (an empty `qd`/`qdd`: zero,
/// not read), model `opts`: on the lane kernel, or (`Lanes::PerRow`) row by row through
/// `scalar(ws, row, out)`, which writes row `row`'s n torques into `out`.
fn inverse_dynamics(
    m: &BatchModel,
    rows: usize,
    [q, qd, qdd]: [&[f64]; 3],
    tau: &mut [f64],
    opts: RneaOptions,
    scalar: impl Fn(&mut DynamicsWorkspace, usize, &mut [f64]) -> Result<(), BatchError> + Sync + Send,
) -> Result<(), BatchError> {
    let n = m.dof();
    let robot = m.robot();
    if m.lanes() != Lanes::PerRow {
        return drive1(
            rows,
            RowCost::rnea(n),
            tau,
            n,
            || m.workspaces().lease(variant(opts), || RneaLanes::new(robot, opts)),
            |ws, range, out| {
                let r = range.start * n..range.end * n;
                ws.run(robot, m.lanes(), &q[r.clone()], part(qd, r.clone()), part(qdd, r.clone()), range.start, out)
            },
        );
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        tau,
        n,
        || m.workspaces().lease(0, || DynamicsWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                scalar(ws, row, &mut out[k * n..(k + 1) * n])?;
            }
            Ok(())
        },
    )
}
