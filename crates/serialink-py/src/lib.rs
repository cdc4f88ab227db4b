//! Python bindings of serialink: the extension module `serialink._serialink` behind the
//! Python package `serialink` (`crates/serialink-py/python/serialink`), built with maturin
//! as an abi3 wheel for CPython ≥ 3.9.
//!
//! A thin layer: argument conversion (any array-like to float64 C-contiguous, without a copy
//! when it already is), the GIL released around every computation, Rust errors mapped to
//! Python exceptions. Every algorithm lives in the library crates; batches of states run on
//! the batch kernels.
//!
//! ```python
//! import numpy as np
//! import serialink as sl
//!
//! robot = sl.Robot.load("puma560")
//! q = np.zeros((1000, robot.dof))
//! tau = robot.rnea(q, q, q)        # (1000, 6): gravity torques at rest
//! ```
//!
//! Tests are Python tests (`crates/serialink-py/tests`, pytest): see the workspace README.
#![warn(missing_docs)]

mod arrays;
mod derivatives;
mod dispatch;
mod error;
mod ik;
mod robot;
mod simulate;
mod threads;
mod timing;

use pyo3::prelude::*;

/// The names `Robot.load` accepts without a file: the fixed robots and the families
/// (`planar<N>`, `pendulum1`, `pendulum3`).
#[pyfunction]
fn builtin_names() -> Vec<&'static str> {
    dh_model::builtin_names().to_vec()
}

/// The extension module.
#[pymodule]
fn _serialink(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<robot::PyRobot>()?;
    m.add_class::<ik::IkResult>()?;
    m.add("ModelError", m.py().get_type::<error::ModelError>())?;
    m.add_function(wrap_pyfunction!(builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(threads::set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(threads::num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(timing::_time_batch_rnea, m)?)?;
    m.add_function(wrap_pyfunction!(threads::_pool_entries, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
