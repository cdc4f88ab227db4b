use thiserror::Error;

/// Errors of the dense linear-algebra operations.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LinalgError {
    /// The matrix handed to a Cholesky factorisation is not (numerically) positive definite:
    /// the pivot of row/column `index` (0-based) was not positive. The message counts rows
    /// from 1, as every user-facing message does (row i is joint i of a mass matrix).
    #[error("matrix is not positive definite (pivot of row {} = {pivot:e})", index + 1)]
    NotPositiveDefinite {
        /// 0-based index of the failing pivot.
        index: usize,
        /// The value of the pivot before the square root.
        pivot: f64,
    },
    /// An argument has the wrong dimension.
    #[error("dimension mismatch for {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Size received.
        got: usize,
    },
    /// The backend was built for smaller problems than the one it was asked to solve.
    #[error("backend capacity exceeded: {what} needs {needed}, capacity {capacity}")]
    CapacityExceeded {
        /// Which dimension.
        what: &'static str,
        /// Required size.
        needed: usize,
        /// Capacity the backend was built with.
        capacity: usize,
    },
    /// A solve was requested before any successful factorisation.
    #[error("no factorisation available: call `cholesky` first")]
    NotFactored,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pivot_rows_count_from_one() {
        let e = LinalgError::NotPositiveDefinite { index: 2, pivot: 0.0 }.to_string();
        assert!(e.contains("row 3") && !e.contains("pivot 2"), "{e}");
    }
}
