//! `Robot.ik`: one independent solve per target pose.

use ik_solver::{IkOptions, IkSolver, Target, Tolerance};
use linalg::rows_to_affine;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{Input, Lead, lead_of, output, output_bool, output_scalar};
use crate::dispatch::{IkRows, Model};
use crate::error::{Error, memory_error, try_filled, value_error};
use crate::threads::in_blocks;

/// The options of a preset name.
pub(crate) fn preset_options(preset: &str) -> PyResult<IkOptions> {
    match preset {
        "precise" => Ok(IkOptions::precise()),
        "fast" => Ok(IkOptions::default()),
        "seed" => Ok(IkOptions::seed().with_trajectory(false)),
        other => Err(value_error(format!("preset `{other}`: expected \"precise\", \"fast\" or \"seed\""))),
    }
}

/// The target of a row-major 4 × 4 homogeneous transform (its last row must be 0 0 0 1).
///
/// # Errors
/// [`Error::Target`] (of no row) for another last row.
pub(crate) fn pose_target(t: &[f64]) -> Result<Target, Error> {
    let last = [t[12], t[13], t[14], t[15]];
    if last != [0.0, 0.0, 0.0, 1.0] {
        return Err(Error::Target { row: None, last });
    }
    let rows: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| t[4 * i + j]));
    Ok(Target::pose(rows_to_affine(&rows)))
}

/// Targets solved between two looks for Ctrl-C (a solve takes 10–30 µs, a thousand when it
/// does not converge).
const IK_ROWS_PER_BLOCK: usize = 4096;

/// One solve per row of `targets` from the matching row of `q0`.
pub(crate) fn solve<'py>(
    py: Python<'py>,
    model: &Model,
    targets: &Bound<'py, PyAny>,
    q0: Option<&Bound<'py, PyAny>>,
    preset: &str,
) -> PyResult<IkResult> {
    let robot = model.robot();
    let n = robot.dof();
    let opts = preset_options(preset)?;
    let mut targets = Input::new("targets", targets)?;
    let target_lead = lead_of(&targets, &[4, 4])?;
    let start = q0.map(|q| Input::new("q0", q)).transpose()?;
    // q0: one start for every target, or one per target; one target with N starts is N solves
    let q0_lead = match &start {
        Some(s) => lead_of(s, &[n])?,
        None => Lead::One,
    };
    let lead = match (target_lead, q0_lead) {
        (t, Lead::One) | (t, Lead::Many(1)) if t != Lead::One => t,
        (Lead::One | Lead::Many(1), q) => q,
        (t, q) if t == q => t,
        (t, q) => {
            return Err(value_error(format!(
                "q0 holds {} starts but targets holds {} poses: give one start (n,) or one per target (N, n)",
                q.rows(),
                t.rows()
            )));
        }
    };
    let rows = lead.rows();
    targets.broadcast(rows, 16)?;
    let zeros = vec![0.0; n];
    let q0_values: &[f64] = start.as_ref().map_or(&zeros, Input::values);
    let shared_start = q0_values.len() == n;
    let mut q = try_filled(rows.checked_mul(n).ok_or_else(|| memory_error("too many targets"))?, 0.0, "the solutions")?;
    let mut converged = try_filled(rows, false, "the convergence flags")?;
    let mut error = try_filled(rows, 0.0, "the errors")?;
    let t = targets.values();
    let batched = matches!(lead, Lead::Many(_));
    let mut all =
        IkRows { targets: t, q0: q0_values, shared_start, q: &mut q, converged: &mut converged, error: &mut error };
    if !batched {
        // one target: on the calling thread, never through a thread pool
        py.detach(|| model.ik(&opts, all.block(0..1, n), false, 0))?;
    } else {
        // block by block, Ctrl-C looked for in between
        in_blocks(py, rows, IK_ROWS_PER_BLOCK, |r| {
            let first = r.start;
            model.ik(&opts, all.block(r, n), batched, first)
        })?;
    }
    let q = output(py, q, lead, &[n])?;
    let converged = output_bool(py, converged, lead)?;
    let error = output_scalar(py, error, lead)?;
    Ok(IkResult {
        q: q.unbind(),
        converged: converged.unbind(),
        error: error.unbind(),
        tolerance: opts.tolerance,
        preset: preset.to_string(),
    })
}

/// What ``Robot.ik`` returns: the solutions, whether each met the preset's tolerance, the
/// remaining errors, and that tolerance. Unpacks as the tuple ``(q, converged, error)``.
#[pyclass(frozen, module = "serialink", name = "IkResult")]
pub(crate) struct IkResult {
    q: Py<PyAny>,
    converged: Py<PyAny>,
    error: Py<PyAny>,
    tolerance: Tolerance,
    preset: String,
}

impl IkResult {
    fn items<'py>(&self, py: Python<'py>) -> [Bound<'py, PyAny>; 3] {
        [self.q.bind(py).clone(), self.converged.bind(py).clone(), self.error.bind(py).clone()]
    }
}

#[pymethods]
impl IkResult {
    /// The solutions, (n,) or (N, n) (rad or m).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.q.bind(py).clone()
    }

    /// Whether each solve met ``tolerance``: a bool, or (N,) bool.
    #[getter]
    fn converged<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.converged.bind(py).clone()
    }

    /// The remaining task-error norm ‖e‖ of each solve (position in m and orientation in rad
    /// in one vector): a float, or (N,).
    #[getter]
    fn error<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.error.bind(py).clone()
    }

    /// The preset that ran: ``"precise"``, ``"fast"`` or ``"seed"``.
    #[getter]
    fn preset(&self) -> &str {
        &self.preset
    }

    /// The stop rule ``converged`` reports, as a dict: ``{"error_norm": t}`` (‖e‖ < t, the
    /// seed's 0.5) or ``{"position": p, "orientation": o}`` (‖e_p‖ < p in m and ‖e_o‖ < o in
    /// rad: 1e-9 for ``"precise"``, 1e-6 for ``"fast"``).
    #[getter]
    fn tolerance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match self.tolerance {
            Tolerance::ErrorNorm(t) => d.set_item("error_norm", t)?,
            Tolerance::Separate { position, orientation } => {
                d.set_item("position", position)?;
                d.set_item("orientation", orientation)?;
            }
        }
        Ok(d)
    }

    /// Pickling (a worker's results cross processes): rebuilt from the arrays and the preset.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py.get_type::<IkResult>().getattr("_rebuild")?;
        let [q, converged, error] = self.items(py);
        let args = PyTuple::new(py, [q, converged, error, self.preset.clone().into_pyobject(py)?.into_any()])?;
        PyTuple::new(py, [rebuild, args.into_any()])
    }

    /// The inverse of ``__reduce__``.
    #[staticmethod]
    fn _rebuild(
        q: Bound<'_, PyAny>,
        converged: Bound<'_, PyAny>,
        error: Bound<'_, PyAny>,
        preset: &str,
    ) -> PyResult<Self> {
        Ok(Self {
            q: q.unbind(),
            converged: converged.unbind(),
            error: error.unbind(),
            tolerance: preset_options(preset)?.tolerance,
            preset: preset.to_string(),
        })
    }

    fn __len__(&self) -> usize {
        3
    }

    fn __getitem__<'py>(&self, py: Python<'py>, index: isize) -> PyResult<Bound<'py, PyAny>> {
        let i = if index < 0 { index + 3 } else { index };
        match usize::try_from(i) {
            Ok(i) if i < 3 => Ok(self.items(py)[i].clone()),
            _ => Err(pyo3::exceptions::PyIndexError::new_err(
                "IkResult index out of range (it holds q, converged, error)",
            )),
        }
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyTuple::new(py, self.items(py))?.as_any().try_iter()?.into_any())
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let tol = self.tolerance(py)?.repr()?.to_string();
        let conv = self.converged.bind(py).repr()?.to_string();
        Ok(format!("IkResult(preset={:?}, tolerance={tol}, converged={conv})", self.preset))
    }
}

/// The scalar path: one `IkSolver`, one solve per row of `rows`; `batched`: errors name the
/// row.
pub(crate) fn solve_rows(
    robot: &dh_model::Robot,
    opts: &IkOptions,
    rows: IkRows<'_>,
    batched: bool,
) -> Result<(), Error> {
    let n = robot.dof();
    let IkRows { targets, q0, shared_start, q, converged, error } = rows;
    let mut solver = IkSolver::new(robot, *opts).map_err(|source| Error::Ik { row: None, source })?;
    for r in 0..converged.len() {
        let at = |e: Error| if batched { e.at_row(r) } else { e };
        let target = pose_target(&targets[16 * r..16 * (r + 1)]).map_err(at)?;
        let qr = &mut q[r * n..(r + 1) * n];
        qr.copy_from_slice(if shared_start { q0 } else { &q0[r * n..(r + 1) * n] });
        let outcome =
            solver.solve_in_place(robot, &target, qr, None).map_err(|source| at(Error::Ik { row: None, source }))?;
        converged[r] = outcome.converged();
        error[r] = outcome.error.norm;
    }
    Ok(())
}
