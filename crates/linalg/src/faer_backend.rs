use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Conj, Par};

use crate::{DenseBackend, LinalgError, Mat, MatRef};

/// Dense backend on faer's in-place kernels, with its scratch memory sized once.
///
/// faer's blocked left-looking Cholesky wins over [`NativeBackend`](crate::NativeBackend)
/// for large systems (long chains: a 100-link arm).
pub struct FaerBackend {
    cap_n: usize,
    cap_m: usize,
    l: Mat,
    k: Option<usize>,
    a_dls: Mat,
    y_dls: Mat,
    scratch: MemBuffer,
}

impl std::fmt::Debug for FaerBackend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FaerBackend")
            .field("cap_n", &self.cap_n)
            .field("cap_m", &self.cap_m)
            .field("k", &self.k)
            .finish()
    }
}

impl FaerBackend {
    fn factor(l: &mut Mat, a: MatRef<'_>, k: usize, scratch: &mut MemBuffer) -> Result<(), LinalgError> {
        let mut lk = l.as_mut().submatrix_mut(0, 0, k, k);
        lk.copy_from(a);
        // reject non-finite input up front: faer reports only non-positive pivots
        for c in 0..k {
            for r in c..k {
                let v = lk[(r, c)];
                if !v.is_finite() {
                    return Err(LinalgError::NotPositiveDefinite { index: c, pivot: v });
                }
            }
        }
        let stack = MemStack::new(scratch);
        llt::factor::cholesky_in_place(lk, Default::default(), Par::Seq, stack, Default::default()).map_err(
            |e| match e {
                llt::factor::LltError::NonPositivePivot { index } => {
                    LinalgError::NotPositiveDefinite { index, pivot: f64::NAN }
                }
            },
        )?;
        Ok(())
    }
}

impl DenseBackend for FaerBackend {
    fn with_capacity(n: usize, m: usize) -> Self {
        let req = llt::factor::cholesky_in_place_scratch::<f64>(n.max(m), Par::Seq, Default::default());
        Self {
            cap_n: n,
            cap_m: m,
            l: Mat::zeros(n, n),
            k: None,
            a_dls: Mat::zeros(m, m),
            y_dls: Mat::zeros(m, 1),
            scratch: MemBuffer::new(req),
        }
    }

    fn cholesky(&mut self, a: MatRef<'_>) -> Result<(), LinalgError> {
        let k = a.nrows();
        if a.ncols() != k {
            return Err(LinalgError::DimensionMismatch { what: "square matrix columns", expected: k, got: a.ncols() });
        }
        if k > self.cap_n {
            return Err(LinalgError::CapacityExceeded { what: "matrix size", needed: k, capacity: self.cap_n });
        }
        self.k = None;
        Self::factor(&mut self.l, a, k, &mut self.scratch)?;
        self.k = Some(k);
        Ok(())
    }

    fn cholesky_solve_in_place(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        let k = self.k.ok_or(LinalgError::NotFactored)?;
        if b.len() != k {
            return Err(LinalgError::DimensionMismatch { what: "right-hand side", expected: k, got: b.len() });
        }
        let rhs = faer::MatMut::from_column_major_slice_mut(b, k, 1);
        llt::solve::solve_in_place_with_conj(
            self.l.as_ref().submatrix(0, 0, k, k),
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut []),
        );
        Ok(())
    }

    fn dls_solve(&mut self, j: MatRef<'_>, e: &[f64], damping: f64, out: &mut [f64]) -> Result<(), LinalgError> {
        let (m, n) = (j.nrows(), j.ncols());
        if e.len() != m {
            return Err(LinalgError::DimensionMismatch { what: "task error e", expected: m, got: e.len() });
        }
        if out.len() != n {
            return Err(LinalgError::DimensionMismatch { what: "output", expected: n, got: out.len() });
        }
        if m > self.cap_m {
            return Err(LinalgError::CapacityExceeded { what: "task rows", needed: m, capacity: self.cap_m });
        }
        let mut a = self.a_dls.as_mut().submatrix_mut(0, 0, m, m);
        faer::linalg::matmul::matmul(a.rb_mut(), faer::Accum::Replace, j, j.transpose(), 1.0, Par::Seq);
        for i in 0..m {
            a[(i, i)] += damping * damping;
        }
        let stack = MemStack::new(&mut self.scratch);
        llt::factor::cholesky_in_place(a.rb_mut(), Default::default(), Par::Seq, stack, Default::default()).map_err(
            |e| match e {
                llt::factor::LltError::NonPositivePivot { index } => {
                    LinalgError::NotPositiveDefinite { index, pivot: f64::NAN }
                }
            },
        )?;
        let mut y = self.y_dls.as_mut().submatrix_mut(0, 0, m, 1);
        for i in 0..m {
            y[(i, 0)] = e[i];
        }
        llt::solve::solve_in_place_with_conj(a.rb(), Conj::No, y.rb_mut(), Par::Seq, MemStack::new(&mut []));
        let outm = faer::MatMut::from_column_major_slice_mut(out, n, 1);
        faer::linalg::matmul::matmul(outm, faer::Accum::Replace, j.transpose(), y.rb(), 1.0, Par::Seq);
        Ok(())
    }
}
