//! numpy in and out: any array-like becomes one float64 C-contiguous array (without a copy
//! when it already is one), shapes `(n,)` (one state) or `(N, n)` (N states, one per row) are
//! checked, and results go back as arrays whose leading dimension mirrors the input's.

use numpy::{
    BorrowError, PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{Error, try_repeat, type_error, value_error};

/// An input array: float64, C-contiguous, aligned, borrowed read-only from Python; or, once
/// [`broadcast`](Self::broadcast) to more states than it holds, its one state repeated.
pub(crate) struct Input<'py> {
    /// Argument name, for messages.
    pub name: &'static str,
    array: PyReadonlyArrayDyn<'py, f64>,
    /// The state repeated for every row of a call, after [`broadcast`](Self::broadcast).
    repeated: Option<Vec<f64>>,
}

/// `a` borrowed read-only when it can be read as one slice (float64 by type, C-contiguous and
/// aligned), else `None`.
fn readable<'py>(a: &Bound<'py, PyArrayDyn<f64>>) -> Option<PyReadonlyArrayDyn<'py, f64>> {
    if !(a.is_c_contiguous() && a.is_aligned()) {
        return None;
    }
    let array = a.try_readonly().ok()?;
    array.as_slice().is_ok().then_some(array)
}

impl<'py> Input<'py> {
    /// `obj` as float64 C-contiguous aligned: used as it is when it already is such an
    /// ndarray, converted once otherwise (`numpy.asarray(obj, dtype=float64, order="C")`, and a
    /// copy where that leaves it unaligned): lists, scalars (shape ()), integer arrays,
    /// float32, byte-swapped, strided, Fortran-order, read-only and unaligned arrays alike.
    /// Integer and float element types are accepted; bool, complex, object and strings are a
    /// `TypeError`.
    pub fn new(name: &'static str, obj: &Bound<'py, PyAny>) -> PyResult<Self> {
        let py = obj.py();
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>()
            && let Some(array) = readable(a)
        {
            return Ok(Self { name, array, repeated: None });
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
        kwargs.set_item("order", "C")?;
        let mut converted = asarray.call((any,), Some(&kwargs))?;
        for _ in 0..2 {
            let a = converted.cast::<PyArrayDyn<f64>>().map_err(|e| type_error(format!("{name}: {e}")))?;
            if let Some(array) = readable(a) {
                return Ok(Self { name, array, repeated: None });
            }
            // unaligned (or otherwise unreadable as a slice): a copy of its own is neither
            converted = np.getattr("array")?.call((converted.clone(),), Some(&kwargs))?;
        }
        Err(value_error(format!("{name}: the array cannot be read as float64 values")))
    }

    /// The array's shape.
    pub fn shape(&self) -> &[usize] {
        self.array.shape()
    }

    /// The values, row-major.
    pub fn values(&self) -> &[f64] {
        if let Some(r) = &self.repeated {
            return r;
        }
        // float64, C-contiguous and aligned: checked in `readable`
        self.array.as_slice().unwrap_or(&[])
    }

    /// Makes [`values`](Self::values) hold `rows` states of `width` values where the array
    /// holds one (shape (…) or (1, …)) and `rows` is not 1: that state repeated, as numpy
    /// broadcasts it.
    pub fn broadcast(&mut self, rows: usize, width: usize) -> Result<(), Error> {
        let v = self.values();
        if v.len() == width && rows != 1 {
            self.repeated = Some(try_repeat(v, rows, self.name)?);
        }
        Ok(())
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
    if !a.is_aligned() {
        return Err(value_error("out: the array is not aligned (use numpy.empty(shape))"));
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

/// The common leading dimension of several inputs of `dof` values per state, as numpy
/// broadcasts them: N states where one input holds N (the others one state each, shape (n,)
/// or (1, n), or N), one state where every input holds one. Inputs that hold one state of a
/// call of N are [`Input::broadcast`] to N.
pub(crate) fn common_lead(inputs: &mut [Input<'_>], dof: usize) -> PyResult<Lead> {
    let mut lead = Lead::One;
    let mut first_many: Option<usize> = None;
    for (k, input) in inputs.iter().enumerate() {
        let l = lead_of(input, &[dof])?;
        match (lead, l) {
            (_, Lead::One) => {}
            (Lead::One, Lead::Many(_)) | (Lead::Many(1), Lead::Many(_)) => {
                lead = l;
                first_many = Some(k);
            }
            (Lead::Many(a), Lead::Many(b)) if a == b || b == 1 => {}
            (Lead::Many(_), Lead::Many(_)) => {
                let first = &inputs[first_many.unwrap_or(0)];
                return Err(value_error(format!(
                    "{} has shape {} but {} has shape {}: every argument must hold the same number of \
                     states, or one state (shape ({dof},) or (1, {dof})) used for each",
                    first.name,
                    fmt_shape(first.shape()),
                    input.name,
                    fmt_shape(input.shape()),
                )));
            }
        }
    }
    for input in inputs.iter_mut() {
        input.broadcast(lead.rows(), dof)?;
    }
    Ok(lead)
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
