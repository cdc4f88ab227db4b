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
}
