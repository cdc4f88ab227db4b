//! Analytic derivatives of the inverse and forward dynamics at many configurations:
//! `rnea_dynamics`' scalar kernels ([`rnea_dynamics::rnea_derivatives`],
//! [`rnea_dynamics::forward_dynamics_derivatives`]) one row after another, the rows in
//! parallel tasks (a row costs microseconds: there is nothing for SIMD lanes to share but the
//! model). Matrices are row-major n × n per configuration, row i the output's entry i, column j
//! the input's entry j: a batch of ∂τ/∂q is N × n², numpy's (N, n, n).

use linalg::mat_to_rows;
use rnea_dynamics::{DerivativesWorkspace, RneaOptions};

use crate::drive::Output;
use crate::model::check_len;
use crate::{BatchError, BatchModel};

/// The outputs of [`rnea_derivatives`], each N rows: `tau` N × n, `dtau_dq` and `dtau_dqd`
/// N × n² (row-major n × n per configuration: row i = τ_i, column j = q_j or q̇_j),
/// `coulomb_kink` N × n (see [`rnea_dynamics::RneaDerivatives::coulomb_kink`]).
#[derive(Debug)]
pub struct RneaDerivativesOut<'a> {
    /// τ(q, q̇, q̈), as [`rnea_with`](crate::rnea_with) with the same options.
    pub tau: &'a mut [f64],
    /// ∂τ/∂q.
    pub dtau_dq: &'a mut [f64],
    /// ∂τ/∂q̇ (at a Coulomb kink the one-sided, viscous value).
    pub dtau_dqd: &'a mut [f64],
    /// Per joint: q̇_i = 0 exactly with Coulomb friction on, where τ_i jumps.
    pub coulomb_kink: &'a mut [bool],
}

/// The outputs of [`forward_dynamics_derivatives`], each N rows: `qdd` N × n, `dqdd_dq`,
/// `dqdd_dqd`, `dqdd_dtau` N × n² (row-major n × n per configuration), `coulomb_kink` N × n.
#[derive(Debug)]
pub struct ForwardDynamicsDerivativesOut<'a> {
    /// q̈(q, q̇, τ).
    pub qdd: &'a mut [f64],
    /// ∂q̈/∂q.
    pub dqdd_dq: &'a mut [f64],
    /// ∂q̈/∂q̇.
    pub dqdd_dqd: &'a mut [f64],
    /// ∂q̈/∂τ = M(q)⁻¹.
    pub dqdd_dtau: &'a mut [f64],
    /// Per joint: q̇_i = 0 exactly with Coulomb friction on.
    pub coulomb_kink: &'a mut [bool],
}

/// τ and its derivatives ∂τ/∂q, ∂τ/∂q̇ at every configuration (q, q̇, q̈) (each N × n), with
/// `opts` ([`RneaOptions::FULL`]: gravity, friction, rotors; [`RneaOptions::RIGID`]: rigid
/// links with gravity), as [`rnea_dynamics::rnea_derivatives`] gives them row by row.
///
/// # Errors
/// [`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row for a NaN/∞, [`BatchError::NonFinite`] for a result
/// that overflows (`index` counts the row's entries of τ, then ∂τ/∂q, then ∂τ/∂q̇).
///
/// # Example
/// ```
/// use batch::{BatchModel, RneaDerivativesOut, RneaOptions, rnea_derivatives};
///
/// let m = BatchModel::builtin("puma560")?;
/// let (n, rows) = (m.dof(), 2);
/// let q = vec![0.3; rows * n];
/// let zeros = vec![0.0; rows * n];
/// let (mut tau, mut dq, mut dqd) = (vec![0.0; rows * n], vec![0.0; rows * n * n], vec![0.0; rows * n * n]);
/// let mut kink = vec![false; rows * n];
/// let out = RneaDerivativesOut { tau: &mut tau, dtau_dq: &mut dq, dtau_dqd: &mut dqd, coulomb_kink: &mut kink };
/// rnea_derivatives(&m, &q, &zeros, &zeros, RneaOptions::RIGID, out)?;
/// // at rest ∂τ/∂q̇ vanishes (no friction in the rigid model)
/// assert!(dqd.iter().all(|&x| x == 0.0));
/// # Ok::<(), batch::BatchError>(())
/// ```
pub fn rnea_derivatives(
    m: &BatchModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
    out: RneaDerivativesOut<'_>,
) -> Result<(), BatchError> {
    let RneaDerivativesOut { tau, dtau_dq, dtau_dqd, coulomb_kink } = out;
    let (n, rows) = (m.dof(), m.rows("q", q)?);
    check_len("qd", qd, rows, n)?;
    check_len("qdd", qdd, rows, n)?;
    check_len("tau", tau, rows, n)?;
    check_len("dtau_dq", dtau_dq, rows, n * n)?;
    check_len("dtau_dqd", dtau_dqd, rows, n * n)?;
    check_len("coulomb_kink", coulomb_kink, rows, n)?;
    // no third matrix: a slice of a zero-sized type (no allocation)
    let mut none = vec![(); rows * n * n];
    let robot = m.robot();
    per_row(m, rows, tau, [dtau_dq, dtau_dqd], &mut none, coulomb_kink, |ws, r, out| {
        let at = |k: usize| &[q, qd, qdd][k][r * n..(r + 1) * n];
        let d = rnea_dynamics::rnea_derivatives(robot, ws, at(0), at(1), at(2), opts)
            .map_err(|e| BatchError::dynamics(r, e))?;
        out.vector.copy_from_slice(d.tau);
        mat_to_rows(d.dtau_dq, out.matrices[0]);
        mat_to_rows(d.dtau_dqd, out.matrices[1]);
        out.kink.copy_from_slice(d.coulomb_kink);
        Ok(())
    })
}

/// q̈ and its derivatives ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ at every configuration (q, q̇, τ) (each
/// N × n), with `opts`, as [`rnea_dynamics::forward_dynamics_derivatives`] gives them row by
/// row.
///
/// # Errors
/// As [`rnea_derivatives`], and [`BatchError::Algorithm`] naming the row where M(q) is not
/// positive definite (`index` of [`BatchError::NonFinite`] counts q̈, then the three matrices).
pub fn forward_dynamics_derivatives(
    m: &BatchModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
    out: ForwardDynamicsDerivativesOut<'_>,
) -> Result<(), BatchError> {
    let ForwardDynamicsDerivativesOut { qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, coulomb_kink } = out;
    let (n, rows) = (m.dof(), m.rows("q", q)?);
    check_len("qd", qd, rows, n)?;
    check_len("tau", tau, rows, n)?;
    check_len("qdd", qdd, rows, n)?;
    check_len("dqdd_dq", dqdd_dq, rows, n * n)?;
    check_len("dqdd_dqd", dqdd_dqd, rows, n * n)?;
    check_len("dqdd_dtau", dqdd_dtau, rows, n * n)?;
    check_len("coulomb_kink", coulomb_kink, rows, n)?;
    let robot = m.robot();
    per_row(m, rows, qdd, [dqdd_dq, dqdd_dqd], dqdd_dtau, coulomb_kink, |ws, r, out| {
        let at = |k: usize| &[q, qd, tau][k][r * n..(r + 1) * n];
        let d = rnea_dynamics::forward_dynamics_derivatives(robot, ws, at(0), at(1), at(2), opts)
            .map_err(|e| BatchError::dynamics(r, e))?;
        out.vector.copy_from_slice(d.qdd);
        mat_to_rows(d.dqdd_dq, out.matrices[0]);
        mat_to_rows(d.dqdd_dqd, out.matrices[1]);
        mat_to_rows(d.dqdd_dtau, out.third);
        out.kink.copy_from_slice(d.coulomb_kink);
        Ok(())
    })
}

/// One row's slices of the outputs.
struct RowOut<'a, C> {
    vector: &'a mut [f64],
    matrices: [&'a mut [f64]; 2],
    third: &'a mut [C],
    kink: &'a mut [bool],
}

/// Rows a task takes at least: a derivative costs 1–3 µs a row (puma560, panda), so that a
/// task pays for its hand-off, and a horizon of a few dozen states spreads over the cores.
#[cfg(feature = "parallel")]
const ROWS_PER_TASK: usize = 4;

/// `f(workspace, row, outputs of the row)` for every row, in groups of [`ROWS_PER_TASK`] rows,
/// then the row's results checked finite: from a pool thread in rayon tasks of one or more
/// groups, from a thread outside any pool on it and the global pool's threads
/// ([`beside_the_caller`](crate::drive::beside_the_caller)), each with a workspace leased from
/// the model; a call of one group, or on one thread, runs on the calling thread. Returns the
/// error of the lowest failing row.
fn per_row<C: Output, F>(
    m: &BatchModel,
    rows: usize,
    vector: &mut [f64],
    [m0, m1]: [&mut [f64]; 2],
    third: &mut [C],
    kink: &mut [bool],
    f: F,
) -> Result<(), BatchError>
where
    F: Fn(&mut DerivativesWorkspace, usize, RowOut<'_, C>) -> Result<(), BatchError> + Sync,
{
    if rows == 0 {
        return Ok(());
    }
    let n = m.dof();
    let nn = n * n;
    let lease = || m.workspaces().lease(0, || DerivativesWorkspace::new(m.robot()));
    let task = |ws: &mut DerivativesWorkspace,
                first: usize,
                v: &mut [f64],
                a: &mut [f64],
                b: &mut [f64],
                c: &mut [C],
                kink: &mut [bool]| {
        let rows = first..first + v.len() / n;
        for (k, r) in rows.enumerate() {
            let (vr, kr) = (&mut v[k * n..(k + 1) * n], &mut kink[k * n..(k + 1) * n]);
            let (ar, br, cr) =
                (&mut a[k * nn..(k + 1) * nn], &mut b[k * nn..(k + 1) * nn], &mut c[k * nn..(k + 1) * nn]);
            f(ws, r, RowOut { vector: vr, matrices: [ar, br], third: cr, kink: kr })?;
            let mut offset = 0;
            for (bad, len) in
                [(f64::first_bad(vr), n), (f64::first_bad(ar), nn), (f64::first_bad(br), nn), (C::first_bad(cr), nn)]
            {
                if let Some((i, value)) = bad {
                    return Err(BatchError::NonFinite { row: r, index: offset + i, value, quantity: None });
                }
                offset += len;
            }
        }
        Ok(())
    };
    #[cfg(feature = "parallel")]
    {
        use crate::drive::{Cut, beside_the_caller, run_tasks};
        use rayon::prelude::*;
        let per = ROWS_PER_TASK;
        let groups = rows.div_ceil(per);
        let threads = rayon::current_num_threads().min(groups);
        if threads > 1 && rayon::current_thread_index().is_some() {
            let groups = vector
                .par_chunks_mut(per * n)
                .zip(m0.par_chunks_mut(per * nn))
                .zip(m1.par_chunks_mut(per * nn))
                .zip(third.par_chunks_mut(per * nn))
                .zip(kink.par_chunks_mut(per * n))
                .enumerate();
            return run_tasks(groups, (1, 1), lease, |ws, (k, ((((v, a), b), c), kink))| {
                task(ws, k * per, v, a, b, c, kink)
            });
        }
        if threads > 1 {
            let parts = (
                (((Cut(vector, per * n), Cut(m0, per * nn)), Cut(m1, per * nn)), Cut(third, per * nn)),
                Cut(kink, per * n),
            );
            return beside_the_caller(groups, threads, 1, parts, &lease, &|ws, g, ((((v, a), b), c), kink)| {
                task(ws, g * per, v.0, a.0, b.0, c.0, kink.0)
            });
        }
    }
    // one thread, or one group: on the calling thread (a one-state call costs a microsecond
    // or two, a hand-off to the pool more)
    task(&mut lease(), 0, vector, m0, m1, third, kink)
}
