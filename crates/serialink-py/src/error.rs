//! Rust errors as Python exceptions, all in this file: `ValueError` (and `TypeError` for a
//! wrong element type) with the Rust message for bad input, [`ModelError`] (a `ValueError`
//! subclass) for robot files, `MemoryError` for an allocation the system refuses. The layer's
//! computations fail with one typed [`Error`], converted here.

use batch::BatchError;
use ik_solver::IkError;
use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};

create_exception!(
    serialink,
    ModelError,
    PyValueError,
    "A robot file, URDF or built-in name that could not be read, parsed or validated (the message names the line and column, or the joint and the field)."
);

/// A `ValueError` with `message`.
pub(crate) fn value_error(message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// A `TypeError` with `message`.
pub(crate) fn type_error(message: impl std::fmt::Display) -> PyErr {
    PyTypeError::new_err(message.to_string())
}

/// A [`ModelError`] with `message`.
pub(crate) fn model_error(message: impl std::fmt::Display) -> PyErr {
    ModelError::new_err(message.to_string())
}

/// A `MemoryError` with `message`.
pub(crate) fn memory_error(message: impl std::fmt::Display) -> PyErr {
    PyMemoryError::new_err(message.to_string())
}

/// Why a computation failed: the one error type of the layer's own computations, turned into
/// a Python exception in one place (`From<Error> for PyErr`): a `MemoryError` for memory the
/// system refused, a `ValueError` with the message for everything else.
#[derive(Debug, thiserror::Error)]
pub(crate) enum Error {
    /// A batch call's error (bad input naming the row, a result that is not finite, an
    /// algorithm that failed on a row); `one_state`: the call had one state, shape (n,), and
    /// the message names no row.
    #[error("{}", without_row(source, *one_state))]
    Batch {
        /// The batch crate's error.
        source: BatchError,
        /// Whether the call had one state.
        one_state: bool,
    },
    /// An IK target whose last row is not that of a homogeneous transform.
    #[error("{}target: the last row of a homogeneous transform must be [0, 0, 0, 1], got {last:?}", at(*row))]
    Target {
        /// The target's row in the call (`None`: one target).
        row: Option<usize>,
        /// Its last row.
        last: [f64; 4],
    },
    /// The IK solver refused its options or a target on the one-state path.
    #[error("{}{source}", at(*row))]
    Ik {
        /// The target's row in the call (`None`: one target, or the options).
        row: Option<usize>,
        /// The solver's error.
        source: IkError,
    },
    /// An allocation the system refused.
    #[error("cannot allocate {bytes} bytes for {what}")]
    Memory {
        /// The bytes asked for.
        bytes: usize,
        /// What they were for.
        what: &'static str,
    },
}

impl Error {
    /// A batch call's error, the message naming no row when the call had one state.
    pub(crate) fn batch(source: BatchError, one_state: bool) -> Self {
        Self::Batch { source, one_state }
    }

    /// The same error about the target of row `row`.
    #[must_use]
    pub(crate) fn at_row(self, row: usize) -> Self {
        match self {
            Self::Target { last, .. } => Self::Target { row: Some(row), last },
            Self::Ik { source, .. } => Self::Ik { row: Some(row), source },
            e => e,
        }
    }
}

/// `row r: ` for a row, nothing for one state.
fn at(row: Option<usize>) -> String {
    row.map(|r| format!("row {r}: ")).unwrap_or_default()
}

/// The message of a batch error, without its `row 0: ` for a call of one state.
fn without_row(e: &BatchError, one_state: bool) -> String {
    let text = e.to_string();
    match text.strip_prefix("row 0: ") {
        Some(rest) if one_state => rest.to_string(),
        _ => text,
    }
}

impl From<Error> for PyErr {
    fn from(e: Error) -> Self {
        match e {
            Error::Memory { .. } => memory_error(e),
            e => value_error(e),
        }
    }
}

/// [`Error::Memory`] for `len` values of `T` for `what`.
fn no_memory<T>(len: usize, what: &'static str) -> Error {
    Error::Memory { bytes: len.saturating_mul(std::mem::size_of::<T>()), what }
}

/// An empty vector with room for `len` values of `T`, or [`Error::Memory`] naming `what`
/// where the system refuses the memory (instead of aborting the process).
pub(crate) fn try_with_capacity<T>(len: usize, what: &'static str) -> Result<Vec<T>, Error> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| no_memory::<T>(len, what))?;
    Ok(v)
}

/// `len` copies of `value`, allocated as [`try_with_capacity`] does.
pub(crate) fn try_filled<T: Clone>(len: usize, value: T, what: &'static str) -> Result<Vec<T>, Error> {
    let mut v = try_with_capacity(len, what)?;
    v.resize(len, value);
    Ok(v)
}

/// `values` repeated `times` times, allocated as [`try_with_capacity`] does.
pub(crate) fn try_repeat<T: Copy>(values: &[T], times: usize, what: &'static str) -> Result<Vec<T>, Error> {
    let len = values.len().checked_mul(times).ok_or_else(|| no_memory::<T>(usize::MAX, what))?;
    let mut v = try_with_capacity(len, what)?;
    for _ in 0..times {
        v.extend_from_slice(values);
    }
    Ok(v)
}
