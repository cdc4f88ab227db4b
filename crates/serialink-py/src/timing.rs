//! `_time_batch_rnea`, for `bench.py`: the Rust batch kernel timed on the same arrays the
//! Python method receives, without the Python layer (no conversion, no finite check of the
//! result), so that the layer's overhead can be measured side by side: into one output buffer
//! allocated and written before the first call (its pages faulted in, as an `out=` array's
//! are), or (`fresh`) into a new one per call, allocated, zeroed and dropped inside the timed
//! region as `Robot.rnea` without `out=` does.

use std::time::Instant;

use pyo3::prelude::*;

use crate::arrays::{Input, Lead, common_lead};
use crate::dispatch::zeroed;
use crate::error::{Error, value_error};
use crate::robot::PyRobot;
use crate::threads::{pool, run_on};

/// Seconds of each of `repeats` calls of `batch::rnea_with` on (q, qd, qdd), each (N, n)
/// float64 C-contiguous, with the GIL released; `fresh`: each call into a new output buffer.
#[pyfunction]
#[pyo3(signature = (robot, q, qd, qdd, *, rigid=false, repeats=5, fresh=false))]
pub(crate) fn _time_batch_rnea<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    rigid: bool,
    repeats: usize,
    fresh: bool,
) -> PyResult<Vec<f64>> {
    let model = robot.model();
    let n = model.robot().dof();
    let mut inputs = [Input::new("q", q)?, Input::new("qd", qd)?, Input::new("qdd", qdd)?];
    let Lead::Many(rows) = common_lead(&mut inputs, n)? else {
        return Err(value_error("_time_batch_rnea takes (N, n) arrays"));
    };
    let (q, qd, qdd) = (inputs[0].values(), inputs[1].values(), inputs[2].values());
    // every page written once before the first timed call (on this thread, not the pool's), so
    // that the reused buffer's first call pays no page faults
    let mut tau = vec![0.0; rows * n];
    tau.fill(1.0);
    std::hint::black_box(&mut tau);
    let opts = batch::RneaOptions::of(batch::Terms::of(rigid));
    let pool = pool()?;
    let rnea =
        |tau: &mut [f64]| batch::rnea_with(model.batch(), q, qd, qdd, tau, opts).map_err(|e| Error::batch(e, false));
    py.detach(|| {
        run_on(pool.as_deref(), || {
            (0..repeats)
                .map(|_| {
                    let t = Instant::now();
                    if fresh {
                        let mut tau = zeroed(rows * n)?;
                        rnea(&mut tau)?;
                        drop(std::hint::black_box(tau));
                    } else {
                        rnea(&mut tau)?;
                    }
                    Ok(t.elapsed().as_secs_f64())
                })
                .collect::<Result<Vec<f64>, Error>>()
        })
    })
    .map_err(PyErr::from)
}
