//! Forward dynamics of many configurations: the SIMD kernel of `aba_lanes.rs` where the ABA
//! supports the model, else CRBA + Cholesky on SIMD lanes (`fd_crba_lanes.rs`, chains shorter
//! than `rnea_dynamics::BASE_FRAME_FROM`), else the scalar kernel per row.

use fdyn_sim::{FdMethod, FdWorkspace, forward_dynamics as fd};
use rnea_dynamics::{RneaOptions, aba_supports};

use crate::aba_lanes::AbaLanes;
use crate::drive::{RowCost, drive1};
use crate::fd_crba_lanes::{FdCrbaLanes, fd_crba_lanes_cover};
use crate::lanes::Lanes;
use crate::model::check_len;
use crate::workspaces::variant;
use crate::{BatchError, BatchModel};

/// Forward dynamics q̈(q, q̇, τ) of the **full model** (gravity, friction, rotors: the
/// reference key `qdd_fd`, as `fdyn_sim::forward_dynamics` with [`FdMethod::Auto`]): the ABA
/// where it supports the model, CRBA + Cholesky otherwise (Siciliano's full rotor model),
/// both on SIMD lanes (CRBA + Cholesky for chains of fewer than
/// `rnea_dynamics::BASE_FRAME_FROM` joints; longer ones row by row).
///
/// `q`, `qd`, `tau`: N × n (τ link side, N·m or N); `qdd`: N × n (rad/s² or m/s²).
///
/// # Errors
/// [`BatchError::Shape`]/[`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row for a NaN/∞, [`BatchError::Algorithm`] naming the row
/// where M is not positive definite or a joint has no inertia.
pub fn forward_dynamics(m: &BatchModel, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) -> Result<(), BatchError> {
    forward_dynamics_with(m, q, qd, tau, qdd, RneaOptions::FULL)
}

/// Forward dynamics of the **rigid links alone** with gravity (no rotors, no friction: the
/// reference key `qdd_fd_rigid`). Arguments as [`forward_dynamics`].
///
/// # Errors
/// As [`forward_dynamics`].
pub fn forward_dynamics_rigid(
    m: &BatchModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<(), BatchError> {
    forward_dynamics_with(m, q, qd, tau, qdd, RneaOptions::RIGID)
}

fn forward_dynamics_with(
    m: &BatchModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
    opts: RneaOptions,
) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("qd", qd, rows, n)?;
    check_len("tau", tau, rows, n)?;
    check_len("qdd", qdd, rows, n)?;
    let robot = m.robot();
    if m.lanes() != Lanes::PerRow && aba_supports(robot, opts) {
        return drive1(
            rows,
            RowCost::aba(n),
            qdd,
            n,
            || m.workspaces().lease(variant(opts), || AbaLanes::new(robot, opts)),
            |ws, range, out| {
                let r = range.start * n..range.end * n;
                ws.run(robot, m.lanes(), &q[r.clone()], &qd[r.clone()], &tau[r], range.start, out)
            },
        );
    }
    if m.lanes() != Lanes::PerRow && fd_crba_lanes_cover(robot) {
        return drive1(
            rows,
            RowCost::crba_cholesky(n),
            qdd,
            n,
            || m.workspaces().lease(variant(opts), || FdCrbaLanes::new(robot, opts)),
            |ws, range, out| {
                let r = range.start * n..range.end * n;
                ws.run(robot, m.lanes(), &q[r.clone()], &qd[r.clone()], &tau[r], range.start, out)
            },
        );
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        qdd,
        n,
        || m.workspaces().lease(0, || FdWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                let r = row * n..(row + 1) * n;
                let a = fd(robot, ws, FdMethod::Auto, &q[r.clone()], &qd[r.clone()], &tau[r], opts)
                    .map_err(|e| BatchError::simulation(row, e))?;
                out[k * n..(k + 1) * n].copy_from_slice(a);
            }
            Ok(())
        },
    )
}
