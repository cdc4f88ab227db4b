//! numpy in and out: any array-like becomes one float64 C-contiguous array (without a copy
//! when it already is one), shapes `(n,)` (one state) or `(N, n)` (N states, one per row) are
//! checked, and results go back as arrays whose leading dimension mirrors the input's.

use numpy::{
    BorrowError, PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{type_error, value_error};

/// An input array: float64, C-contiguous, borrowed read-only from Python.
pub(crate) struct Input<'py> {
    /// Argument name, for messages.
    pub name: &'static str,
    array: PyReadonlyArrayDyn<'py, f64>,
}

impl<'py> Input<'py> {
    /// `obj` as float64 C-contiguous: used as it is when it already is such an ndarray,
    /// converted once (`numpy.ascontiguousarray(obj, dtype=float64)`) otherwise. Integer and
    /// float element types are accepted; bool, complex, object and strings are a `TypeError`.
    pub fn new(name: &'static str, obj: &Bound<'py, PyAny>) -> PyResult<Self> {
        let py = obj.py();
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>()
            && a.is_c_contiguous()
        {
            let array = a.try_readonly().map_err(|e| value_error(format!("{name}: {e}")))?;
            return Ok(Self { name, array });
        }
        let np = py.import("numpy")?;
        let asarray = np.getattr("asarray")?;
        let any = asarray.call1((obj,)).map_err(|e| type_error(format!("{name}: not an array of numbers ({e})")))?;
        let untyped = any.cast::<numpy::PyUntypedArray>().map_err(|e| type_error(format!("{name}: {e}")))?;
        let kind = untyped.dtype().kind();
        if !matches!(kind, b'f' | b'i' | b'u') {
            let dtype = untyped.dtype().str().map(|s| s.to_string()).unwrap_or_default();
            return Err(type_error(format!(
                "{name}: dtype {dtype} is not a real number type (float or integer arrays are accepted)"
            )));
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", np.getattr("float64")?)?;
        let converted = np.getattr("ascontiguousarray")?.call((any,), Some(&kwargs))?;
        let a = converted.cast::<PyArrayDyn<f64>>().map_err(|e| type_error(format!("{name}: {e}")))?;
        let array = a.try_readonly().map_err(|e| value_error(format!("{name}: {e}")))?;
        Ok(Self { name, array })
    }

    /// The array's shape.
    pub fn shape(&self) -> &[usize] {
        self.array.shape()
    }

    /// The values, row-major.
    pub fn values(&self) -> &[f64] {
        // C-contiguous by construction
        self.array.as_slice().expect("a C-contiguous array is a slice")
    }
}

/// How many states a call holds: one (`(…)` = the trailing shape) or N (`(N, …)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lead {
    /// One state: outputs have the trailing shape only.
    One,
    /// N states, one per row: outputs have a leading dimension N.
    Many(usize),
}

impl Lead {
    /// The number of rows: 1 or N.
    pub fn rows(self) -> usize {
        match self {
            Lead::One => 1,
            Lead::Many(n) => n,
        }
    }

    /// The shape of a result whose one state has shape `trailing`: `trailing` or `(N, *trailing)`.
    pub fn shape(self, trailing: &[usize]) -> Vec<usize> {
        let mut shape = Vec::with_capacity(trailing.len() + 1);
        if let Lead::Many(n) = self {
            shape.push(n);
        }
        shape.extend_from_slice(trailing);
        shape
    }
}

/// A caller's `out=` array, borrowed for writing: a numpy array of dtype float64, C-contiguous,
/// writeable, of exactly `shape`, sharing no memory with an argument still borrowed (the
/// inputs: rust-numpy's borrow tracking sees overlapping views of one base array). Anything
/// else is a `ValueError`; nothing is converted or allocated.
pub(crate) fn out_array<'py>(obj: &Bound<'py, PyAny>, shape: &[usize]) -> PyResult<PyReadwriteArrayDyn<'py, f64>> {
    let Ok(a) = obj.cast::<PyArrayDyn<f64>>() else {
        let what = match obj.cast::<numpy::PyUntypedArray>() {
            Ok(u) => format!("an array of dtype {}", u.dtype().str().map(|s| s.to_string()).unwrap_or_default()),
            Err(_) => format!("a {}", obj.get_type().name().map(|s| s.to_string()).unwrap_or_default()),
        };
        return Err(value_error(format!("out: expected a numpy array of dtype float64, got {what}")));
    };
    if a.shape() != shape {
        return Err(value_error(format!(
            "out: shape {} does not fit: the result has shape {}",
            fmt_shape(a.shape()),
            fmt_shape(shape)
        )));
    }
    if !a.is_c_contiguous() {
        return Err(value_error(
            "out: the array is not C-contiguous (use numpy.empty(shape) or numpy.ascontiguousarray)",
        ));
    }
    a.try_readwrite().map_err(|e| match e {
        BorrowError::NotWriteable => value_error("out: the array is read-only"),
        BorrowError::AlreadyBorrowed => {
            value_error("out: shares memory with an input argument (write the result to an array of its own)")
        }
        other => value_error(format!("out: {other}")),
    })
}

/// The leading dimension of `input`, whose trailing dimensions must be `trailing`: shape
/// `trailing` is one state, `(N, *trailing)` N states.
pub(crate) fn lead_of(input: &Input<'_>, trailing: &[usize]) -> PyResult<Lead> {
    let shape = input.shape();
    if shape == trailing {
        return Ok(Lead::One);
    }
    if shape.len() == trailing.len() + 1 && &shape[1..] == trailing {
        return Ok(Lead::Many(shape[0]));
    }
    Err(value_error(format!(
        "{}: shape {} does not fit: expected {} (one state) or {} (N states, one per row)",
        input.name,
        fmt_shape(shape),
        fmt_shape(trailing),
        fmt_shape(&[&[usize::MAX][..], trailing].concat()),
    )))
}

/// The common leading dimension of several inputs of `dof` values per state.
pub(crate) fn common_lead(inputs: &[&Input<'_>], dof: usize) -> PyResult<Lead> {
    let mut lead = None;
    for input in inputs {
        let l = lead_of(input, &[dof])?;
        match lead {
            None => lead = Some(l),
            Some(first) if first != l => {
                return Err(value_error(format!(
                    "{} has shape {} but {} has shape {}: every argument must hold the same number of states",
                    inputs[0].name,
                    fmt_shape(inputs[0].shape()),
                    input.name,
                    fmt_shape(input.shape()),
                )));
            }
            Some(_) => {}
        }
    }
    Ok(lead.unwrap_or(Lead::One))
}

/// `(a, b)` as numpy prints shapes; `usize::MAX` is written `N`.
fn fmt_shape(shape: &[usize]) -> String {
    let items: Vec<String> =
        shape.iter().map(|&d| if d == usize::MAX { "N".to_string() } else { d.to_string() }).collect();
    if items.len() == 1 { format!("({},)", items[0]) } else { format!("({})", items.join(", ")) }
}

/// `data` (row-major, `lead.rows()` × prod(trailing) values) as a numpy array of shape
/// `trailing` or `(N, *trailing)`, without a copy.
pub(crate) fn output<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    lead: Lead,
    trailing: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let flat = PyArray1::from_vec(py, data);
    Ok(flat.reshape(lead.shape(trailing))?.into_any())
}

/// `data` as a numpy array of bool of shape `()` (as a Python bool) or `(N,)`.
pub(crate) fn output_bool<'py>(py: Python<'py>, data: Vec<bool>, lead: Lead) -> PyResult<Bound<'py, PyAny>> {
    match lead {
        Lead::One => Ok(pyo3::types::PyBool::new(py, data[0]).to_owned().into_any()),
        Lead::Many(_) => Ok(PyArray1::from_vec(py, data).into_any()),
    }
}

/// `data` as a Python float (one state) or a numpy array of shape `(N,)`.
pub(crate) fn output_scalar<'py>(py: Python<'py>, data: Vec<f64>, lead: Lead) -> PyResult<Bound<'py, PyAny>> {
    match lead {
        Lead::One => Ok(pyo3::types::PyFloat::new(py, data[0]).into_any()),
        Lead::Many(_) => Ok(PyArray1::from_vec(py, data).into_any()),
    }
}
