//! `Robot.derivatives` and `Robot.forward_dynamics_derivatives`: the batch crate's analytic
//! derivatives (`batch::rnea_derivatives`, `batch::forward_dynamics_derivatives`: the scalar
//! kernels row by row, the rows in parallel tasks; one state on the calling thread).

use batch::{BatchError, BatchModel, ForwardDynamicsDerivativesOut, Quantity, RneaDerivativesOut, Terms};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Input, Lead, common_lead, output};
use crate::dispatch::Model;
use crate::error::{Error, memory_error, try_filled};
use crate::threads::in_blocks;

/// The flat outputs of one derivative call: the vector (n per state), the matrices (n² per
/// state; the third empty for the inverse dynamics), and the Coulomb-kink flags.
struct Outputs {
    vector: Vec<f64>,
    matrices: [Vec<f64>; 3],
    kink: Vec<bool>,
}

/// One block's slices of the outputs.
struct Block<'a> {
    vector: &'a mut [f64],
    matrices: [&'a mut [f64]; 3],
    kink: &'a mut [bool],
}

/// Rows between two looks for Ctrl-C (a derivative takes 1–3 µs a row on one core).
const DERIVATIVE_ROWS_PER_BLOCK: usize = 1 << 14;

/// `call` on every state of `args`: a batch block by block on the pool, one state (shape
/// (n,)) directly, its error without a row.
fn run<'py>(
    py: Python<'py>,
    model: &Model,
    names: [&'static str; 3],
    args: [&Bound<'py, PyAny>; 3],
    matrices: usize,
    call: impl Fn(&BatchModel, [&[f64]; 3], Block<'_>) -> Result<(), BatchError> + Sync,
) -> PyResult<(Lead, Outputs)> {
    let n = model.robot().dof();
    let mut inputs = [Input::new(names[0], args[0])?, Input::new(names[1], args[1])?, Input::new(names[2], args[2])?];
    let lead = common_lead(&mut inputs, n)?;
    let rows = lead.rows();
    let nn = n.checked_mul(n).and_then(|x| x.checked_mul(rows)).ok_or_else(|| memory_error("too many states"))?;
    // fallible allocations: a batch too large for the memory is a MemoryError, not an abort
    let matrix = |k: usize| if k < matrices { try_filled(nn, 0.0, "a derivative matrix") } else { Ok(Vec::new()) };
    let mut out = Outputs {
        vector: try_filled(rows * n, 0.0, "the result")?,
        matrices: [matrix(0)?, matrix(1)?, matrix(2)?],
        kink: try_filled(rows * n, false, "the Coulomb-kink flags")?,
    };
    let slices = [inputs[0].values(), inputs[1].values(), inputs[2].values()];
    let block = |out: &mut Outputs, r: std::ops::Range<usize>| {
        let [a, b, c] = &mut out.matrices;
        let mats = [a, b, c].map(|m| if m.is_empty() { &mut m[..] } else { &mut m[r.start * n * n..r.end * n * n] });
        let block = Block {
            vector: &mut out.vector[r.start * n..r.end * n],
            matrices: mats,
            kink: &mut out.kink[r.start * n..r.end * n],
        };
        call(model.batch(), slices.map(|s| &s[r.start * n..r.end * n]), block)
            .map_err(|e| Error::batch(e.offset_row(r.start), lead == Lead::One))
    };
    if lead == Lead::One {
        // a microsecond or two on the calling thread; the message names no row
        block(&mut out, 0..1)?;
        return Ok((lead, out));
    }
    // block by block, Ctrl-C looked for in between
    in_blocks(py, rows, DERIVATIVE_ROWS_PER_BLOCK, |r| block(&mut out, r))?;
    Ok((lead, out))
}

fn kink_array<'py>(py: Python<'py>, kink: Vec<bool>, lead: Lead, n: usize) -> PyResult<Bound<'py, PyAny>> {
    let flat = numpy::PyArray1::from_vec(py, kink);
    let shape: Vec<usize> = match lead {
        Lead::One => vec![n],
        Lead::Many(rows) => vec![rows, n],
    };
    use numpy::PyArrayMethods;
    Ok(flat.reshape(shape)?.into_any())
}

/// The dict of a derivative call's outputs: the vector under `vector`, the matrices under the
/// part names of `quantity` (its full model's reference keys, whatever the terms), the
/// Coulomb-kink flags under `coulomb_kink`.
fn to_dict<'py>(
    py: Python<'py>,
    (lead, out): (Lead, Outputs),
    n: usize,
    vector: &str,
    quantity: Quantity,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item(vector, output(py, out.vector, lead, &[n])?)?;
    for (key, m) in quantity.part_names().iter().zip(out.matrices) {
        dict.set_item(key, output(py, m, lead, &[n, n])?)?;
    }
    dict.set_item("coulomb_kink", kink_array(py, out.kink, lead, n)?)?;
    Ok(dict)
}

/// ∂τ/∂q, ∂τ/∂q̇ and τ at (q, q̇, q̈).
pub(crate) fn inverse<'py>(
    py: Python<'py>,
    model: &Model,
    args: [&Bound<'py, PyAny>; 3],
    terms: Terms,
) -> PyResult<Bound<'py, PyDict>> {
    let out = run(py, model, ["q", "qd", "qdd"], args, 2, |m, [q, qd, qdd], b| {
        let [dtau_dq, dtau_dqd, _] = b.matrices;
        let out = RneaDerivativesOut { tau: b.vector, dtau_dq, dtau_dqd, coulomb_kink: b.kink };
        batch::rnea_derivatives(m, q, qd, qdd, batch::RneaOptions::of(terms), out)
    })?;
    to_dict(py, out, model.robot().dof(), "tau", Quantity::TorqueDerivatives(Terms::Full))
}

/// ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ and q̈ at (q, q̇, τ).
pub(crate) fn forward<'py>(
    py: Python<'py>,
    model: &Model,
    args: [&Bound<'py, PyAny>; 3],
    terms: Terms,
) -> PyResult<Bound<'py, PyDict>> {
    let out = run(py, model, ["q", "qd", "tau"], args, 3, |m, [q, qd, tau], b| {
        let [dqdd_dq, dqdd_dqd, dqdd_dtau] = b.matrices;
        let out = ForwardDynamicsDerivativesOut { qdd: b.vector, dqdd_dq, dqdd_dqd, dqdd_dtau, coulomb_kink: b.kink };
        batch::forward_dynamics_derivatives(m, q, qd, tau, batch::RneaOptions::of(terms), out)
    })?;
    to_dict(py, out, model.robot().dof(), "qdd", Quantity::AccelerationDerivatives(Terms::Full))
}
