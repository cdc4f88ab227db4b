use crate::{DenseBackend, LinalgError, MatRef};

/// Dense backend written as plain loops over flat column-major buffers.
///
/// Faster than a general blocked library for the small systems of robot arms (n up to a few
/// dozen): no dispatch, no scratch bookkeeping, loops the compiler can unroll and vectorise.
#[derive(Debug, Clone)]
pub struct NativeBackend {
    cap_n: usize,
    /// Cholesky factor L (k × k, column-major, lower triangle meaningful).
    l: Vec<f64>,
    /// 1 / L[c][c] of the factor in `l`.
    inv_diag: Vec<f64>,
    /// Size of the factor in `l`; `None` before the first successful factorisation.
    k: Option<usize>,
}

/// In-place Cholesky of the k × k column-major matrix `buf` (lower triangle read and written,
/// [`crate::cholesky_update`]); `inv_diag[c]` receives 1 / L[c][c] so that solves multiply
/// instead of divide.
fn factor_in_place(buf: &mut [f64], inv_diag: &mut [f64], k: usize) -> Result<(), LinalgError> {
    for c in 0..k {
        let pivot = crate::cholesky_update::<f64>((), buf, k, c, 0, 1);
        if !(pivot.is_finite() && pivot > 0.0) {
            return Err(LinalgError::NotPositiveDefinite { index: c, pivot });
        }
        inv_diag[c] = crate::cholesky_scale::<f64>((), buf, k, c, 0, 1, pivot);
    }
    Ok(())
}

/// Copies the lower triangle of `a` (k × k) into the column-major buffer `buf`.
fn copy_lower(a: MatRef<'_>, buf: &mut [f64], k: usize) {
    for c in 0..k {
        let dst = &mut buf[c * k + c..(c + 1) * k];
        match a.col(c).try_as_col_major() {
            Some(col) => dst.copy_from_slice(&col.as_slice()[c..k]),
            None => {
                for (r, d) in (c..k).zip(dst.iter_mut()) {
                    *d = a[(r, c)];
                }
            }
        }
    }
}

/// The order k of the factor `factored` (`None`: nothing factored yet) that the right-hand
/// side `b` must match.
pub(crate) fn check_rhs(factored: Option<usize>, b: &[f64]) -> Result<usize, LinalgError> {
    let k = factored.ok_or(LinalgError::NotFactored)?;
    if b.len() == k {
        Ok(k)
    } else {
        Err(LinalgError::DimensionMismatch { what: "right-hand side", expected: k, got: b.len() })
    }
}

/// The order k of the square matrix `a` (k × k, k ≤ `cap`) a backend of capacity `cap`
/// factors.
pub(crate) fn check_square(a: MatRef<'_>, cap: usize) -> Result<usize, LinalgError> {
    let k = a.nrows();
    if a.ncols() != k {
        return Err(LinalgError::DimensionMismatch { what: "square matrix columns", expected: k, got: a.ncols() });
    }
    if k > cap {
        return Err(LinalgError::CapacityExceeded { what: "matrix size", needed: k, capacity: cap });
    }
    Ok(k)
}

impl DenseBackend for NativeBackend {
    fn with_capacity(n: usize) -> Self {
        Self { cap_n: n, l: vec![0.0; n * n], inv_diag: vec![0.0; n], k: None }
    }

    fn cholesky(&mut self, a: MatRef<'_>) -> Result<(), LinalgError> {
        let k = check_square(a, self.cap_n)?;
        self.k = None;
        copy_lower(a, &mut self.l, k);
        factor_in_place(&mut self.l, &mut self.inv_diag, k)?;
        self.k = Some(k);
        Ok(())
    }

    fn cholesky_solve_in_place(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        let k = crate::native::check_rhs(self.k, b)?;
        crate::cholesky_solve::<f64>((), &self.l, &self.inv_diag, b, k, 0, 1);
        Ok(())
    }
}
