//! `Robot.ik`: one independent solve per target pose.

use ik_solver::{IkOptions, IkSolver, Target};
use linalg::rows_to_affine;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::{Input, Lead, lead_of, output, output_bool, output_scalar};
use crate::dispatch::Model;
use crate::error::value_error;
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
pub(crate) fn pose_target(t: &[f64]) -> Result<Target, String> {
    let last = [t[12], t[13], t[14], t[15]];
    if last != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!("target: the last row of a homogeneous transform must be [0, 0, 0, 1], got {last:?}"));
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
) -> PyResult<Bound<'py, PyTuple>> {
    let robot = model.robot();
    let n = robot.dof();
    let opts = preset_options(preset)?;
    let targets = Input::new("targets", targets)?;
    let lead = lead_of(&targets, &[4, 4])?;
    let rows = lead.rows();
    let start = q0.map(|q| Input::new("q0", q)).transpose()?;
    // q0: one start for every target, or one per target
    let q0_lead = match &start {
        Some(s) => lead_of(s, &[n])?,
        None => Lead::One,
    };
    if q0_lead != Lead::One && q0_lead != lead {
        return Err(value_error(format!(
            "q0 holds {} starts but targets holds {} poses: give one start (n,) or one per target (N, n)",
            q0_lead.rows(),
            rows
        )));
    }
    let zeros = vec![0.0; n];
    let q0_values: &[f64] = start.as_ref().map_or(&zeros, Input::values);
    let shared_start = q0_lead == Lead::One;
    let mut q = vec![0.0; rows.checked_mul(n).ok_or_else(|| value_error("too many targets"))?];
    let mut converged = vec![false; rows];
    let mut error = vec![0.0; rows];
    let t = targets.values();
    let batched = matches!(lead, Lead::Many(_));
    // block by block, Ctrl-C looked for in between
    in_blocks(py, rows, IK_ROWS_PER_BLOCK, |r| {
        let q0 = if shared_start { q0_values } else { &q0_values[r.start * n..r.end * n] };
        model.ik(
            &opts,
            &t[r.start * 16..r.end * 16],
            q0,
            shared_start,
            &mut q[r.start * n..r.end * n],
            &mut converged[r.clone()],
            &mut error[r.clone()],
            batched,
            r.start,
        )
    })?;
    let q = output(py, q, lead, &[n])?;
    let converged = output_bool(py, converged, lead)?;
    let error = output_scalar(py, error, lead)?;
    PyTuple::new(py, [q, converged, error])
}

/// The scalar path: one `IkSolver`, one solve per row.
pub(crate) fn solve_rows(
    robot: &dh_model::Robot,
    opts: &IkOptions,
    targets: &[f64],
    q0: &[f64],
    shared_start: bool,
    q: &mut [f64],
    converged: &mut [bool],
    error: &mut [f64],
    batched: bool,
) -> Result<(), String> {
    let n = robot.dof();
    let mut solver = IkSolver::new(robot, *opts).map_err(|e| e.to_string())?;
    for r in 0..converged.len() {
        let at = |m: String| if batched { format!("row {r}: {m}") } else { m };
        let target = pose_target(&targets[16 * r..16 * (r + 1)]).map_err(at)?;
        let qr = &mut q[r * n..(r + 1) * n];
        qr.copy_from_slice(if shared_start { q0 } else { &q0[r * n..(r + 1) * n] });
        let outcome = solver.solve_in_place(robot, &target, qr, None).map_err(|e| at(e.to_string()))?;
        converged[r] = outcome.converged();
        error[r] = outcome.error.norm;
    }
    Ok(())
}
