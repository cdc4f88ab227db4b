//! The damped least-squares solve of every iteration, `out = Jᵀ·(J·Jᵀ + λ·I)⁻¹·r`, built from
//! the backend's Cholesky factorisation and solve: J·Jᵀ (m × m, m ≤ 6) is formed here from
//! contiguous Jacobian columns, which for the 6 × 6 systems of robot arms is several times
//! faster than indexing a general matrix view entry by entry.

use linalg::{DenseBackend, Mat, NativeBackend};

/// Buffers of the damped solve.
#[derive(Debug, Clone)]
pub(crate) struct DampedSolve {
    /// J·Jᵀ + λ·I (first m × m block of a 6 × 6 matrix).
    a: Mat,
    /// Right-hand side, then solution, of the m × m system.
    y: [f64; 6],
}

impl DampedSolve {
    pub(crate) fn new() -> Self {
        Self { a: Mat::zeros(6, 6), y: [0.0; 6] }
    }

    /// `out = Jᵀ·(J·Jᵀ + λ·I)⁻¹·r`, with J the first `m` rows of `j` (6 × n), `r` of length m,
    /// `out` of length n and `lambda = λ` (the squared damping factor, ≥ 0). Returns false if
    /// the system could not be factored (λ = 0 with a rank-deficient J, or NaN/∞ entries).
    pub(crate) fn solve(
        &mut self,
        backend: &mut NativeBackend,
        j: &Mat,
        m: usize,
        r: &[f64],
        lambda: f64,
        out: &mut [f64],
    ) -> bool {
        debug_assert!(m <= 6 && r.len() == m && out.len() == j.ncols());
        let mut jjt = [[0.0f64; 6]; 6];
        for p in 0..j.ncols() {
            let col = &j.col_as_slice(p)[..m];
            for c in 0..m {
                let v = col[c];
                for rr in c..m {
                    jjt[c][rr] += col[rr] * v;
                }
            }
        }
        for c in 0..m {
            let dst = self.a.col_as_slice_mut(c);
            dst[c..m].copy_from_slice(&jjt[c][c..m]);
            dst[c] += lambda;
        }
        if backend.cholesky(self.a.as_ref().submatrix(0, 0, m, m)).is_err() {
            return false;
        }
        let y = &mut self.y[..m];
        y.copy_from_slice(r);
        if backend.cholesky_solve_in_place(y).is_err() {
            return false;
        }
        for (p, o) in out.iter_mut().enumerate() {
            let col = &j.col_as_slice(p)[..m];
            *o = col.iter().zip(y.iter()).map(|(a, b)| a * b).sum();
        }
        true
    }
}

/// `out[i] = Σ_k J[i][k]·x[k]` for the first m rows of `j` (6 × n).
#[inline]
pub(crate) fn mul_j(j: &Mat, m: usize, x: &[f64], out: &mut [f64]) {
    out[..m].fill(0.0);
    for (p, &xp) in x.iter().enumerate() {
        let col = &j.col_as_slice(p)[..m];
        for (o, &v) in out[..m].iter_mut().zip(col) {
            *o += v * xp;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_the_damped_normal_equations() {
        let mut rng = linalg::SplitMix64::new(9);
        let mut be = NativeBackend::with_capacity(6);
        let mut d = DampedSolve::new();
        for (m, n) in [(6usize, 6usize), (6, 7), (3, 20), (2, 7), (1, 1)] {
            let mut j = Mat::zeros(6, n);
            for c in 0..n {
                for r in 0..m {
                    j[(r, c)] = rng.uniform(-1.0, 1.0);
                }
            }
            let e: Vec<f64> = (0..m).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let mut b = vec![0.0; n];
            let lambda = 0.09;
            assert!(d.solve(&mut be, &j, m, &e, lambda, &mut b));
            // b = Jᵀ·(J·Jᵀ + λ·I)⁻¹·e  ⇔  (Jᵀ·J + λ·I)·b = Jᵀ·e
            for p in 0..n {
                let mut lhs = lambda * b[p];
                for q in 0..n {
                    let jtj: f64 = (0..m).map(|r| j[(r, p)] * j[(r, q)]).sum();
                    lhs += jtj * b[q];
                }
                let rhs: f64 = (0..m).map(|r| j[(r, p)] * e[r]).sum();
                assert!((lhs - rhs).abs() < 1e-12, "m={m} n={n}: {lhs} vs {rhs}");
            }
            let mut jx = [0.0; 6];
            mul_j(&j, m, &b, &mut jx);
            for i in 0..m {
                let direct: f64 = (0..n).map(|k| j[(i, k)] * b[k]).sum();
                assert!((jx[i] - direct).abs() < 1e-14);
            }
        }
        // singular without damping
        assert!(!d.solve(&mut be, &Mat::zeros(6, 3), 2, &[1.0, 0.0], 0.0, &mut [0.0; 3]));
    }
}
