//! `Robot.derivatives` and `Robot.forward_dynamics_derivatives`: rnea-dynamics' analytic
//! derivatives, one state per row, the rows in parallel tasks on the batch calls' pool; one
//! state on the calling thread, with the `Robot`'s kept workspace.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use rnea_dynamics::{DerivativesWorkspace, RneaOptions, forward_dynamics_derivatives, rnea_derivatives};

use crate::arrays::{Input, Lead, common_lead, output};
use crate::dispatch::Model;
use crate::error::value_error;
use crate::kernels::{check_finite, copy_rows};
use crate::threads::in_blocks;

/// The flat outputs of one derivative call: vectors (n per state), matrices (n² per state),
/// and the Coulomb-kink flags.
struct Outputs {
    vector: Vec<f64>,
    matrices: [Vec<f64>; 3],
    kink: Vec<bool>,
}

/// The derivatives of every state of `args` by `f`; one state (shape (n,)) on the calling
/// thread with the kept workspace, a batch on the pool.
fn run<'py>(
    py: Python<'py>,
    model: &Model,
    names: [&'static str; 3],
    args: [&Bound<'py, PyAny>; 3],
    matrices: usize,
    f: impl RowFn,
) -> PyResult<(Lead, Outputs)> {
    let n = model.robot().dof();
    let inputs = [Input::new(names[0], args[0])?, Input::new(names[1], args[1])?, Input::new(names[2], args[2])?];
    let lead = common_lead(&inputs.iter().collect::<Vec<_>>(), n)?;
    let rows = lead.rows();
    let nn = n.checked_mul(n).and_then(|x| x.checked_mul(rows)).ok_or_else(|| value_error("too many states"))?;
    let mut out = Outputs {
        vector: vec![0.0; rows * n],
        matrices: std::array::from_fn(|k| if k < matrices { vec![0.0; nn] } else { Vec::new() }),
        kink: vec![false; rows * n],
    };
    let slices = [inputs[0].values(), inputs[1].values(), inputs[2].values()];
    if lead == Lead::One {
        // a microsecond or two of work: a hand-off to the pool would cost more
        let [a, b, c] = &mut out.matrices;
        let piece = (0, &mut out.vector[..], &mut out.kink[..], [&mut a[..], &mut b[..], &mut c[..]]);
        model.with_derivatives(|ws| piece_rows(ws, n, &slices, false, piece, &f)).map_err(|(_, e)| value_error(e))?;
        return Ok((lead, out));
    }
    // block by block, Ctrl-C looked for in between
    in_blocks(py, rows, DERIVATIVE_ROWS_PER_BLOCK, |r| rows_in_parallel(model, n, &slices, &mut out, r, &f))?;
    Ok((lead, out))
}

/// Rows a rayon task takes at least: a derivative costs microseconds a row, so that tasks
/// of a few rows pay for their hand-off and a horizon of a few dozen states spreads over the
/// cores.
const ROWS_PER_TASK: usize = 4;

/// Rows between two looks for Ctrl-C (a derivative takes 1–3 µs a row on one core).
const DERIVATIVE_ROWS_PER_BLOCK: usize = 1 << 14;

/// The rows of one rayon task: its first row and its slices of the outputs.
type Piece<'a> = (usize, &'a mut [f64], &'a mut [bool], [&'a mut [f64]; 3]);

/// The function computing one state's derivatives into its slices of the outputs.
trait RowFn:
    Fn(&mut DerivativesWorkspace, [&[f64]; 3], &mut [f64], &mut [&mut [f64]; 3], &mut [bool]) -> Result<(), String> + Sync
{
}
impl<F> RowFn for F where
    F: Fn(&mut DerivativesWorkspace, [&[f64]; 3], &mut [f64], &mut [&mut [f64]; 3], &mut [bool]) -> Result<(), String>
        + Sync
{
}

/// `f` on the rows of `piece` with the workspace `ws`, each result checked finite; the error
/// of its first failing row, with the row (`row r: …` when `batched`).
fn piece_rows(
    ws: &mut DerivativesWorkspace,
    n: usize,
    inputs: &[&[f64]; 3],
    batched: bool,
    (first, v, kink, mats): Piece<'_>,
    f: &impl RowFn,
) -> Result<(), (usize, String)> {
    let nn = n * n;
    let [a, b, c] = mats;
    for k in 0..v.len() / n {
        let r = first + k;
        let row = |j: usize| &inputs[j][r * n..(r + 1) * n];
        let at = |m: String| (r, if batched { format!("row {r}: {m}") } else { m });
        let row_k = k..k + 1;
        let mut m = [rows_of(a, &row_k, nn), rows_of(b, &row_k, nn), rows_of(c, &row_k, nn)];
        let v = &mut v[k * n..(k + 1) * n];
        f(ws, [row(0), row(1), row(2)], v, &mut m, &mut kink[k * n..(k + 1) * n]).map_err(at)?;
        check_finite(v, batched.then_some(r)).map_err(|e| (r, e))?;
        for m in &m {
            check_finite(m, batched.then_some(r)).map_err(|e| (r, e))?;
        }
    }
    Ok(())
}

/// `f` on the rows `rows` of `inputs` (a batch) into `out`, in tasks of [`ROWS_PER_TASK`] rows
/// on the current pool (one workspace per task); the results do not depend on the split.
/// Returns the error of the lowest failing row.
fn rows_in_parallel(
    model: &Model,
    n: usize,
    inputs: &[&[f64]; 3],
    out: &mut Outputs,
    rows: std::ops::Range<usize>,
    f: &impl RowFn,
) -> Result<(), String> {
    use rayon::prelude::*;
    let (nn, per) = (n * n, ROWS_PER_TASK);
    let [m0, m1, m2] = &mut out.matrices;
    let (v, kink) = (&mut out.vector[rows.start * n..rows.end * n], &mut out.kink[rows.start * n..rows.end * n]);
    let (m0, m1, m2) = (rows_of(m0, &rows, nn), rows_of(m1, &rows, nn), rows_of(m2, &rows, nn));
    let pieces: Vec<Piece<'_>> = v
        .chunks_mut(per * n)
        .zip(kink.chunks_mut(per * n))
        .zip(matrix_chunks(m0, per * nn).zip(matrix_chunks(m1, per * nn)).zip(matrix_chunks(m2, per * nn)))
        .enumerate()
        .map(|(k, ((v, kink), ((a, b), c)))| (rows.start + k * per, v, kink, [a, b, c]))
        .collect();
    let first_error = pieces
        .into_par_iter()
        .map_init(|| DerivativesWorkspace::new(model.robot()), |ws, piece| piece_rows(ws, n, inputs, true, piece, f))
        .filter_map(Result::err)
        .min_by_key(|(r, _)| *r);
    first_error.map_or(Ok(()), |(_, e)| Err(e))
}

/// The rows `rows` of a buffer of rows of `len` values; an unused (empty) one as it is.
fn rows_of<'a>(m: &'a mut [f64], rows: &std::ops::Range<usize>, len: usize) -> &'a mut [f64] {
    if m.is_empty() { m } else { &mut m[rows.start * len..rows.end * len] }
}

/// `m` in chunks of `len` values; an unused (empty) matrix output as an empty slice for every
/// chunk of the others.
fn matrix_chunks(m: &mut [f64], len: usize) -> Box<dyn Iterator<Item = &mut [f64]> + '_> {
    if m.is_empty() { Box::new(std::iter::repeat_with(|| &mut [][..])) } else { Box::new(m.chunks_mut(len)) }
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

/// ∂τ/∂q, ∂τ/∂q̇ and τ at (q, q̇, q̈).
pub(crate) fn inverse<'py>(
    py: Python<'py>,
    model: &Model,
    args: [&Bound<'py, PyAny>; 3],
    opts: RneaOptions,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = model.robot();
    let n = robot.dof();
    let (lead, out) = run(py, model, ["q", "qd", "qdd"], args, 2, |ws, [q, qd, qdd], v, m, kink| {
        let d = rnea_derivatives(robot, ws, q, qd, qdd, opts).map_err(|e| e.to_string())?;
        v.copy_from_slice(d.tau);
        copy_rows(d.dtau_dq, m[0]);
        copy_rows(d.dtau_dqd, m[1]);
        kink.copy_from_slice(d.coulomb_kink);
        Ok(())
    })?;
    let dict = PyDict::new(py);
    let [dq, dqd, _] = out.matrices;
    dict.set_item("tau", output(py, out.vector, lead, &[n])?)?;
    dict.set_item("dtau_dq", output(py, dq, lead, &[n, n])?)?;
    dict.set_item("dtau_dqd", output(py, dqd, lead, &[n, n])?)?;
    dict.set_item("coulomb_kink", kink_array(py, out.kink, lead, n)?)?;
    Ok(dict)
}

/// ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ and q̈ at (q, q̇, τ).
pub(crate) fn forward<'py>(
    py: Python<'py>,
    model: &Model,
    args: [&Bound<'py, PyAny>; 3],
    opts: RneaOptions,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = model.robot();
    let n = robot.dof();
    let (lead, out) = run(py, model, ["q", "qd", "tau"], args, 3, |ws, [q, qd, tau], v, m, kink| {
        let d = forward_dynamics_derivatives(robot, ws, q, qd, tau, opts).map_err(|e| e.to_string())?;
        v.copy_from_slice(d.qdd);
        copy_rows(d.dqdd_dq, m[0]);
        copy_rows(d.dqdd_dqd, m[1]);
        copy_rows(d.dqdd_dtau, m[2]);
        kink.copy_from_slice(d.coulomb_kink);
        Ok(())
    })?;
    let dict = PyDict::new(py);
    let [dq, dqd, dtau] = out.matrices;
    dict.set_item("qdd", output(py, out.vector, lead, &[n])?)?;
    dict.set_item("dqdd_dq", output(py, dq, lead, &[n, n])?)?;
    dict.set_item("dqdd_dqd", output(py, dqd, lead, &[n, n])?)?;
    dict.set_item("dqdd_dtau", output(py, dtau, lead, &[n, n])?)?;
    dict.set_item("coulomb_kink", kink_array(py, out.kink, lead, n)?)?;
    Ok(dict)
}
