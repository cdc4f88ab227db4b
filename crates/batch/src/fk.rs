//! Forward kinematics and the geometric Jacobian of many configurations.

use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};

use crate::drive::{RowCost, drive, drive1};
use crate::fk_lanes::FkLanes;
use crate::lanes::Lanes;
use crate::model::check_len;
use crate::{BatchError, BatchModel};

/// Values per row of a pose buffer: the 4 × 4 homogeneous transform, row-major.
pub const POSE_WIDTH: usize = 16;

/// End-effector poses `T = base·A_1(q_1)⋯A_n(q_n)·tool` (the reference key `T`, as
/// [`kinematics::forward_kinematics`]) of N configurations.
///
/// `q`: N × n (rad or m), row-major, N = `q.len() / n`; `poses`: N × 16, each row the 4 × 4
/// transform row-major (last row 0 0 0 1).
///
/// # Errors
/// [`BatchError::Shape`]/[`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row for a NaN/∞.
pub fn fk(m: &BatchModel, q: &[f64], poses: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("poses", poses, rows, POSE_WIDTH)?;
    let robot = m.robot();
    if m.lanes() != Lanes::PerRow {
        return drive1(
            rows,
            RowCost::fk(n),
            poses,
            POSE_WIDTH,
            || m.workspaces().lease(0, || FkLanes::new(robot)),
            |ws, range, out| ws.run(robot, m.lanes(), &q[range.start * n..range.end * n], range.start, out, None),
        );
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        poses,
        POSE_WIDTH,
        || m.workspaces().lease(0, || KinematicsWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                let t = forward_kinematics(robot, ws, &q[row * n..(row + 1) * n])
                    .map_err(|e| BatchError::kinematics(row, e))?;
                write_pose(t, &mut out[k * POSE_WIDTH..(k + 1) * POSE_WIDTH]);
            }
            Ok(())
        },
    )
}

/// Poses (as [`fk`]) and geometric Jacobians (the reference key `J`, as
/// [`kinematics::jacobian`]: world frame, of the tool-frame origin, rows `vx vy vz ωx ωy ωz`)
/// of N configurations.
///
/// `q`: N × n; `poses`: N × 16; `jac`: N × 6n, each row the 6 × n Jacobian row-major.
///
/// # Errors
/// As [`fk`], and [`BatchError::Length`] for a `jac` of the wrong size.
pub fn fk_jacobian(m: &BatchModel, q: &[f64], poses: &mut [f64], jac: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("poses", poses, rows, POSE_WIDTH)?;
    check_len("jac", jac, rows, 6 * n)?;
    let robot = m.robot();
    if m.lanes() != Lanes::PerRow {
        return drive(
            rows,
            RowCost::fk_jacobian(n),
            poses,
            POSE_WIDTH,
            jac,
            6 * n,
            || m.workspaces().lease(0, || FkLanes::new(robot)),
            |ws, range, out_t, out_j| {
                ws.run(robot, m.lanes(), &q[range.start * n..range.end * n], range.start, out_t, Some(out_j))
            },
        );
    }
    drive(
        rows,
        RowCost::PER_ROW,
        poses,
        POSE_WIDTH,
        jac,
        6 * n,
        || m.workspaces().lease(0, || KinematicsWorkspace::new(robot)),
        |ws, range, out_t, out_j| {
            for (k, row) in range.enumerate() {
                let qr = &q[row * n..(row + 1) * n];
                let j = jacobian(robot, ws, qr).map_err(|e| BatchError::kinematics(row, e))?;
                let dst = &mut out_j[k * 6 * n..(k + 1) * 6 * n];
                for r in 0..6 {
                    for c in 0..n {
                        dst[r * n + c] = j[(r, c)];
                    }
                }
                // the Jacobian call computed every frame: the end effector is in the workspace
                write_pose(ws.end_effector(), &mut out_t[k * POSE_WIDTH..(k + 1) * POSE_WIDTH]);
            }
            Ok(())
        },
    )
}

/// `t` as 16 values, row-major.
pub(crate) fn write_pose(t: &linalg::DAffine3, dst: &mut [f64]) {
    let rows = linalg::affine_to_rows(t);
    for (r, row) in rows.iter().enumerate() {
        dst[r * 4..r * 4 + 4].copy_from_slice(row);
    }
}
