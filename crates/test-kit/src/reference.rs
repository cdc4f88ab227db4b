//! The reference data (`tests/data/reference/*.json`, format: its `README.md`): the files,
//! their cases, and where a value comes from (file, case, key) for failure messages.
//!
//! Files are read by dh-model's reader ([`dh_model::load_reference`]); this module only finds
//! them, loads them all with a message that names the file that fails, and walks the cases.
//! Nothing here calls an algorithm: that is [`crate::quantity`] (feature `algorithms`).

use std::path::{Path, PathBuf};

use dh_model::{RefValue, ReferenceCase, ReferenceFile, Robot, load_reference};
use linalg::MatRef;

/// The quantities of the reference format, in the order of its README. Every one has a
/// computation in [`crate::quantity`]; a key outside this list has none.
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

/// Files in the repository's reference data (`tests/data/reference/*.json`).
pub const REFERENCE_FILE_COUNT: usize = 8;

/// Cases in every reference file.
pub const CASES_PER_FILE: usize = 20;

/// The repository's reference data directory, `tests/data/reference`.
#[must_use]
pub fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference")
}

/// The `*.json` files of `dir`, sorted by name.
///
/// # Errors
/// The I/O error if `dir` cannot be listed.
pub fn json_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|x| x == "json") {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// The repository's reference files ([`json_files`] of [`reference_dir`]).
///
/// # Panics
/// If the directory cannot be listed or does not hold [`REFERENCE_FILE_COUNT`] files.
#[must_use]
pub fn reference_files() -> Vec<PathBuf> {
    let dir = reference_dir();
    let files = json_files(&dir).unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()));
    assert_eq!(files.len(), REFERENCE_FILE_COUNT, "reference files in {}: {files:?}", dir.display());
    files
}

/// One loaded reference file.
#[derive(Debug, Clone)]
pub struct Reference {
    /// The file's stem (`puma560_rotor`): what failure messages and validate rows call it.
    pub name: String,
    /// The robot and the cases.
    pub file: ReferenceFile,
}

impl Reference {
    /// The robot the file describes.
    #[must_use]
    pub fn robot(&self) -> &Robot {
        &self.file.robot
    }

    /// The file's cases, each with where it comes from.
    pub fn cases(&self) -> impl Iterator<Item = Case<'_>> {
        self.file.cases.iter().enumerate().map(|(index, data)| Case {
            file: &self.name,
            index,
            robot: &self.file.robot,
            data,
        })
    }
}

/// The stem of a file name, the path itself where it has none.
#[must_use]
pub fn file_label(path: &Path) -> String {
    path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned())
}

/// Every repository reference file, loaded, sorted by name.
///
/// # Panics
/// As [`reference_files`], if a file does not load (naming it), or if a file does not hold
/// [`CASES_PER_FILE`] cases.
#[must_use]
pub fn reference_data() -> Vec<Reference> {
    reference_files()
        .iter()
        .map(|path| {
            let file = load_reference(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(file.cases.len(), CASES_PER_FILE, "cases in {}", path.display());
            Reference { name: file_label(path), file }
        })
        .collect()
}

/// One case of a reference file, with where it comes from.
#[derive(Debug, Clone, Copy)]
pub struct Case<'a> {
    /// The file's stem.
    pub file: &'a str,
    /// The case's index in the file (0-based, as in the JSON array).
    pub index: usize,
    /// The file's robot.
    pub robot: &'a Robot,
    /// The inputs (`q`, `qd`, `qdd`, `tau_in`) and every quantity of the case.
    pub data: &'a ReferenceCase,
}

impl Case<'_> {
    /// `"<file> case <index> <what>"`: the start of every failure message about this case.
    #[must_use]
    pub fn at(&self, what: &str) -> String {
        format!("{} case {} {what}", self.file, self.index)
    }

    /// The reference value of `key` flattened ([`flatten`]); `None` if the case has no `key`.
    ///
    /// # Panics
    /// If the value is a ragged matrix (naming file, case and key).
    #[must_use]
    pub fn expected(&self, key: &str) -> Option<Values> {
        let value = self.data.values.get(key)?;
        Some(flatten(value).unwrap_or_else(|| panic!("{}: ragged matrix", self.at(key))))
    }
}

/// Runs `f` on every case of every repository reference file, file by file in name order.
///
/// # Panics
/// As [`reference_data`].
pub fn for_each_case(mut f: impl FnMut(&Case<'_>)) {
    for r in reference_data() {
        for case in r.cases() {
            f(&case);
        }
    }
}

/// A quantity's values row by row, with its shape: vectors are n × 1, scalars 1 × 1. What a
/// reference value and a computed one are compared as.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    /// Values, row by row.
    pub values: Vec<f64>,
    /// (rows, columns).
    pub shape: (usize, usize),
}

impl Values {
    /// A scalar, 1 × 1.
    #[must_use]
    pub fn scalar(x: f64) -> Self {
        Self { values: vec![x], shape: (1, 1) }
    }

    /// A vector, n × 1.
    #[must_use]
    pub fn vector(v: &[f64]) -> Self {
        Self { values: v.to_vec(), shape: (v.len(), 1) }
    }

    /// A matrix, row by row.
    #[must_use]
    pub fn matrix(m: MatRef<'_>) -> Self {
        Self { values: crate::rows(m), shape: (m.nrows(), m.ncols()) }
    }
}

/// A reference value flattened row by row, with its shape; `None` for a ragged matrix.
#[must_use]
pub fn flatten(v: &RefValue) -> Option<Values> {
    match v {
        RefValue::Scalar(s) => Some(Values::scalar(*s)),
        RefValue::Vector(x) => Some(Values::vector(x)),
        RefValue::Matrix(rows) => {
            let cols = rows.first().map_or(0, Vec::len);
            if rows.iter().any(|r| r.len() != cols) {
                return None;
            }
            Some(Values { values: rows.concat(), shape: (rows.len(), cols) })
        }
    }
}

/// The derivative quantities of `tests/data/reference/derivatives/` (its `README.md`): of
/// the full model (rotors and friction) and, with `_rigid`, of the links alone. Each is an
/// n × n matrix, row i = output i, column j = input j.
pub const DERIVATIVE_QUANTITIES: &[&str] = &[
    "dtau_dq",
    "dtau_dqd",
    "dqdd_dq",
    "dqdd_dqd",
    "dqdd_dtau",
    "dtau_dq_rigid",
    "dtau_dqd_rigid",
    "dqdd_dq_rigid",
    "dqdd_dqd_rigid",
    "dqdd_dtau_rigid",
];

/// Files in the repository's derivative reference data (`*.derivatives.json`).
pub const DERIVATIVE_FILE_COUNT: usize = 8;

/// Relative tolerance of a derivative reference quantity.
pub const DERIVATIVE_TOLERANCE: f64 = 1e-10;

/// Relative tolerance of the position and velocity derivatives of Siciliano's full rotor
/// model: the reference comes from Pinocchio's augmented model and is noisier (up to 8.6e-10
/// of the matrix's largest entry, where ours agree with exact differences of our own `rnea`
/// to ~1e-13; `crates/rnea-dynamics/tests/derivatives.rs`).
pub const DERIVATIVE_TOLERANCE_FULL_ROTOR: f64 = 1e-9;

/// The tolerance of the derivative quantity `key` for `robot`:
/// [`DERIVATIVE_TOLERANCE_FULL_ROTOR`] for the full-model position and velocity derivatives
/// of a robot with Siciliano's full rotor model, [`DERIVATIVE_TOLERANCE`] otherwise (links
/// alone, and ∂q̈/∂τ = M⁻¹, which Pinocchio computes from the model's mass matrix directly).
#[must_use]
pub fn derivative_tolerance(robot: &Robot, key: &str) -> f64 {
    let augmented = !key.ends_with("_rigid") && !key.starts_with("dqdd_dtau");
    if augmented && robot.rotor_model() == dh_model::RotorModel::Full {
        DERIVATIVE_TOLERANCE_FULL_ROTOR
    } else {
        DERIVATIVE_TOLERANCE
    }
}

/// The repository's derivative reference data directory, `tests/data/reference/derivatives`.
#[must_use]
pub fn derivatives_dir() -> PathBuf {
    reference_dir().join("derivatives")
}

/// The `*.derivatives.json` files of `dir`, sorted by name.
///
/// # Errors
/// The I/O error if `dir` cannot be listed.
pub fn derivative_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    Ok(json_files(dir)?.into_iter().filter(|p| p.to_string_lossy().ends_with(".derivatives.json")).collect())
}

/// A derivative file as stored: the robot file it belongs to and one map of matrices per case.
#[derive(serde::Deserialize)]
struct DerivativeFile {
    robot_file: String,
    cases: Vec<std::collections::BTreeMap<String, RefValue>>,
}

/// Loads a derivative file (`NAME.derivatives.json`) with the reference file it names
/// (`robot_file`, in the parent folder): a [`Reference`] named after the file's stem
/// (`puma560_rotor.derivatives`) whose cases have the inputs of the reference file's cases
/// (q, q̇, q̈, tau_in, same order) and the derivative matrices as their values.
///
/// # Errors
/// A message naming the file: unreadable, not the derivative format, a robot file that does
/// not load, or a case count that differs from the robot file's.
pub fn load_derivatives(path: &Path) -> Result<Reference, String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(&e))?;
    let d: DerivativeFile = serde_json::from_str(&text).map_err(|e| at(&e))?;
    let robot_path = path.parent().and_then(Path::parent).unwrap_or(Path::new(".")).join(&d.robot_file);
    let mut file = load_reference(&robot_path).map_err(|e| at(&format!("robot file {}: {e}", robot_path.display())))?;
    if file.cases.len() != d.cases.len() {
        return Err(at(&format!("{} cases, {} in {}", d.cases.len(), file.cases.len(), d.robot_file)));
    }
    for (case, values) in file.cases.iter_mut().zip(d.cases) {
        case.values = values;
    }
    Ok(Reference { name: file_label(path), file })
}

/// Every repository derivative file, loaded ([`load_derivatives`]), sorted by name.
///
/// # Panics
/// If the directory cannot be listed, does not hold [`DERIVATIVE_FILE_COUNT`] files, or a
/// file does not load (naming it).
#[must_use]
pub fn derivative_data() -> Vec<Reference> {
    let dir = derivatives_dir();
    let files = derivative_files(&dir).unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()));
    assert_eq!(files.len(), DERIVATIVE_FILE_COUNT, "derivative files in {}: {files:?}", dir.display());
    files.iter().map(|p| load_derivatives(p).unwrap_or_else(|e| panic!("{e}"))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flatten_is_row_major_and_rejects_ragged_matrices() {
        let m = RefValue::Matrix(vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
        assert_eq!(flatten(&m).unwrap(), Values { values: vec![1.0, 2.0, 3.0, 4.0], shape: (2, 2) });
        assert!(flatten(&RefValue::Matrix(vec![vec![1.0], vec![]])).is_none());
        assert_eq!(flatten(&RefValue::Vector(vec![1.0, 2.0])).unwrap().shape, (2, 1));
        assert_eq!(flatten(&RefValue::Scalar(3.0)).unwrap(), Values::scalar(3.0));
    }

    #[test]
    fn every_case_of_every_file_is_visited_and_named() {
        let mut visited = 0;
        for_each_case(|case| {
            assert_eq!(case.data.q.len(), case.robot.dof());
            if visited == 0 {
                assert_eq!(case.at("tau"), "panda case 0 tau");
            }
            visited += 1;
        });
        assert_eq!(visited, REFERENCE_FILE_COUNT * CASES_PER_FILE);
    }

    #[test]
    fn derivative_files_carry_the_inputs_of_their_robot_files() {
        let data = derivative_data();
        let base = reference_data();
        for d in &data {
            let stem = d.name.strip_suffix(".derivatives").unwrap();
            let b = base.iter().find(|b| b.name == stem).unwrap();
            assert_eq!(d.file.cases.len(), CASES_PER_FILE, "{}", d.name);
            for (c, bc) in d.file.cases.iter().zip(&b.file.cases) {
                assert_eq!((&c.q, &c.qd, &c.qdd, &c.tau_in), (&bc.q, &bc.qd, &bc.qdd, &bc.tau_in));
                assert!(c.values.keys().all(|k| DERIVATIVE_QUANTITIES.contains(&k.as_str())), "{}", d.name);
                assert_eq!(flatten(&c.values["dtau_dq_rigid"]).unwrap().shape, (b.robot().dof(), b.robot().dof()));
            }
        }
        let full = data.iter().find(|d| d.name == "pendulum3_rotor.derivatives").unwrap();
        assert_eq!(derivative_tolerance(full.robot(), "dtau_dq"), DERIVATIVE_TOLERANCE_FULL_ROTOR);
        assert_eq!(derivative_tolerance(full.robot(), "dqdd_dtau"), DERIVATIVE_TOLERANCE);
        assert_eq!(derivative_tolerance(full.robot(), "dtau_dq_rigid"), DERIVATIVE_TOLERANCE);
    }

    #[test]
    fn a_derivative_file_whose_case_count_differs_is_refused() {
        let dir = std::env::temp_dir().join(format!("test-kit-deriv-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("derivatives")).unwrap();
        std::fs::copy(reference_dir().join("planar3.json"), dir.join("planar3.json")).unwrap();
        let path = dir.join("derivatives/planar3.derivatives.json");
        std::fs::write(&path, r#"{"robot_file": "planar3.json", "cases": [{}]}"#).unwrap();
        let e = load_derivatives(&path).unwrap_err();
        assert!(e.contains("1 cases, 20 in planar3.json"), "{e}");
        std::fs::write(&path, r#"{"robot_file": "nope.json", "cases": []}"#).unwrap();
        assert!(load_derivatives(&path).unwrap_err().contains("nope.json"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
