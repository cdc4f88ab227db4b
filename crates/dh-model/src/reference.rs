//! Reference-data files: a robot file plus test `cases` with quantities computed by
//! established libraries (format: `tests/data/reference/README.md`).
//!
//! Any file in that format loads, also one with quantities this crate has never heard of:
//! every case keeps all its keys, typed by shape only.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::{ModelError, Robot};

/// A value stored in a reference case.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum RefValue {
    /// A number (e.g. `kinetic_energy`).
    Scalar(f64),
    /// A vector (e.g. `tau`).
    Vector(Vec<f64>),
    /// A matrix as rows (e.g. `M`, `T`, `J`).
    Matrix(Vec<Vec<f64>>),
}

/// One case of a reference file: inputs and every quantity it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceCase {
    /// Joint coordinates.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Joint torques fed to forward dynamics.
    pub tau_in: Vec<f64>,
    /// Every other key of the case (`T`, `J`, `tau`, `M` …), by name.
    pub values: BTreeMap<String, RefValue>,
}

impl ReferenceCase {
    /// Case `index` of a file for a robot of `n` joints from its keys: the inputs `q`, `qd`,
    /// `qdd`, `tau_in` taken out, every other key kept in [`values`](Self::values).
    ///
    /// # Errors
    /// [`ModelError::Parse`] (path `cases[index].key`) for an input that is missing, not a
    /// vector, or not of length n.
    pub fn from_values(mut values: BTreeMap<String, RefValue>, index: usize, n: usize) -> Result<Self, ModelError> {
        Ok(Self {
            q: take_vector(&mut values, "q", index, n)?,
            qd: take_vector(&mut values, "qd", index, n)?,
            qdd: take_vector(&mut values, "qdd", index, n)?,
            tau_in: take_vector(&mut values, "tau_in", index, n)?,
            values,
        })
    }

    /// A vector quantity, if present and a vector.
    #[must_use]
    pub fn vector(&self, key: &str) -> Option<&[f64]> {
        match self.values.get(key) {
            Some(RefValue::Vector(v)) => Some(v),
            _ => None,
        }
    }
    /// A matrix quantity (rows), if present and a matrix.
    #[must_use]
    pub fn matrix(&self, key: &str) -> Option<&[Vec<f64>]> {
        match self.values.get(key) {
            Some(RefValue::Matrix(m)) => Some(m),
            _ => None,
        }
    }
    /// A scalar quantity, if present and a number.
    #[must_use]
    pub fn scalar(&self, key: &str) -> Option<f64> {
        match self.values.get(key) {
            Some(RefValue::Scalar(s)) => Some(*s),
            _ => None,
        }
    }
}

/// A loaded reference file.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFile {
    /// The robot the file describes.
    pub robot: Robot,
    /// Its cases.
    pub cases: Vec<ReferenceCase>,
}

#[derive(Deserialize)]
struct CasesOnly {
    #[serde(default)]
    cases: Vec<BTreeMap<String, RefValue>>,
}

fn take_vector(
    case: &mut BTreeMap<String, RefValue>,
    key: &'static str,
    index: usize,
    n: usize,
) -> Result<Vec<f64>, ModelError> {
    let message = match case.remove(key) {
        Some(RefValue::Vector(v)) if v.len() == n => return Ok(v),
        Some(RefValue::Vector(v)) => {
            format!("case {index}: `{key}` has {} entries, expected {n} (the robot's number of joints)", v.len())
        }
        _ => format!("case {index} has no vector `{key}`"),
    };
    Err(ModelError::Parse { format: "JSON", path: format!("cases[{index}].{key}"), line: 0, column: 0, message })
}

/// Parses a reference file's JSON text.
///
/// # Errors
/// Robot-file errors ([`ModelError`]) and cases without the input vectors `q`, `qd`, `qdd`,
/// `tau_in` of the robot's length.
pub fn parse_reference(text: &str) -> Result<ReferenceFile, ModelError> {
    let robot = Robot::from_json_str(text)?;
    let raw: CasesOnly = serde_json::from_str(text).map_err(|e| ModelError::Parse {
        format: "JSON",
        path: "cases".into(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    let n = robot.dof();
    let cases = raw
        .cases
        .into_iter()
        .enumerate()
        .map(|(i, c)| ReferenceCase::from_values(c, i, n))
        .collect::<Result<_, ModelError>>()?;
    Ok(ReferenceFile { robot, cases })
}

/// Loads a reference file.
///
/// # Errors
/// [`ModelError::Io`] and those of [`parse_reference`].
pub fn load_reference(path: impl AsRef<Path>) -> Result<ReferenceFile, ModelError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ModelError::Io { path: path.display().to_string(), message: e.to_string() })?;
    parse_reference(&text)
}
