//! Rust errors as Python exceptions: `ValueError` (and `TypeError` for a wrong element type)
//! with the Rust message for bad input, [`ModelError`] (a `ValueError` subclass) for robot files,
//! `MemoryError` for an allocation the system refuses.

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

/// Why a computation on the threads failed: bad input or a result that is not finite (a
/// `ValueError` with the message), or an allocation the system refused (a `MemoryError`).
#[derive(Debug)]
pub(crate) enum Failure {
    /// A `ValueError`.
    Value(String),
    /// A `MemoryError`.
    Memory(String),
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Value(message)
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> Self {
        match f {
            Failure::Value(m) => value_error(m),
            Failure::Memory(m) => memory_error(m),
        }
    }
}

/// The message of an allocation of `len` values of `T` for `what` that failed.
fn no_memory<T>(len: usize, what: &str) -> String {
    let bytes = len.saturating_mul(std::mem::size_of::<T>());
    format!("cannot allocate {bytes} bytes for {what}")
}

/// An empty vector with room for `len` values of `T`, or [`Failure::Memory`] naming `what`
/// where the system refuses the memory (instead of aborting the process).
pub(crate) fn try_with_capacity<T>(len: usize, what: &str) -> Result<Vec<T>, Failure> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| Failure::Memory(no_memory::<T>(len, what)))?;
    Ok(v)
}

/// `len` copies of `value`, allocated as [`try_with_capacity`] does.
pub(crate) fn try_filled<T: Clone>(len: usize, value: T, what: &str) -> Result<Vec<T>, Failure> {
    let mut v = try_with_capacity(len, what)?;
    v.resize(len, value);
    Ok(v)
}

/// `values` repeated `times` times, allocated as [`try_with_capacity`] does.
pub(crate) fn try_repeat<T: Copy>(values: &[T], times: usize, what: &str) -> Result<Vec<T>, Failure> {
    let len = values.len().checked_mul(times).ok_or_else(|| Failure::Memory(no_memory::<T>(usize::MAX, what)))?;
    let mut v = try_with_capacity(len, what)?;
    for _ in 0..times {
        v.extend_from_slice(values);
    }
    Ok(v)
}
