//! The relative error of the reference data (`tests/data/reference/README.md`):
//!
//! ```text
//! max|got − want| / (SCALE_FLOOR + max|want|),   SCALE_FLOOR = 1
//! ```
//!
//! taken over a whole quantity (a vector, a matrix, a scalar), `want` the trusted side. The
//! floor keeps the measure finite where the reference is zero or nearly so: for values well
//! below 1 it is the absolute error, for large values the relative one. It is the measure
//! every tolerance of the tests and of `cargo xtask validate` is stated in.
//!
//! A NaN anywhere in the difference, or slices of different lengths, give `f64::INFINITY`:
//! a comparison that cannot be made never passes.

use linalg::MatRef;

/// The floor of the scale in [`max_rel_err`]: the denominator is never below it.
pub const SCALE_FLOOR: f64 = 1.0;

/// `|got − want| / (1 + |want|)`: [`max_rel_err`] of one number.
#[must_use]
pub fn rel_err(got: f64, want: f64) -> f64 {
    max_rel_err(&[got], &[want])
}

/// `max|got − want| / (1 + max|want|)` over two slices of the same length; `f64::INFINITY`
/// if the lengths differ or a difference is NaN.
#[must_use]
pub fn max_rel_err(got: &[f64], want: &[f64]) -> f64 {
    max_abs_diff(got, want) / (SCALE_FLOOR + max_abs(want))
}

/// [`max_rel_err`] of two matrices of the same shape (∞ if the shapes differ).
#[must_use]
pub fn max_rel_err_mat(got: MatRef<'_>, want: MatRef<'_>) -> f64 {
    if got.nrows() != want.nrows() || got.ncols() != want.ncols() {
        return f64::INFINITY;
    }
    max_rel_err(&rows(got), &rows(want))
}

/// `max|got − want| / max|want|` (`max|got − want|` where `want` is all zero): relative to
/// the reference's largest entry, with no floor; `f64::INFINITY` as [`max_abs_diff`].
#[must_use]
pub fn max_err_over_max(got: &[f64], want: &[f64]) -> f64 {
    let (d, s) = (max_abs_diff(got, want), max_abs(want));
    if s == 0.0 { d } else { d / s }
}

/// `max|got − want|`; `f64::INFINITY` if the lengths differ or a difference is NaN.
#[must_use]
pub fn max_abs_diff(got: &[f64], want: &[f64]) -> f64 {
    if got.len() != want.len() {
        return f64::INFINITY;
    }
    got.iter().zip(want).fold(0.0, |m, (a, b)| {
        let d = (a - b).abs();
        if d.is_nan() { f64::INFINITY } else { m.max(d) }
    })
}

/// `max|v|` (0 for an empty slice).
#[must_use]
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// `max|m_ij|` of a matrix (0 for an empty one).
#[must_use]
pub fn max_abs_mat(m: MatRef<'_>) -> f64 {
    max_abs(&rows(m))
}

/// A matrix's entries row by row (the reference data's order: a matrix is a list of rows).
#[must_use]
pub fn rows(m: MatRef<'_>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use linalg::Mat;

    #[test]
    fn the_floor_makes_small_values_absolute_and_large_ones_relative() {
        assert_eq!(rel_err(1e-12, 0.0), 1e-12);
        assert!((max_rel_err(&[100.0 + 1e-6, 0.0], &[100.0, 0.0]) - 1e-6 / 101.0).abs() < 1e-15);
        assert_eq!(max_rel_err(&[1.0, -3.0], &[1.5, -1.0]), 2.0 / (1.0 + 1.5));
    }

    #[test]
    fn nan_and_length_mismatch_never_pass() {
        assert_eq!(max_rel_err(&[f64::NAN, 0.0], &[0.0, 0.0]), f64::INFINITY);
        assert_eq!(max_rel_err(&[0.0, f64::NAN], &[0.0, 0.0]), f64::INFINITY);
        assert_eq!(max_rel_err(&[0.0], &[0.0, 0.0]), f64::INFINITY);
        let a = Mat::zeros(2, 3);
        assert_eq!(max_rel_err_mat(a.as_ref(), a.transpose()), f64::INFINITY);
        // relative to the largest entry, no floor: strict for small values
        assert_eq!(max_err_over_max(&[0.011, 0.0], &[0.01, 0.0]), (0.011f64 - 0.01).abs() / 0.01);
        assert_eq!(max_err_over_max(&[1e-12, 0.0], &[0.0, 0.0]), 1e-12);
        assert_eq!(max_err_over_max(&[f64::NAN], &[1.0]), f64::INFINITY);
    }

    #[test]
    fn matrices_compare_row_by_row() {
        let a = Mat::from_fn(2, 3, |i, j| (3 * i + j) as f64);
        assert_eq!(rows(a.as_ref()), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let mut b = a.clone();
        b[(1, 2)] = 5.5;
        assert_eq!(max_rel_err_mat(a.as_ref(), b.as_ref()), 0.5 / 6.5);
        assert_eq!(max_abs_mat(a.as_ref()), 5.0);
    }
}
