//! Rust errors as Python exceptions: `ValueError` (and `TypeError` for a wrong element type)
//! with the Rust message for bad input, [`ModelError`] (a `ValueError` subclass) for robot files.

use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};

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
