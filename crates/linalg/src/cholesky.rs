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
    let at = |r: usize, c: usize| soa_index::<T>(c * k + r, g, stride);
    for p in 0..c {
        let f = T::load(s, l, at(c, p));
        for r in c..k {
            (T::load(s, l, at(r, c)) - f * T::load(s, l, at(r, p))).store(l, at(r, c));
        }
    }
    T::load(s, l, at(c, c))
}

/// Finishes column `c` with its `pivot` ([`cholesky_update`]): `L[c][c] = √pivot`, the rest of
/// the column divided by it; returns `1 / L[c][c]`, which the solve multiplies by.
#[inline(always)]
pub fn cholesky_scale<T: Real>(s: T::Simd, l: &mut [f64], k: usize, c: usize, g: usize, stride: usize, pivot: T) -> T {
    let at = |r: usize| soa_index::<T>(c * k + r, g, stride);
    let d = pivot.sqrt();
    let inv = T::splat(s, 1.0) / d;
    d.store(l, at(c));
    for r in c + 1..k {
        (T::load(s, l, at(r)) * inv).store(l, at(r));
    }
    inv
}

/// Solves `L·Lᵀ·x = b` in place with the factor `l` and its inverse diagonal `inv`
/// ([`cholesky_scale`]); `b` and `inv`: entry i at `soa_index(i, g, stride)`.
#[inline(always)]
pub fn cholesky_solve<T: Real>(s: T::Simd, l: &[f64], inv: &[f64], b: &mut [f64], k: usize, g: usize, stride: usize) {
    let at = |r: usize, c: usize| soa_index::<T>(c * k + r, g, stride);
    let v = |i: usize| soa_index::<T>(i, g, stride);
    // forward: L·y = b, column by column
    for c in 0..k {
        let y = T::load(s, b, v(c)) * T::load(s, inv, v(c));
        y.store(b, v(c));
        for r in c + 1..k {
            (T::load(s, b, v(r)) - T::load(s, l, at(r, c)) * y).store(b, v(r));
        }
    }
    // backward: Lᵀ·x = y, a row of Lᵀ being a column of L
    for c in (0..k).rev() {
        let mut acc = T::load(s, b, v(c));
        for r in c + 1..k {
            acc = acc - T::load(s, l, at(r, c)) * T::load(s, b, v(r));
        }
        (acc * T::load(s, inv, v(c))).store(b, v(c));
    }
}
