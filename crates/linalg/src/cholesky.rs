//! The Cholesky factorisation `L·Lᵀ = A` of a symmetric positive definite matrix and the
//! solve with it, written once over the number type ([`Real`]): `f64` for one matrix
//! ([`NativeBackend`](crate::NativeBackend)), a SIMD pack of matrices for many (the `batch`
//! crate's forward dynamics). Entry (r, c) of the k × k matrix is quantity `c·k + r`
//! (column-major) of lane group `g` at `soa_index(c·k + r, g, stride)`; the lower triangle is
//! read and overwritten with L. Left-looking, column by column, each entry's updates in the
//! order of its column index, multiplies and adds not fused.

use crate::{Real, soa_index};

/// Column `c` of the factor: the updates by columns 0..c of L (`x ← x − L[c][p]·L[r][p]` for
/// r ≥ c), then returns the pivot, the updated `A[c][c]`. [`cholesky_scale`] finishes the
/// column where the pivot is positive and finite.
#[inline(always)]
pub fn cholesky_update<T: Real>(s: T::Simd, l: &mut [f64], k: usize, c: usize, g: usize, stride: usize) -> T {
    let off = soa_index::<T>(0, g, stride);
    let (done, rest) = l.split_at_mut(c * k * stride);
    // rows c..k of column c, and of each column p < c: one run of `stride` values an entry
    let col = &mut rest[c * stride..k * stride];
    for p in 0..c {
        let lp = &done[(p * k + c) * stride..(p * k + k) * stride];
        let f = T::load(s, lp, off);
        for (x, y) in col.chunks_exact_mut(stride).zip(lp.chunks_exact(stride)) {
            (T::load(s, x, off) - f * T::load(s, y, off)).store(x, off);
        }
    }
    T::load(s, col, off)
}

/// Finishes column `c` with its `pivot` ([`cholesky_update`]): `L[c][c] = √pivot`, the rest of
/// the column divided by it; returns `1 / L[c][c]`, which the solve multiplies by.
#[inline(always)]
pub fn cholesky_scale<T: Real>(s: T::Simd, l: &mut [f64], k: usize, c: usize, g: usize, stride: usize, pivot: T) -> T {
    let off = soa_index::<T>(0, g, stride);
    let col = &mut l[(c * k + c) * stride..(c * k + k) * stride];
    let d = pivot.sqrt();
    let inv = T::splat(s, 1.0) / d;
    d.store(col, off);
    for x in col[stride..].chunks_exact_mut(stride) {
        (T::load(s, x, off) * inv).store(x, off);
    }
    inv
}

/// Solves `L·Lᵀ·x = b` in place with the factor `l` and its inverse diagonal `inv`
/// ([`cholesky_scale`]); `b` and `inv`: entry i at `soa_index(i, g, stride)`.
#[inline(always)]
pub fn cholesky_solve<T: Real>(s: T::Simd, l: &[f64], inv: &[f64], b: &mut [f64], k: usize, g: usize, stride: usize) {
    let off = soa_index::<T>(0, g, stride);
    let b = &mut b[..k * stride];
    // forward: L·y = b, column by column
    for c in 0..k {
        let (head, below) = b.split_at_mut((c + 1) * stride);
        let y = T::load(s, head, c * stride + off) * T::load(s, inv, c * stride + off);
        y.store(head, c * stride + off);
        let col = &l[(c * k + c + 1) * stride..(c * k + k) * stride];
        for (x, lr) in below.chunks_exact_mut(stride).zip(col.chunks_exact(stride)) {
            (T::load(s, x, off) - T::load(s, lr, off) * y).store(x, off);
        }
    }
    // backward: Lᵀ·x = y, a row of Lᵀ being a column of L
    for c in (0..k).rev() {
        let (head, below) = b.split_at_mut((c + 1) * stride);
        let col = &l[(c * k + c + 1) * stride..(c * k + k) * stride];
        let mut acc = T::load(s, head, c * stride + off);
        for (x, lr) in below.chunks_exact(stride).zip(col.chunks_exact(stride)) {
            acc = acc - T::load(s, lr, off) * T::load(s, x, off);
        }
        (acc * T::load(s, inv, c * stride + off)).store(head, c * stride + off);
    }
}
