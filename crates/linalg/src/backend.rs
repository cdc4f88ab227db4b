use crate::{FaerBackend, LinalgError, MatRef, NativeBackend};

/// The dense operations the serialink algorithms need, with preallocated storage.
///
/// A backend is built once with the largest sizes it will see ([`with_capacity`]) and then
/// never allocates. It holds the last Cholesky factor it computed, so a factorisation is
/// followed by any number of solves with it.
///
/// [`with_capacity`]: DenseBackend::with_capacity
pub trait DenseBackend: Send + std::fmt::Debug {
    /// Builds a backend for square systems up to `n` × `n`.
    fn with_capacity(n: usize) -> Self
    where
        Self: Sized;

    /// Factors the symmetric positive-definite matrix `a` (k × k, k ≤ capacity; only its lower
    /// triangle is read) as `a = L·Lᵀ` and keeps `L` in the backend's storage.
    ///
    /// # Errors
    /// [`LinalgError::NotPositiveDefinite`] when a pivot is not positive (or not finite),
    /// [`LinalgError::DimensionMismatch`] when `a` is not square,
    /// [`LinalgError::CapacityExceeded`] when it is larger than the capacity.
    fn cholesky(&mut self, a: MatRef<'_>) -> Result<(), LinalgError>;

    /// Solves `L·Lᵀ·x = b` in place with the factor of the last successful [`cholesky`] call.
    ///
    /// # Errors
    /// [`LinalgError::NotFactored`] before any factorisation, [`LinalgError::DimensionMismatch`]
    /// when `b.len()` differs from the factored size.
    ///
    /// [`cholesky`]: DenseBackend::cholesky
    fn cholesky_solve_in_place(&self, b: &mut [f64]) -> Result<(), LinalgError>;
}

/// Size above which [`AutoBackend`] hands Cholesky factorisations to faer's blocked kernels.
pub const AUTO_FAER_THRESHOLD: usize = 48;

/// Backend that uses [`NativeBackend`] for systems up to [`AUTO_FAER_THRESHOLD`] unknowns and
/// [`FaerBackend`] above: the backend for systems of any size (the mass matrices of forward
/// dynamics).
#[derive(Debug)]
pub struct AutoBackend {
    native: NativeBackend,
    faer: Option<FaerBackend>,
    last_was_faer: bool,
}

impl DenseBackend for AutoBackend {
    fn with_capacity(n: usize) -> Self {
        Self {
            native: NativeBackend::with_capacity(n),
            faer: (n > AUTO_FAER_THRESHOLD).then(|| FaerBackend::with_capacity(n)),
            last_was_faer: false,
        }
    }

    fn cholesky(&mut self, a: MatRef<'_>) -> Result<(), LinalgError> {
        match &mut self.faer {
            Some(f) if a.nrows() > AUTO_FAER_THRESHOLD => {
                self.last_was_faer = true;
                f.cholesky(a)
            }
            _ => {
                self.last_was_faer = false;
                self.native.cholesky(a)
            }
        }
    }

    fn cholesky_solve_in_place(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        match &self.faer {
            Some(f) if self.last_was_faer => f.cholesky_solve_in_place(b),
            _ => self.native.cholesky_solve_in_place(b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Mat;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    fn random_spd(n: usize, rng: &mut StdRng) -> Mat {
        let b = Mat::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        let mut a = Mat::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                for k in 0..n {
                    s += b[(i, k)] * b[(j, k)];
                }
                a[(i, j)] = s + if i == j { n as f64 * 0.1 } else { 0.0 };
            }
        }
        a
    }

    fn check_backend<B: DenseBackend>() {
        let mut rng = StdRng::seed_from_u64(42);
        let mut be = B::with_capacity(80);
        for n in [1usize, 2, 3, 6, 7, 20, 49, 80] {
            let a = random_spd(n, &mut rng);
            let x: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let mut b: Vec<f64> = (0..n).map(|i| (0..n).map(|j| a[(i, j)] * x[j]).sum()).collect();
            be.cholesky(a.as_ref()).unwrap();
            be.cholesky_solve_in_place(&mut b).unwrap();
            let err = b.iter().zip(&x).fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
            assert!(err < 1e-9, "n={n}: err {err}");
        }
        // not positive definite
        let mut a = Mat::identity(3, 3);
        a[(1, 1)] = -1.0;
        assert!(matches!(be.cholesky(a.as_ref()), Err(LinalgError::NotPositiveDefinite { index: 1, .. })));
        assert!(matches!(be.cholesky_solve_in_place(&mut [0.0; 3]), Err(LinalgError::NotFactored)));
        a[(1, 1)] = f64::NAN;
        assert!(be.cholesky(a.as_ref()).is_err());
        assert!(matches!(be.cholesky(Mat::zeros(81, 81).as_ref()), Err(LinalgError::CapacityExceeded { .. })));
        assert!(matches!(be.cholesky(Mat::zeros(2, 3).as_ref()), Err(LinalgError::DimensionMismatch { .. })));
        be.cholesky(Mat::identity(2, 2).as_ref()).unwrap();
        assert!(matches!(be.cholesky_solve_in_place(&mut [0.0; 3]), Err(LinalgError::DimensionMismatch { .. })));
    }

    #[test]
    fn native_backend() {
        check_backend::<NativeBackend>();
    }

    #[test]
    fn faer_backend() {
        check_backend::<FaerBackend>();
    }

    #[test]
    fn auto_backend() {
        check_backend::<AutoBackend>();
    }

    #[test]
    fn backends_agree() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut nb = NativeBackend::with_capacity(60);
        let mut fb = FaerBackend::with_capacity(60);
        let a = random_spd(60, &mut rng);
        let mut b1: Vec<f64> = (0..60).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut b2 = b1.clone();
        nb.cholesky(a.as_ref()).unwrap();
        fb.cholesky(a.as_ref()).unwrap();
        nb.cholesky_solve_in_place(&mut b1).unwrap();
        fb.cholesky_solve_in_place(&mut b2).unwrap();
        for (u, v) in b1.iter().zip(&b2) {
            assert!((u - v).abs() < 1e-9 * (1.0 + u.abs()));
        }
    }
}
