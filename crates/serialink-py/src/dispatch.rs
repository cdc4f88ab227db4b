//! Where a call runs: one state on the scalar kernels, a batch of states (shape (N, n)) on
//! the batch kernels, across all cores.

use std::sync::Mutex;

use batch::{BatchModel, IkOptions, RneaOptions, Target};
use dh_model::Robot;
use rnea_dynamics::Motors;

use crate::arrays::Lead;
use crate::error::{Failure, try_filled, try_repeat, try_with_capacity};
use crate::kernels::{Quantity, Workspaces, eval_rows};

/// The robot and its batch model, built once per `Robot` object, and the scalar kernels'
/// workspaces of its one-state calls, kept between calls.
pub(crate) struct Model {
    batch: BatchModel,
    scalar: Mutex<Option<Workspaces>>,
}

/// Values per task of the parallel zero fill of an output: 32 Ki
/// values, 256 KiB, large enough that a task costs far more than its scheduling.
pub(crate) const PAR_CHUNK: usize = 1 << 15;

/// A zeroed output of `len` values, written by the thread pool's threads in chunks (a fresh
/// multi-megabyte buffer costs its page faults and zeroing, which one thread would do alone
/// before the kernel starts); [`Failure::Memory`] where the system refuses the memory.
pub(crate) fn zeroed(len: usize) -> Result<Vec<f64>, Failure> {
    use rayon::prelude::*;
    if len < PAR_CHUNK {
        return try_filled(len, 0.0, "the result");
    }
    let mut v = try_with_capacity(len, "the result")?;
    rayon::iter::repeat_n(0.0, len).with_min_len(PAR_CHUNK).collect_into_vec(&mut v);
    Ok(v)
}

impl Model {
    pub fn new(robot: Robot) -> Result<Self, String> {
        Ok(Self { batch: BatchModel::new(&robot).map_err(|e| e.to_string())?, scalar: Mutex::new(None) })
    }

    /// `f` with the kept scalar workspaces, built on first use (a one-state call that builds
    /// them spends more time allocating than computing); fresh ones while another thread
    /// holds them.
    fn with_scalar<R>(&self, f: impl FnOnce(&mut Workspaces) -> R) -> R {
        match self.scalar.try_lock() {
            Ok(mut kept) => f(kept.get_or_insert_with(|| Workspaces::new(self.robot()))),
            Err(_) => f(&mut Workspaces::new(self.robot())),
        }
    }

    pub fn robot(&self) -> &Robot {
        self.batch.robot()
    }

    pub fn batch(&self) -> &BatchModel {
        &self.batch
    }

    /// `quantity` of `lead.rows()` states (flat row-major `inputs`) into `out`; `first_row`:
    /// the row of the first state in the whole call, for the messages.
    pub fn eval(
        &self,
        quantity: Quantity,
        inputs: &[&[f64]],
        lead: Lead,
        out: &mut [f64],
        first_row: usize,
    ) -> Result<(), Failure> {
        let robot = self.robot();
        let Lead::Many(rows) = lead else {
            return Ok(self.with_scalar(|ws| eval_rows(robot, ws, quantity, inputs, 1, None, out))?);
        };
        let m = &self.batch;
        let e = |e: batch::BatchError| e.offset_row(first_row).to_string();
        let n = robot.dof();
        match quantity {
            Quantity::Fk => batch::fk(m, inputs[0], out).map_err(e)?,
            Quantity::Jacobian => {
                let mut poses = try_filled(rows * batch::POSE_WIDTH, 0.0, "the poses")?;
                batch::fk_jacobian(m, inputs[0], &mut poses, out).map_err(e)?;
            }
            Quantity::Rnea(opts) => batch::rnea_with(m, inputs[0], inputs[1], inputs[2], out, opts).map_err(e)?,
            Quantity::Gravity => batch::gravity(m, inputs[0], out).map_err(e)?,
            Quantity::Bias(opts) if opts == RneaOptions::FULL => {
                batch::bias(m, inputs[0], inputs[1], out).map_err(e)?
            }
            Quantity::Bias(opts) => {
                // τ(q, q̇, 0) is the bias by definition (rnea_dynamics::bias_torques)
                let zeros = try_filled(rows * n, 0.0, "the accelerations")?;
                batch::rnea_with(m, inputs[0], inputs[1], &zeros, out, opts).map_err(e)?;
            }
            Quantity::MassMatrix(Motors::Model) => batch::mass_matrix(m, inputs[0], out).map_err(e)?,
            Quantity::MassMatrix(Motors::None) => batch::mass_matrix_rigid(m, inputs[0], out).map_err(e)?,
            Quantity::ForwardDynamics(opts) if opts == RneaOptions::FULL => {
                batch::forward_dynamics(m, inputs[0], inputs[1], inputs[2], out).map_err(e)?;
            }
            Quantity::ForwardDynamics(opts) if opts == RneaOptions::RIGID => {
                batch::forward_dynamics_rigid(m, inputs[0], inputs[1], inputs[2], out).map_err(e)?;
            }
            Quantity::ForwardDynamics(_) => {
                return Ok(self.with_scalar(|ws| eval_rows(robot, ws, quantity, inputs, rows, Some(first_row), out))?);
            }
        }
        // the batch kernels check every result they write (`BatchError::NonFinite`)
        Ok(())
    }

    /// One IK solve per row of `targets` (N × 16), from `q0` (one start of n values when
    /// `shared_start`, else N × n), into `q`, `converged` and `error`; `first_row`: the row of
    /// the first target in the whole call, for the messages.
    pub fn ik(
        &self,
        opts: &IkOptions,
        targets: &[f64],
        q0: &[f64],
        shared_start: bool,
        q: &mut [f64],
        converged: &mut [bool],
        error: &mut [f64],
        batched: bool,
        first_row: usize,
    ) -> Result<(), Failure> {
        if !batched {
            return Ok(crate::ik::solve_rows(
                self.robot(),
                opts,
                targets,
                q0,
                shared_start,
                q,
                converged,
                error,
                false,
            )?);
        }
        let rows = converged.len();
        let mut poses: Vec<Target> = try_with_capacity(rows, "the targets")?;
        for r in 0..rows {
            poses.push(
                crate::ik::pose_target(&targets[16 * r..16 * (r + 1)])
                    .map_err(|m| format!("row {}: {m}", first_row + r))?,
            );
        }
        let targets = poses;
        let starts: Vec<f64>;
        let q0 = if shared_start {
            starts = try_repeat(q0, rows, "the start configurations")?;
            &starts
        } else {
            q0
        };
        let status = batch::ik(&self.batch, &targets, q0, opts, q).map_err(|e| e.offset_row(first_row).to_string())?;
        for (r, s) in status.iter().enumerate() {
            converged[r] = s.converged();
            error[r] = s.error.norm;
        }
        Ok(())
    }
}
