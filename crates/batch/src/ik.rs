//! Inverse kinematics of many targets: one independent solve per row.

use ik_solver::{IkError, IkOptions, IkOutcome, IkSolver, Target};

use crate::drive::{RowCost, drive};
use crate::model::check_len;
use crate::{BatchError, BatchModel};

/// How one row's solve ended: [`ik_solver::IkOutcome`] (status, task error, iterations,
/// restarts); the solution itself is the row of `q_out`.
pub type IkRowStatus = IkOutcome;

/// Solves `targets[i]` from the start `q0` row i, for every row, each solve independent of
/// the others ([`ik_solver::IkSolver::solve_in_place`] with `opts`; one solver per rayon
/// task). An unreachable target is not an error: its row's [`IkRowStatus`] says so and
/// `q_out` holds the best iterate.
///
/// `targets`: N targets; `q0`, `q_out`: N × n (rad or m). Returns the N row statuses.
///
/// # Errors
/// [`BatchError::Options`] for invalid options or `opts.record_trajectory` (batch solves do
/// not record trajectories), [`BatchError::Length`] for buffers of the
/// wrong size, [`BatchError::Input`] naming the row for a NaN/∞ in `q0`,
/// [`BatchError::Target`] naming the row for an invalid target.
pub fn ik(
    m: &BatchModel,
    targets: &[Target],
    q0: &[f64],
    opts: &IkOptions,
    q_out: &mut [f64],
) -> Result<Vec<IkRowStatus>, BatchError> {
    opts.validate().map_err(BatchError::Options)?;
    if opts.record_trajectory {
        return Err(BatchError::Options(IkError::InvalidOption {
            field: "record_trajectory",
            value: 1.0,
            reason: "batch solves do not record trajectories",
        }));
    }
    let n = m.dof();
    let rows = m.rows("q0", q0)?;
    check_len("targets", targets, rows, 1)?;
    check_len("q_out", q_out, rows, n)?;
    let robot = m.robot();
    let mut status: Vec<Option<IkRowStatus>> = vec![None; rows];
    let opts = *opts;
    drive(
        rows,
        RowCost::PER_ROW,
        q_out,
        n,
        &mut status,
        1,
        // options validated above: building a solver cannot fail
        || IkSolver::new(robot, opts),
        |solver, range, out, st| {
            let solver = solver.as_mut().map_err(|e| BatchError::Options(e.clone()))?;
            for (k, row) in range.enumerate() {
                let q = &mut out[k * n..(k + 1) * n];
                q.copy_from_slice(&q0[row * n..(row + 1) * n]);
                let outcome = solver.solve_in_place(robot, &targets[row], q, None).map_err(|e| match e {
                    IkError::Input(source) => BatchError::Input { row, source },
                    e => BatchError::Target { row, source: e },
                })?;
                st[k] = Some(outcome);
            }
            Ok(())
        },
    )?;
    Ok(status.into_iter().flatten().collect())
}
