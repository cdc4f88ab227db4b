//! Where a call runs: one state on the scalar kernels, a batch on the batch kernels.

use dh_model::Robot;

use crate::arrays::Lead;
use crate::kernels::{Quantity, eval_rows};

/// The robot and what its batch kernels need, built once per `Robot` object.
pub(crate) struct Model {
    robot: Robot,
}

impl Model {
    pub fn new(robot: Robot) -> Result<Self, String> {
        Ok(Self { robot })
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// `quantity` of `lead.rows()` states (flat row-major `inputs`) into `out`.
    pub fn eval(&self, quantity: Quantity, inputs: &[&[f64]], lead: Lead, out: &mut [f64]) -> Result<(), String> {
        match lead {
            Lead::One => eval_rows(&self.robot, quantity, inputs, 1, false, out),
            Lead::Many(rows) => eval_rows(&self.robot, quantity, inputs, rows, true, out),
        }
    }
}

impl Model {
    /// One IK solve per row of `targets` (N × 16), from `q0` (one start of n values when
    /// `shared_start`, else N × n), into `q`, `converged` and `error`.
    pub fn ik(
        &self,
        opts: &ik_solver::IkOptions,
        targets: &[f64],
        q0: &[f64],
        shared_start: bool,
        q: &mut [f64],
        converged: &mut [bool],
        error: &mut [f64],
        batched: bool,
    ) -> Result<(), String> {
        crate::ik::solve_rows(&self.robot, opts, targets, q0, shared_start, q, converged, error, batched)
    }
}
