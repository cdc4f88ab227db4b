use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::{Conj, Par};

use crate::{DenseBackend, LinalgError, Mat, MatRef};

/// Dense backend on faer's in-place kernels, with its scratch memory sized once.
///
/// faer's blocked left-looking Cholesky wins over [`NativeBackend`](crate::NativeBackend)
/// for large systems (long chains: a 100-link arm).
pub struct FaerBackend {
    cap_n: usize,
    l: Mat,
    k: Option<usize>,
    scratch: MemBuffer,
}

impl std::fmt::Debug for FaerBackend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FaerBackend").field("cap_n", &self.cap_n).field("k", &self.k).finish()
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
    fn with_capacity(n: usize) -> Self {
        let req = llt::factor::cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default());
        Self { cap_n: n, l: Mat::zeros(n, n), k: None, scratch: MemBuffer::new(req) }
    }

    fn cholesky(&mut self, a: MatRef<'_>) -> Result<(), LinalgError> {
        let k = crate::native::check_square(a, self.cap_n)?;
        self.k = None;
        Self::factor(&mut self.l, a, k, &mut self.scratch)?;
        self.k = Some(k);
        Ok(())
    }

    fn cholesky_solve_in_place(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        let k = crate::native::check_rhs(self.k, b)?;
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
}
