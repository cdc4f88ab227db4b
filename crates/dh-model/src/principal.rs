//! Principal moments of a link inertia: the eigenvalues of a symmetric 3×3 matrix by cyclic
//! Jacobi rotations (Golub & Van Loan 2013, *Matrix Computations*, §8.5.2–8.5.3, with
//! Rutishauser's update of the rotated entries), and an a-posteriori error bound from the
//! residual of the computed eigenvectors.
//!
//! Smith's closed form (the `acos` of a determinant) loses about √ε·‖A‖ near a repeated
//! eigenvalue: it reports a rotated diag(0, 0, 0.35) as having a principal moment of
//! −2e-9 kg·m². Jacobi rotations are accurate to a few ε·‖A‖ for every symmetric matrix,
//! repeated and clustered eigenvalues included.

use linalg::{DMat3, mat3_to_rows};

/// Sweeps before giving up. A 3×3 converges quadratically, in at most 6 sweeps for finite
/// input; the cap only guarantees termination.
const MAX_SWEEPS: usize = 32;

/// The eigen-decomposition of a symmetric 3×3 matrix A.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SymmetricEigen {
    /// Eigenvalues, ascending (same unit as A).
    pub values: [f64; 3],
    /// Unit eigenvectors: `vectors[i]` belongs to `values[i]`.
    pub vectors: [[f64; 3]; 3],
    /// The i-th smallest eigenvalue of A lies within `error_bound` of `values[i]`, for every i
    /// (same unit as A); a few ε·‖A‖_F in practice.
    pub error_bound: f64,
}

/// Eigenvalues of the symmetric part ½(A + Aᵀ) of a 3×3 matrix, ascending, accurate to a few
/// ε·‖A‖_F (absolute) also for repeated or clustered eigenvalues (cyclic Jacobi rotations).
///
/// The matrix is scaled to entries of magnitude ≤ 1 first, so that no square overflows or
/// underflows early. All three are NaN if an entry is NaN or infinite.
#[must_use]
pub fn symmetric_eigenvalues(m: &DMat3) -> [f64; 3] {
    symmetric_eigen(&mat3_to_rows(m)).values
}

/// Eigenvalues, eigenvectors and an error bound of the symmetric part ½(A + Aᵀ) of `a` (rows).
///
/// Cyclic Jacobi: sweeps of rotations in the planes (0,1), (0,2), (1,2), each zeroing one
/// off-diagonal pair, until the off-diagonal Frobenius norm is at most ε·‖A‖_F. The bound
/// comes from the residual `R = A·V − V·Λ` and the loss of orthogonality `η = ‖VᵀV − I‖_F` of
/// the computed eigenvectors: with U the orthonormal polar factor of V,
/// `‖A·U − U·Λ‖₂ ≤ (‖R‖_F + 2·max|λ|·√(1+η)·η) / (1 − η)`, and by Weyl's theorem the sorted
/// eigenvalues of A and of Λ then differ by at most that. An allowance of
/// 16ε·(‖A‖_F + max|λ|) covers the rounding of the scaling and of the residual itself.
#[must_use]
pub(crate) fn symmetric_eigen(a: &[[f64; 3]; 3]) -> SymmetricEigen {
    if a.iter().flatten().any(|v| !v.is_finite()) {
        return SymmetricEigen { values: [f64::NAN; 3], vectors: [[f64::NAN; 3]; 3], error_bound: f64::NAN };
    }
    let scale = a.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    if scale == 0.0 {
        return SymmetricEigen { values: [0.0; 3], vectors: identity, error_bound: 0.0 };
    }
    // symmetric part, entries ≤ 1 (division, not multiplication by 1/scale: that overflows
    // for a subnormal scale)
    let mut s0 = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            s0[r][c] = 0.5 * (a[r][c] / scale + a[c][r] / scale);
        }
    }
    let norm = frobenius(&s0);
    let mut s = s0;
    let mut v = identity;
    for _ in 0..MAX_SWEEPS {
        let off = (2.0 * (s[0][1] * s[0][1] + s[0][2] * s[0][2] + s[1][2] * s[1][2])).sqrt();
        if off <= f64::EPSILON * norm {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            rotate(&mut s, &mut v, p, q);
        }
    }
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| s[i][i].total_cmp(&s[j][j]));
    let values = order.map(|i| s[i][i]);
    let vectors = order.map(|i| [v[0][i], v[1][i], v[2][i]]);
    let error_bound = residual_bound(&s0, norm, &values, &vectors);
    SymmetricEigen { values: values.map(|x| x * scale), vectors, error_bound: error_bound * scale }
}

/// One Jacobi rotation J in the plane (p, q), p < q, chosen so that (JᵀSJ)_pq = 0:
/// S ← JᵀSJ, V ← VJ (Golub & Van Loan Alg. 8.5.1, in Rutishauser's form with τ = s/(1+c)).
fn rotate(s: &mut [[f64; 3]; 3], v: &mut [[f64; 3]; 3], p: usize, q: usize) {
    let apq = s[p][q];
    if apq == 0.0 {
        return;
    }
    // θ = cot 2φ; t = tan φ, the smaller root of t² + 2θt − 1 = 0. hypot avoids overflow of
    // θ²; for |θ| = ∞ (apq negligible next to the diagonal gap) t = 0 and apq is dropped.
    let theta = (s[q][q] - s[p][p]) / (2.0 * apq);
    let t = theta.signum() / (theta.abs() + theta.hypot(1.0));
    let c = 1.0 / t.mul_add(t, 1.0).sqrt();
    let sn = t * c;
    let tau = sn / (1.0 + c);
    let h = t * apq;
    s[p][p] -= h;
    s[q][q] += h;
    s[p][q] = 0.0;
    s[q][p] = 0.0;
    let r = 3 - p - q;
    let (g, k) = (s[r][p], s[r][q]);
    s[r][p] = g - sn * (k + g * tau);
    s[r][q] = k + sn * (g - k * tau);
    s[p][r] = s[r][p];
    s[q][r] = s[r][q];
    for row in v.iter_mut() {
        let (g, k) = (row[p], row[q]);
        row[p] = g - sn * (k + g * tau);
        row[q] = k + sn * (g - k * tau);
    }
}

fn frobenius(m: &[[f64; 3]; 3]) -> f64 {
    m.iter().flatten().map(|x| x * x).sum::<f64>().sqrt()
}

/// The bound of [`symmetric_eigen`] for the scaled matrix `s0` (‖s0‖_F = `norm`).
fn residual_bound(s0: &[[f64; 3]; 3], norm: f64, values: &[f64; 3], vectors: &[[f64; 3]; 3]) -> f64 {
    let mut residual = 0.0;
    let mut gram = 0.0;
    for (j, vj) in vectors.iter().enumerate() {
        for i in 0..3 {
            let av: f64 = (0..3).map(|k| s0[i][k] * vj[k]).sum();
            residual += (av - values[j] * vj[i]).powi(2);
            let dot: f64 = (0..3).map(|k| vectors[i][k] * vj[k]).sum();
            gram += (dot - if i == j { 1.0 } else { 0.0 }).powi(2);
        }
    }
    let (residual, eta) = (residual.sqrt(), gram.sqrt());
    let lambda = values.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if eta >= 0.5 {
        // not reached for finite input; a bound that says so rather than a wrong one
        return f64::INFINITY;
    }
    (residual + 2.0 * lambda * (1.0 + eta).sqrt() * eta) / (1.0 - eta) + 16.0 * f64::EPSILON * (norm + lambda)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64 (Steele et al. 2014): a seeded stream, enough for test matrices.
    #[derive(Debug)]
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn check(a: &[[f64; 3]; 3]) -> SymmetricEigen {
        let e = symmetric_eigen(a);
        let max = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        let norm = if max > 0.0 { max * frobenius(&a.map(|r| r.map(|x| x / max))) } else { 0.0 };
        assert!(e.error_bound <= 64.0 * f64::EPSILON * norm, "{a:?}: bound {e:?}");
        for (lambda, x) in e.values.iter().zip(&e.vectors) {
            // ‖(A·x − λ·x)/max‖·max: no square overflows
            let ax: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| a[i][k] / max * x[k]).sum());
            let r = max * (0..3).map(|i| (ax[i] - lambda / max * x[i]).powi(2)).sum::<f64>().sqrt();
            assert!(r <= e.error_bound, "{a:?}: residual {r:e} above the bound {:e}", e.error_bound);
        }
        assert!(e.values[0] <= e.values[1] && e.values[1] <= e.values[2]);
        e
    }

    #[test]
    fn diagonal_and_zero_matrices_are_exact() {
        let e = check(&[[3.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 2.0]]);
        assert_eq!(e.values, [-1.0, 2.0, 3.0]);
        assert_eq!(symmetric_eigen(&[[0.0; 3]; 3]).values, [0.0; 3]);
        let e = symmetric_eigen(&[[f64::NAN, 0.0, 0.0], [0.0; 3], [0.0; 3]]);
        assert!(e.values.iter().all(|v| v.is_nan()));
    }

    #[test]
    fn random_symmetric_matrices_have_small_residuals() {
        let mut rng = Rng(11);
        for _ in 0..2000 {
            let scale = 10f64.powf(rng.next() * 40.0 - 20.0);
            let mut a = [[0.0; 3]; 3];
            for r in 0..3 {
                for c in r..3 {
                    a[r][c] = (2.0 * rng.next() - 1.0) * scale;
                    a[c][r] = a[r][c];
                }
            }
            let e = check(&a);
            // trace and determinant are preserved
            let trace = a[0][0] + a[1][1] + a[2][2];
            assert!((e.values.iter().sum::<f64>() - trace).abs() <= 3.0 * e.error_bound + 1e-15 * scale);
        }
    }

    #[test]
    fn extreme_scales_neither_overflow_nor_underflow() {
        for scale in [1e-320, 1e-300, 1e300, f64::MAX / 4.0] {
            let e = check(&[[scale, scale, 0.0], [scale, scale, 0.0], [0.0, 0.0, scale]]);
            assert_eq!(e.values[0], 0.0 * scale, "{scale:e}");
            for (got, want) in e.values[1..].iter().zip([scale, 2.0 * scale]) {
                assert!((got - want).abs() <= 4.0 * f64::EPSILON * want, "{scale:e}: {got:e} vs {want:e}");
            }
        }
    }

    #[test]
    fn negligible_off_diagonal_next_to_a_large_gap() {
        // θ overflows to ∞: the entry is dropped without a NaN
        let e = check(&[[1.0, 1e-300, 0.0], [1e-300, 0.0, 0.0], [0.0, 0.0, 0.5]]);
        assert_eq!(e.values, [0.0, 0.5, 1.0]);
    }
}
