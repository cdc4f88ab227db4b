//! Reference files (format: `tests/data/reference/README.md`) against the workspace.
//!
//! Every key of every case is compared, with the tolerance [`REFERENCE_TOLERANCE`] on the
//! README's measure max|a − b| / (1 + max|b|). A key the workspace cannot compute, or does not
//! know, gives a MISSING row: never a pass.

use std::collections::BTreeSet;
use std::path::Path;

use dh_model::{RefValue, ReferenceCase, ReferenceFile, Robot, load_reference};
use fdyn_sim::{FdMethod, FdWorkspace, forward_dynamics};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::{MatRef, affine_to_rows};
use rnea_dynamics::{
    DynamicsWorkspace, Motors, RneaOptions, coriolis_torques, crba, gravity_torques, kinetic_energy, rnea,
};

use super::row::{ErrorStats, Row};

/// Relative tolerance of every reference quantity.
pub const REFERENCE_TOLERANCE: f64 = 1e-10;

/// The quantities of the reference format, in the order of its README.
pub const KNOWN_QUANTITIES: &[&str] = &[
    "T",
    "J",
    "tau",
    "tau_rigid",
    "M",
    "M_rigid",
    "gravity_torque",
    "coriolis_torque",
    "qdd_fd",
    "qdd_fd_rigid",
    "kinetic_energy",
];

/// A computed quantity: row-major values and the shape (rows, columns); vectors are n × 1,
/// scalars 1 × 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Computed {
    /// Values, row by row.
    pub values: Vec<f64>,
    /// (rows, columns).
    pub shape: (usize, usize),
}

impl Computed {
    fn vector(v: &[f64]) -> Self {
        Self { values: v.to_vec(), shape: (v.len(), 1) }
    }
    fn matrix(m: MatRef<'_>) -> Self {
        let values = (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect();
        Self { values, shape: (m.nrows(), m.ncols()) }
    }
}

/// Why a quantity has no computed value.
#[derive(Debug, Clone, PartialEq)]
pub enum NotComputed {
    /// The workspace has no computation for it (MISSING).
    Missing(String),
    /// The algorithm returned an error (FAIL).
    Error(String),
}

/// The reference value flattened row by row, with its shape; `None` for a ragged matrix.
#[must_use]
pub fn flatten(v: &RefValue) -> Option<Computed> {
    match v {
        RefValue::Scalar(s) => Some(Computed { values: vec![*s], shape: (1, 1) }),
        RefValue::Vector(x) => Some(Computed::vector(x)),
        RefValue::Matrix(rows) => {
            let cols = rows.first().map_or(0, Vec::len);
            if rows.iter().any(|r| r.len() != cols) {
                return None;
            }
            Some(Computed { values: rows.concat(), shape: (rows.len(), cols) })
        }
    }
}

/// Buffers of every algorithm for one robot, and the map from reference keys to them.
#[derive(Debug)]
pub struct Evaluator<'r> {
    robot: &'r Robot,
    kin: KinematicsWorkspace,
    dynamics: DynamicsWorkspace,
    fd: FdWorkspace,
}

impl<'r> Evaluator<'r> {
    /// Workspaces for `robot`.
    #[must_use]
    pub fn new(robot: &'r Robot) -> Self {
        Self {
            robot,
            kin: KinematicsWorkspace::new(robot),
            dynamics: DynamicsWorkspace::new(robot),
            fd: FdWorkspace::new(robot),
        }
    }

    /// Computes the reference quantity `key` for `case`.
    ///
    /// # Errors
    /// [`NotComputed::Missing`] for a key the workspace cannot compute or does not know,
    /// [`NotComputed::Error`] when the algorithm fails.
    pub fn compute(&mut self, key: &str, case: &ReferenceCase) -> Result<Computed, NotComputed> {
        let err = |e: &dyn std::fmt::Display| NotComputed::Error(e.to_string());
        let robot = self.robot;
        match key {
            "T" => {
                let t = forward_kinematics(robot, &mut self.kin, &case.q).map_err(|e| err(&e))?;
                Ok(Computed { values: affine_to_rows(t).concat(), shape: (4, 4) })
            }
            "J" => Ok(Computed::matrix(jacobian(robot, &mut self.kin, &case.q).map_err(|e| err(&e))?)),
            "tau" => Ok(Computed::vector(
                rnea(robot, &mut self.dynamics, &case.q, &case.qd, &case.qdd, RneaOptions::FULL)
                    .map_err(|e| err(&e))?,
            )),
            "tau_rigid" => Ok(Computed::vector(
                rnea(robot, &mut self.dynamics, &case.q, &case.qd, &case.qdd, RneaOptions::RIGID)
                    .map_err(|e| err(&e))?,
            )),
            "M" => Ok(Computed::matrix(crba(robot, &mut self.dynamics, &case.q, Motors::Model).map_err(|e| err(&e))?)),
            "M_rigid" => {
                Ok(Computed::matrix(crba(robot, &mut self.dynamics, &case.q, Motors::None).map_err(|e| err(&e))?))
            }
            "gravity_torque" => Ok(Computed::vector(
                gravity_torques(robot, &mut self.dynamics, &case.q, Motors::Model).map_err(|e| err(&e))?,
            )),
            "coriolis_torque" => Ok(Computed::vector(
                coriolis_torques(robot, &mut self.dynamics, &case.q, &case.qd, Motors::Model).map_err(|e| err(&e))?,
            )),
            "kinetic_energy" => {
                let e =
                    kinetic_energy(robot, &mut self.dynamics, &case.q, &case.qd, Motors::Model).map_err(|e| err(&e))?;
                Ok(Computed { values: vec![e], shape: (1, 1) })
            }
            "qdd_fd" | "qdd_fd_rigid" => {
                let opts = if key == "qdd_fd" { RneaOptions::FULL } else { RneaOptions::RIGID };
                Ok(Computed::vector(
                    forward_dynamics(robot, &mut self.fd, FdMethod::Auto, &case.q, &case.qd, &case.tau_in, opts)
                        .map_err(|e| err(&e))?,
                ))
            }
            _ => Err(NotComputed::Missing(
                "unknown quantity: not in the reference format, the workspace has no computation for it".into(),
            )),
        }
    }
}

/// The keys present in any case, known quantities first (in [`KNOWN_QUANTITIES`] order),
/// then unknown keys alphabetically.
#[must_use]
pub fn quantity_keys(file: &ReferenceFile) -> Vec<String> {
    let present: BTreeSet<&str> = file.cases.iter().flat_map(|c| c.values.keys().map(String::as_str)).collect();
    let mut keys: Vec<String> =
        KNOWN_QUANTITIES.iter().filter(|k| present.contains(*k)).map(|k| k.to_string()).collect();
    keys.extend(present.iter().filter(|k| !KNOWN_QUANTITIES.contains(k)).map(|k| k.to_string()));
    keys
}

/// Compares one loaded reference file: a row per quantity present.
#[must_use]
pub fn compare_file(label: &str, file: &ReferenceFile) -> Vec<Row> {
    if file.cases.is_empty() {
        return vec![Row::failed(label, "cases", "the file has no cases")];
    }
    let mut eval = Evaluator::new(&file.robot);
    let mut rows = Vec::new();
    for key in quantity_keys(file) {
        let mut stats = ErrorStats::new(REFERENCE_TOLERANCE);
        let mut missing = None;
        for (index, case) in file.cases.iter().enumerate() {
            let Some(value) = case.values.get(&key) else { continue };
            let Some(reference) = flatten(value) else {
                stats.fail(index, format!("case {index}: ragged matrix"));
                continue;
            };
            match eval.compute(&key, case) {
                Ok(c) if c.shape != reference.shape => {
                    stats.cases += 1;
                    stats.fail(
                        index,
                        format!(
                            "case {index}: computed {}×{}, reference {}×{}",
                            c.shape.0, c.shape.1, reference.shape.0, reference.shape.1
                        ),
                    );
                }
                Ok(c) => stats.add(index, &c.values, &reference.values),
                Err(NotComputed::Missing(why)) => {
                    missing = Some(why);
                    break;
                }
                Err(NotComputed::Error(e)) => {
                    stats.cases += 1;
                    stats.fail(index, format!("case {index}: {e}"));
                }
            }
        }
        rows.push(match missing {
            Some(why) => Row::missing(label, &key, why),
            None => stats.into_row(label, &key, ""),
        });
    }
    rows
}

/// Loads and compares one reference file; a file that cannot be read or parsed gives one
/// FAIL row (`file`) with the reason.
#[must_use]
pub fn validate_file(path: &Path) -> Vec<Row> {
    let label = path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned());
    match load_reference(path) {
        Ok(file) => compare_file(&label, &file),
        Err(e) => vec![Row::failed(&label, "file", format!("cannot read {}: {e}", path.display()))],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dh_model::parse_reference;

    #[test]
    fn flatten_is_row_major_and_rejects_ragged_matrices() {
        let m = RefValue::Matrix(vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
        assert_eq!(flatten(&m).unwrap(), Computed { values: vec![1.0, 2.0, 3.0, 4.0], shape: (2, 2) });
        assert!(flatten(&RefValue::Matrix(vec![vec![1.0], vec![]])).is_none());
    }

    #[test]
    fn unknown_keys_are_missing_never_passing() {
        let text = r#"{"name":"one","joints":[{"a":1.0}],
            "cases":[{"q":[0.0],"qd":[0.0],"qdd":[0.0],"tau_in":[0.0],
                      "T":[[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]],"jerk":[1.0]}]}"#;
        let file = parse_reference(text).unwrap();
        let rows = compare_file("one", &file);
        assert_eq!(rows.len(), 2);
        assert_eq!((rows[0].quantity.as_str(), rows[0].status), ("T", super::super::Status::Pass));
        assert_eq!((rows[1].quantity.as_str(), rows[1].status), ("jerk", super::super::Status::Missing));
    }

    #[test]
    fn shape_mismatch_fails() {
        let text = r#"{"name":"one","joints":[{"a":1.0}],
            "cases":[{"q":[0.0],"qd":[0.0],"qdd":[0.0],"tau_in":[0.0],"J":[[1,0,0,0,0,0]]}]}"#;
        let rows = compare_file("one", &parse_reference(text).unwrap());
        assert_eq!(rows[0].status, super::super::Status::Fail);
        assert!(rows[0].note.contains("6×1"), "{}", rows[0].note);
    }
}
