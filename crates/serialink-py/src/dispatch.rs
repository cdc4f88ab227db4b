//! The robot's batch model and the calls every array method makes through it: any quantity
//! through `batch::compute_one` for one state (shape (n,): the scalar kernels) and
//! `batch::compute` for N (shape (N, n): the batch kernels), which check every result; IK
//! through `batch::ik`.

use batch::{BatchError, BatchModel, IkOptions, Quantity, States, Target};
use dh_model::Robot;

use crate::arrays::Lead;
use crate::error::{Error, try_filled, try_repeat, try_with_capacity};

/// The robot and its batch model, built once per `Robot` object; the batch model keeps the
/// kernels' workspaces between calls (a one-state call allocates nothing once they are built).
pub(crate) struct Model {
    batch: BatchModel,
}

/// Values per task of the parallel zero fill of an output: 32 Ki
/// values, 256 KiB, large enough that a task costs far more than its scheduling.
pub(crate) const PAR_CHUNK: usize = 1 << 15;

/// A zeroed output of `len` values, written by the thread pool's threads in chunks (a fresh
/// multi-megabyte buffer costs its page faults and zeroing, which one thread would do alone
/// before the kernel starts); [`Error::Memory`] where the system refuses the memory.
pub(crate) fn zeroed(len: usize) -> Result<Vec<f64>, Error> {
    use rayon::prelude::*;
    if len < PAR_CHUNK {
        return try_filled(len, 0.0, "the result");
    }
    let mut v = try_with_capacity(len, "the result")?;
    rayon::iter::repeat_n(0.0, len).with_min_len(PAR_CHUNK).collect_into_vec(&mut v);
    Ok(v)
}

/// The IK problems of a block of rows: targets (rows × 16), starts (one of n values when
/// `shared_start`, else rows × n) and the outputs `q`, `converged`, `error` of the rows.
pub(crate) struct IkRows<'a> {
    pub targets: &'a [f64],
    pub q0: &'a [f64],
    pub shared_start: bool,
    pub q: &'a mut [f64],
    pub converged: &'a mut [bool],
    pub error: &'a mut [f64],
}

impl IkRows<'_> {
    /// The rows `r` of these problems, for a robot of `n` joints.
    pub fn block(&mut self, r: std::ops::Range<usize>, n: usize) -> IkRows<'_> {
        let q0 = if self.shared_start { self.q0 } else { &self.q0[r.start * n..r.end * n] };
        IkRows {
            targets: &self.targets[r.start * 16..r.end * 16],
            q0,
            shared_start: self.shared_start,
            q: &mut self.q[r.start * n..r.end * n],
            converged: &mut self.converged[r.clone()],
            error: &mut self.error[r],
        }
    }
}

impl Model {
    pub fn new(robot: Robot) -> Result<Self, BatchError> {
        Ok(Self { batch: BatchModel::new(&robot)? })
    }

    pub fn robot(&self) -> &Robot {
        self.batch.robot()
    }

    pub fn batch(&self) -> &BatchModel {
        &self.batch
    }

    /// `quantity` of `lead.rows()` states (flat row-major `inputs`, in the order of
    /// `quantity.inputs()`) into `out`; `first_row`: the row of the first state in the whole
    /// call, for the messages.
    pub fn eval(
        &self,
        quantity: Quantity,
        inputs: &[&[f64]],
        lead: Lead,
        out: &mut [f64],
        first_row: usize,
    ) -> Result<(), Error> {
        let states = quantity.inputs().iter().zip(inputs).fold(States::default(), |s, (&i, &v)| s.with(i, v));
        let one = lead == Lead::One;
        let call = if one { batch::compute_one } else { batch::compute };
        call(&self.batch, quantity, states, out).map_err(|e| Error::batch(e.offset_row(first_row), one))
    }

    /// One IK solve per row of `rows`; `batched`: on the batch kernels (else one solver on the
    /// calling thread, errors naming no row); `first_row`: the row of the first target in the
    /// whole call, for the messages.
    pub fn ik(&self, opts: &IkOptions, rows: IkRows<'_>, batched: bool, first_row: usize) -> Result<(), Error> {
        if !batched {
            return crate::ik::solve_rows(self.robot(), opts, rows, false);
        }
        let count = rows.converged.len();
        let mut poses: Vec<Target> = try_with_capacity(count, "the targets")?;
        for r in 0..count {
            poses.push(
                crate::ik::pose_target(&rows.targets[16 * r..16 * (r + 1)]).map_err(|e| e.at_row(first_row + r))?,
            );
        }
        let starts: Vec<f64>;
        let q0 = if rows.shared_start {
            starts = try_repeat(rows.q0, count, "the start configurations")?;
            &starts
        } else {
            rows.q0
        };
        let status = batch::ik(&self.batch, &poses, q0, opts, rows.q)
            .map_err(|e| Error::batch(e.offset_row(first_row), false))?;
        for (r, s) in status.iter().enumerate() {
            rows.converged[r] = s.converged();
            rows.error[r] = s.error.norm;
        }
        Ok(())
    }
}
