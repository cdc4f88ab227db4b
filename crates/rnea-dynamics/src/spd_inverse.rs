//! Inverse of a symmetric positive definite matrix by its Cholesky factor, with one solve
//! on the way: the dense O(n³) part of
//! [`forward_dynamics_derivatives`](crate::forward_dynamics_derivatives) (M(q)⁻¹ and q̈).

use linalg::MatRef;
use pulp::{Simd, WithSimd};

use crate::DynamicsError;

/// M⁻¹ of the symmetric positive definite `m` (n × n) into `inv` (column-major), and the
/// solution of `M·x = b` in place of `rhs` (length n), by M = L·Lᵀ, M⁻¹ = L⁻ᵀ·L⁻¹:
/// the Cholesky factor L (left-looking, into `l`; the same loops as
/// [`linalg::NativeBackend`], so x is that backend's solve), x by forward and back
/// substitution, W = L⁻¹ column by column (forward substitution of e_j in AXPY form, from row
/// j on: W is lower triangular), then the lower triangle of Wᵀ·W as dot products of W's
/// columns (4 independent sums), mirrored. n³/2 multiply-adds without a dependency chain
/// through the O(n³) loops. The loops run inside pulp's run-time dispatch, where they
/// vectorise at the widest width the CPU has (AVX2 on x86-64); plain multiplies and adds (no
/// fused multiply-add), so every width gives the same numbers.
///
/// `l`, `inv`: n² long; `inv_diag` (1 / L_ii): n long.
///
/// # Errors
/// [`DynamicsError::Linalg`] ([`linalg::LinalgError::NotPositiveDefinite`]) at the first
/// pivot that is not finite and positive; `inv` and `rhs` are then unspecified.
pub(crate) fn spd_inverse_solve(
    m: MatRef<'_>,
    l: &mut [f64],
    inv_diag: &mut [f64],
    inv: &mut [f64],
    rhs: &mut [f64],
    n: usize,
) -> Result<(), DynamicsError> {
    // L, lower triangle of the column-major `l`
    for c in 0..n {
        for r in c..n {
            l[c * n + r] = m[(r, c)];
        }
    }
    pulp::Arch::new().dispatch(SpdInverse { l, inv_diag, inv, rhs, n })
}

struct SpdInverse<'a> {
    l: &'a mut [f64],
    inv_diag: &'a mut [f64],
    inv: &'a mut [f64],
    rhs: &'a mut [f64],
    n: usize,
}

impl WithSimd for SpdInverse<'_> {
    type Output = Result<(), DynamicsError>;

    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) -> Self::Output {
        let Self { l, inv_diag, inv, rhs, n } = self;
        let (l, inv_diag, inv, rhs) = (&mut l[..n * n], &mut inv_diag[..n], &mut inv[..n * n], &mut rhs[..n]);
        factor(l, inv_diag, n)?;
        solve(l, inv_diag, rhs, n);
        // W = L⁻¹ into `inv` (lower triangle; column j solves L·w = e_j from row j on)
        for j in 0..n {
            let w = &mut inv[j * n..(j + 1) * n];
            w[..j].fill(0.0);
            w[j] = 1.0;
            w[j + 1..].fill(0.0);
            for c in j..n {
                let y = w[c] * inv_diag[c];
                w[c] = y;
                let col = &l[c * n + c + 1..(c + 1) * n];
                for (wi, &li) in w[c + 1..].iter_mut().zip(col) {
                    *wi -= li * y;
                }
            }
        }
        // L is no longer needed: W moves there, M⁻¹ = Wᵀ·W lands in `inv`
        l.copy_from_slice(inv);
        for j in 0..n {
            for i in j..n {
                // (Wᵀ·W)_ij = Σ_{k ≥ i} W_ki·W_kj (W_ki = 0 for k < i)
                let v = dot4(&l[j * n + i..(j + 1) * n], &l[i * n + i..(i + 1) * n]);
                inv[j * n + i] = v;
                inv[i * n + j] = v;
            }
        }
        Ok(())
    }
}

/// In-place Cholesky factor of the lower triangle of the column-major `l` (n × n),
/// `inv_diag[c] = 1 / L_cc`.
#[inline(always)]
fn factor(l: &mut [f64], inv_diag: &mut [f64], n: usize) -> Result<(), DynamicsError> {
    for c in 0..n {
        let (done, rest) = l.split_at_mut(c * n);
        let col = &mut rest[c..n];
        for p in 0..c {
            let lp = &done[p * n + c..(p + 1) * n];
            let f = lp[0];
            for (x, &y) in col.iter_mut().zip(lp) {
                *x -= f * y;
            }
        }
        let pivot = col[0];
        if !(pivot.is_finite() && pivot > 0.0) {
            return Err(linalg::LinalgError::NotPositiveDefinite { index: c, pivot }.into());
        }
        let d = pivot.sqrt();
        col[0] = d;
        inv_diag[c] = 1.0 / d;
        let inv_d = inv_diag[c];
        for x in &mut col[1..] {
            *x *= inv_d;
        }
    }
    Ok(())
}

/// `b ← (L·Lᵀ)⁻¹·b`: forward substitution (columns of L), then back substitution (rows of Lᵀ
/// = columns of L, as dot products).
#[inline(always)]
fn solve(l: &[f64], inv_diag: &[f64], b: &mut [f64], n: usize) {
    for c in 0..n {
        let y = b[c] * inv_diag[c];
        b[c] = y;
        let col = &l[c * n + c + 1..(c + 1) * n];
        for (bi, &li) in b[c + 1..].iter_mut().zip(col) {
            *bi -= li * y;
        }
    }
    for c in (0..n).rev() {
        let col = &l[c * n + c + 1..(c + 1) * n];
        let mut s = b[c];
        for (&li, &xi) in col.iter().zip(&b[c + 1..]) {
            s -= li * xi;
        }
        b[c] = s * inv_diag[c];
    }
}

/// `a·b` with four independent partial sums (the loop vectorises; no serial chain).
#[inline(always)]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}
