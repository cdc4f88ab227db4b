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

/// In-place Cholesky of the k × k column-major matrix `buf` (lower triangle read and written);
/// `inv_diag[c]` receives 1 / L[c][c] so that solves multiply instead of divide.
fn factor_in_place(buf: &mut [f64], inv_diag: &mut [f64], k: usize) -> Result<(), LinalgError> {
    let buf = &mut buf[..k * k];
    let inv_diag = &mut inv_diag[..k];
    for c in 0..k {
        let (done, rest) = buf.split_at_mut(c * k);
        let col = &mut rest[c..k];
        // col[c..] -= sum_{p < c} L[c][p] * L[c..][p]  (left-looking, column by column)
        for p in 0..c {
            let lp = &done[p * k + c..(p + 1) * k];
            let f = lp[0];
            for (x, &y) in col.iter_mut().zip(lp) {
                *x -= f * y;
            }
        }
        let pivot = col[0];
        let positive = pivot.is_finite() && pivot > 0.0;
        if !positive {
            return Err(LinalgError::NotPositiveDefinite { index: c, pivot });
        }
        let d = pivot.sqrt();
        let inv = 1.0 / d;
        col[0] = d;
        inv_diag[c] = inv;
        for x in &mut col[1..] {
            *x *= inv;
        }
    }
    Ok(())
}

/// Solves L·Lᵀ·x = b in place with the k × k column-major factor `l` and its inverse diagonal.
fn solve_in_place(l: &[f64], inv_diag: &[f64], k: usize, b: &mut [f64]) {
    let l = &l[..k * k];
    let b = &mut b[..k];
    let inv_diag = &inv_diag[..k];
    // forward: L y = b (column-oriented)
    for c in 0..k {
        let y = b[c] * inv_diag[c];
        b[c] = y;
        let col = &l[c * k + c + 1..(c + 1) * k];
        for (bi, &li) in b[c + 1..].iter_mut().zip(col) {
            *bi -= li * y;
        }
    }
    // backward: Lᵀ x = y (row of Lᵀ = column of L)
    for c in (0..k).rev() {
        let col = &l[c * k + c + 1..(c + 1) * k];
        let mut s = b[c];
        for (&bi, &li) in b[c + 1..].iter().zip(col) {
            s -= li * bi;
        }
        b[c] = s * inv_diag[c];
    }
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

fn check_square(a: MatRef<'_>, cap: usize) -> Result<usize, LinalgError> {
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
        let k = self.k.ok_or(LinalgError::NotFactored)?;
        if b.len() != k {
            return Err(LinalgError::DimensionMismatch { what: "right-hand side", expected: k, got: b.len() });
        }
        solve_in_place(&self.l, &self.inv_diag, k, b);
        Ok(())
    }
}
