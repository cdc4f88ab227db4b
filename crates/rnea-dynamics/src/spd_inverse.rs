//! Inverse of a symmetric positive definite matrix with one solve on the way, by the sweep
//! operator: the first dense O(n³) part of
//! [`forward_dynamics_derivatives`](crate::forward_dynamics_derivatives) (M(q)⁻¹ and q̈).

use pulp::{Simd, WithSimd};

use crate::DynamicsError;

/// The widest SIMD vector of f64 that pulp dispatches to (AVX-512); the padded leading
/// dimension of a [`SpdInverse`] is a multiple of the dispatched width, at most this.
const MAX_LANES: usize = 8;

/// Buffers of [`SpdInverse::sweep`] for n × n matrices, built once.
#[derive(Debug, Clone)]
pub(crate) struct SpdInverse {
    n: usize,
    /// Padded leading dimension of `swept` after the last sweep (a multiple of the SIMD width
    /// it ran at, ≥ n).
    ld: usize,
    /// −M⁻¹ (columns 0..n, symmetric to rounding) and M⁻¹·b (column n), column-major with leading dimension `ld`, the
    /// rows from n to `ld` zero.
    swept: Vec<f64>,
    /// Column k before step k.
    pivot_col: Vec<f64>,
}

impl SpdInverse {
    /// Buffers for n × n matrices.
    pub(crate) fn new(n: usize) -> Self {
        let ld = n.div_ceil(MAX_LANES) * MAX_LANES;
        Self { n, ld: n, swept: vec![0.0; ld * (n + 1)], pivot_col: vec![0.0; ld] }
    }

    /// M⁻¹ of the symmetric positive definite `m` (n × n column-major, both triangles, as the
    /// CRBA writes them) into `inv` (n × n column-major, its lower triangle mirrored: exactly
    /// symmetric), and `rhs ← M⁻¹·rhs` (length n).
    ///
    /// The sweep operator (Goodnight 1979, *The American Statistician* 33(3)) on the bordered
    /// matrix `[M rhs]`: step k replaces column j ≠ k by `a_j − a_k·(a_kj / a_kk)` with entry k
    /// `a_kj / a_kk`, and column k by `a_k / a_kk` with entry k `−1 / a_kk`; after the n
    /// steps the matrix is −M⁻¹ and the border M⁻¹·rhs. The pivot a_kk of step k is the k-th
    /// pivot of the Cholesky factorisation (L_kk²), so M is positive definite exactly when
    /// every pivot is positive. n³ multiply-adds, each step n + 1 independent updates of whole
    /// padded columns: no short loops, no dependency chain, fused multiply-adds at the SIMD
    /// width of pulp's run-time dispatch (AVX-512 or AVX2 + FMA on x86-64). −M⁻¹ as swept (symmetric to
    /// rounding) stays in the workspace, padded, for [`matmul`](crate::matmul::matmul).
    ///
    /// # Errors
    /// [`DynamicsError::Linalg`] ([`linalg::LinalgError::NotPositiveDefinite`]) at the first
    /// pivot that is not finite and positive; `inv` and `rhs` are then unspecified.
    pub(crate) fn sweep(&mut self, m: &[f64], inv: &mut [f64], rhs: &mut [f64]) -> Result<(), DynamicsError> {
        pulp::Arch::new().dispatch(Sweep { this: self, m, inv, rhs })
    }

    /// −M⁻¹ of the last [`sweep`](Self::sweep), column-major with the leading dimension it
    /// returns (a multiple of the SIMD width, rows past n zero).
    pub(crate) fn neg_inverse(&self) -> (&[f64], usize) {
        (&self.swept[..self.ld * self.n], self.ld)
    }
}

struct Sweep<'a> {
    this: &'a mut SpdInverse,
    m: &'a [f64],
    inv: &'a mut [f64],
    rhs: &'a mut [f64],
}

impl WithSimd for Sweep<'_> {
    type Output = Result<(), DynamicsError>;

    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) -> Self::Output {
        let Self { this, m, inv, rhs } = self;
        let n = this.n;
        let p = n.div_ceil(S::F64_LANES) * S::F64_LANES;
        this.ld = p;
        let a = &mut this.swept[..p * (n + 1)];
        // [M rhs], padded with zero rows
        for c in 0..n {
            let col = &mut a[c * p..(c + 1) * p];
            col[..n].copy_from_slice(&m[c * n..(c + 1) * n]);
            col[n..].fill(0.0);
        }
        a[n * p..n * p + n].copy_from_slice(&rhs[..n]);
        a[n * p + n..].fill(0.0);
        match p / S::F64_LANES {
            1 => steps::<S, 1>(s, a, p, n)?,
            2 => steps::<S, 2>(s, a, p, n)?,
            3 => steps::<S, 3>(s, a, p, n)?,
            4 => steps::<S, 4>(s, a, p, n)?,
            5 => steps::<S, 5>(s, a, p, n)?,
            6 => steps::<S, 6>(s, a, p, n)?,
            7 => steps::<S, 7>(s, a, p, n)?,
            8 => steps::<S, 8>(s, a, p, n)?,
            _ => steps_long(s, a, &mut this.pivot_col[..p], p, n)?,
        }
        // M⁻¹ from the lower triangle of −M⁻¹, mirrored
        for c in 0..n {
            for r in c..n {
                let v = -a[c * p + r];
                inv[c * n + r] = v;
                inv[r * n + c] = v;
            }
        }
        rhs[..n].copy_from_slice(&a[n * p..n * p + n]);
        Ok(())
    }
}

/// Checks the pivot of step k and returns 1 / pivot.
#[inline(always)]
fn pivot_inverse(a: &[f64], p: usize, k: usize) -> Result<f64, DynamicsError> {
    let pivot = a[k * p + k];
    if !(pivot.is_finite() && pivot > 0.0) {
        return Err(linalg::LinalgError::NotPositiveDefinite { index: k, pivot }.into());
    }
    Ok(1.0 / pivot)
}

/// The n sweep steps on the n + 1 columns of `a` (leading dimension p = NV vectors), two at
/// a time: the two pivot columns held in registers, every other column loaded once per pair,
/// updated by 2·NV fused multiply-adds (its entries k and k + 1 by scalar operations, in the
/// order of two single steps) and stored once.
#[inline(always)]
fn steps<S: Simd, const NV: usize>(s: S, a: &mut [f64], p: usize, n: usize) -> Result<(), DynamicsError> {
    let mut k = 0;
    while k + 1 < n {
        let k1 = k + 1;
        // step k on column k + 1 alone gives the second pivot column
        let d0 = pivot_inverse(a, p, k)?;
        let c0 = load::<S, NV>(s, a, p, k);
        let c0_k1 = a[k * p + k1];
        single::<S, NV>(s, a, p, k1, &c0, d0, k);
        let d1 = pivot_inverse(a, p, k1)?;
        let c1 = load::<S, NV>(s, a, p, k1);
        let c1_k = a[k1 * p + k];
        // column k: the end of step k, then step k + 1
        finish::<S, NV>(s, a, p, k, &c0, d0);
        single::<S, NV>(s, a, p, k, &c1, d1, k1);
        // column k + 1: the end of step k + 1
        finish::<S, NV>(s, a, p, k1, &c1, d1);
        // the other columns: both steps at once
        for j in (0..k).chain(k + 2..=n) {
            let col = &mut a[j * p..(j + 1) * p];
            let f0 = col[k] * d0;
            let g = c0_k1.mul_add(-f0, col[k1]);
            let f1 = g * d1;
            let row_k = c1_k.mul_add(-f1, f0);
            let (nf0, nf1) = (s.splat_f64s(-f0), s.splat_f64s(-f1));
            let cv = &mut S::as_mut_simd_f64s(col).0[..NV];
            for i in 0..NV {
                cv[i] = s.mul_add_f64s(c1[i], nf1, s.mul_add_f64s(c0[i], nf0, cv[i]));
            }
            col[k] = row_k;
            col[k1] = f1;
        }
        k += 2;
    }
    if k < n {
        let d = pivot_inverse(a, p, k)?;
        let c = load::<S, NV>(s, a, p, k);
        for j in (0..=n).filter(|&j| j != k) {
            single::<S, NV>(s, a, p, j, &c, d, k);
        }
        finish::<S, NV>(s, a, p, k, &c, d);
    }
    Ok(())
}

/// Column k of `a` as NV vectors.
#[inline(always)]
fn load<S: Simd, const NV: usize>(s: S, a: &[f64], p: usize, k: usize) -> [S::f64s; NV] {
    let mut c = [s.splat_f64s(0.0); NV];
    c.copy_from_slice(&S::as_simd_f64s(&a[k * p..(k + 1) * p]).0[..NV]);
    c
}

/// Step k (pivot column `c`, 1 / pivot `d`) on column j ≠ k.
#[inline(always)]
fn single<S: Simd, const NV: usize>(s: S, a: &mut [f64], p: usize, j: usize, c: &[S::f64s; NV], d: f64, k: usize) {
    let col = &mut a[j * p..(j + 1) * p];
    let f = col[k] * d;
    let nf = s.splat_f64s(-f);
    let cv = &mut S::as_mut_simd_f64s(col).0[..NV];
    for i in 0..NV {
        cv[i] = s.mul_add_f64s(c[i], nf, cv[i]);
    }
    col[k] = f;
}

/// Step k on its own column: `a_k ← c / a_kk`, entry k `−1 / a_kk`.
#[inline(always)]
fn finish<S: Simd, const NV: usize>(s: S, a: &mut [f64], p: usize, k: usize, c: &[S::f64s; NV], d: f64) {
    let dv = s.splat_f64s(d);
    let col = &mut a[k * p..(k + 1) * p];
    let cv = &mut S::as_mut_simd_f64s(col).0[..NV];
    for i in 0..NV {
        cv[i] = s.mul_f64s(c[i], dv);
    }
    col[k] = -d;
}

/// [`steps`] for columns longer than 8 vectors: the pivot column copied to `ck`.
#[inline(always)]
fn steps_long<S: Simd>(s: S, a: &mut [f64], ck: &mut [f64], p: usize, n: usize) -> Result<(), DynamicsError> {
    for k in 0..n {
        let d = pivot_inverse(a, p, k)?;
        ck.copy_from_slice(&a[k * p..(k + 1) * p]);
        let (ckv, _) = S::as_simd_f64s(ck);
        for j in (0..=n).filter(|&j| j != k) {
            let col = &mut a[j * p..(j + 1) * p];
            let f = col[k] * d;
            let nf = s.splat_f64s(-f);
            let (cv, _) = S::as_mut_simd_f64s(col);
            for (x, &y) in cv.iter_mut().zip(ckv) {
                *x = s.mul_add_f64s(y, nf, *x);
            }
            col[k] = f;
        }
        let col = &mut a[k * p..(k + 1) * p];
        for (x, &y) in col.iter_mut().zip(ck.iter()) {
            *x = y * d;
        }
        col[k] = -d;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use linalg::{DenseBackend, LinalgError, MatRef, NativeBackend, SplitMix64};

    /// A random SPD n × n matrix (column-major) with condition number up to ~1e3.
    fn spd(n: usize, rng: &mut SplitMix64) -> Vec<f64> {
        let g: Vec<f64> = (0..n * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let mut m = vec![0.0; n * n];
        for c in 0..n {
            for r in 0..n {
                m[c * n + r] = (0..n).map(|k| g[k * n + r] * g[k * n + c]).sum::<f64>();
            }
            m[c * n + c] += 0.01 + rng.unit();
        }
        m
    }

    fn run(
        s: impl FnOnce(Sweep<'_>) -> Result<(), DynamicsError>,
        m: &[f64],
        n: usize,
    ) -> (Vec<f64>, Vec<f64>, SpdInverse) {
        let mut inv = vec![f64::NAN; n * n];
        let mut x: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let mut this = SpdInverse::new(n);
        s(Sweep { this: &mut this, m, inv: &mut inv, rhs: &mut x }).expect("SPD");
        (inv, x, this)
    }

    /// Every column length (1 to 8 SIMD vectors, the long path past 32 rows), odd and even
    /// n (the last single step), at the dispatched width and at one lane: M⁻¹·M = I,
    /// exactly symmetric, the border is the Cholesky solve, the padded copy is −M⁻¹.
    #[test]
    fn inverse_and_solve_at_every_size_and_width() {
        let mut rng = SplitMix64::new(13);
        for n in 1..=41 {
            let m = spd(n, &mut rng);
            let arch = run(|op| pulp::Arch::new().dispatch(op), &m, n);
            let one = run(|op| op.with_simd(pulp::Scalar::new()), &m, n);
            for (inv, x, this) in [&arch, &one] {
                for c in 0..n {
                    for r in 0..n {
                        let e: f64 = (0..n).map(|k| inv[k * n + r] * m[c * n + k]).sum();
                        let want = if r == c { 1.0 } else { 0.0 };
                        assert!((e - want).abs() < 1e-11, "n = {n}: (M⁻¹·M)[{r},{c}] = {e}");
                        assert_eq!(inv[c * n + r], inv[r * n + c], "n = {n}: symmetric");
                    }
                }
                let mut b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
                let mut chol = NativeBackend::with_capacity(n);
                chol.cholesky(MatRef::from_column_major_slice(&m, n, n)).unwrap();
                chol.cholesky_solve_in_place(&mut b).unwrap();
                let scale = b.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for i in 0..n {
                    assert!((x[i] - b[i]).abs() < 1e-11 * scale, "n = {n}: x[{i}] {} vs {}", x[i], b[i]);
                }
                let (neg, ld) = this.neg_inverse();
                assert!(ld >= n);
                let big = inv.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for c in 0..n {
                    for r in 0..ld {
                        let (got, want) = (neg[c * ld + r], if r < n { -inv[c * n + r] } else { 0.0 });
                        if r >= n || r >= c {
                            assert_eq!(got, want, "n = {n}: padded −M⁻¹[{r},{c}]");
                        } else {
                            assert!((got - want).abs() < 1e-13 * big, "n = {n}: padded −M⁻¹[{r},{c}]");
                        }
                    }
                }
            }
            // both widths agree to rounding
            for (a, b) in arch.0.iter().zip(&one.0) {
                assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "n = {n}: widths {a} vs {b}");
            }
        }
    }

    /// A matrix that is not positive definite fails at the pivot and with the value the
    /// Cholesky factorisation reports; NaN fails too.
    #[test]
    fn not_positive_definite_is_the_cholesky_pivot() {
        let mut rng = SplitMix64::new(7);
        for n in [3, 6, 11, 20] {
            for bad in [0, n / 2, n - 1] {
                let mut m = spd(n, &mut rng);
                // a pivot of the Schur complement goes negative at `bad`
                m[bad * n + bad] -= 1e3;
                let mut chol = NativeBackend::with_capacity(n);
                let want = chol.cholesky(MatRef::from_column_major_slice(&m, n, n)).unwrap_err();
                let mut this = SpdInverse::new(n);
                let (mut inv, mut x) = (vec![0.0; n * n], vec![0.0; n]);
                let got = this.sweep(&m, &mut inv, &mut x).unwrap_err();
                let (
                    DynamicsError::Linalg(LinalgError::NotPositiveDefinite { index: i, pivot: p }),
                    LinalgError::NotPositiveDefinite { index: wi, pivot: wp },
                ) = (&got, &want)
                else {
                    panic!("n = {n}: {got:?} vs {want:?}");
                };
                assert_eq!(i, wi, "n = {n}, bad = {bad}");
                assert!((p - wp).abs() < 1e-9 * wp.abs(), "n = {n}: pivot {p} vs {wp}");
            }
            let mut m = spd(n, &mut rng);
            m[n + 1] = f64::NAN;
            let mut this = SpdInverse::new(n);
            let (mut inv, mut x) = (vec![0.0; n * n], vec![0.0; n]);
            assert!(this.sweep(&m, &mut inv, &mut x).is_err(), "n = {n}: NaN");
        }
    }
}
