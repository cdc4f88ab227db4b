//! What a solve returns: status, error norms, the solution and the optional trajectory.

use crate::TaskError;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum IkStatus {
    /// The tolerance was met.
    Converged {
        /// Iterations over all attempts (each one damped solve and one FK evaluation).
        iterations: usize,
    },
    /// The last attempt ran out of iterations without meeting the tolerance (an unreachable
    /// target, or too few iterations); the solution is the best iterate found.
    IterationLimit {
        /// ‖e‖ of the best iterate over all attempts (m and rad mixed).
        error: f64,
    },
    /// The last attempt stopped making progress (a local minimum, an unreachable target or a
    /// joint limit in the way) and no restart was left; the solution is the best iterate found.
    Stalled {
        /// ‖e‖ of the best iterate over all attempts.
        error: f64,
    },
    /// An iterate or its error became NaN/∞ (only with extreme gains or inputs); the solution
    /// is the best finite iterate found.
    NonFinite {
        /// Iterations before it happened, over all attempts.
        iterations: usize,
    },
}

impl IkStatus {
    /// Whether the tolerance was met.
    #[must_use]
    pub fn is_converged(&self) -> bool {
        matches!(self, Self::Converged { .. })
    }
}

/// Summary of a solve, without the solution vector (see [`IkSolver::solve_in_place`](crate::IkSolver::solve_in_place)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOutcome {
    /// How the solve ended.
    pub status: IkStatus,
    /// Task error of the returned configuration.
    pub error: TaskError,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Random restarts used (0 = solved, or given up, from the start configuration).
    pub restarts: usize,
}

impl IkOutcome {
    /// Whether the tolerance was met.
    #[must_use]
    pub fn converged(&self) -> bool {
        self.status.is_converged()
    }
}

/// Result of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct IkResult {
    /// The solution: the converged configuration, or the best iterate (rad or m, length n).
    pub q: Vec<f64>,
    /// How the solve ended.
    pub status: IkStatus,
    /// Task error at `q`.
    pub error: TaskError,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Random restarts used.
    pub restarts: usize,
    /// Every iterate when [`IkOptions::record_trajectory`](crate::IkOptions::record_trajectory)
    /// is set, else `None`.
    pub trajectory: Option<Trajectory>,
}

impl IkResult {
    /// Whether the tolerance was met.
    #[must_use]
    pub fn converged(&self) -> bool {
        self.status.is_converged()
    }
}

/// The iterates of a solve, one row (a configuration of length n) per iteration, the start
/// first, as the seed's `q_new`: ready to animate. A random restart appears as a jump to the
/// new start configuration; rejected Levenberg–Marquardt steps are not recorded.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    dof: usize,
    data: Vec<f64>,
}

impl Trajectory {
    pub(crate) fn from_rows(dof: usize, data: Vec<f64>) -> Self {
        debug_assert!(dof > 0 && data.len().is_multiple_of(dof));
        Self { dof, data }
    }

    /// Number of rows (configurations).
    #[must_use]
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.dof).unwrap_or(0)
    }

    /// Whether there are no rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Joints per row.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Row `i`, or `None` past the end.
    #[must_use]
    pub fn row(&self, i: usize) -> Option<&[f64]> {
        self.data.get(i * self.dof..(i + 1) * self.dof)
    }

    /// The rows in order.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = &[f64]> {
        self.data.chunks_exact(self.dof.max(1))
    }

    /// The last row.
    #[must_use]
    pub fn last(&self) -> Option<&[f64]> {
        self.len().checked_sub(1).and_then(|i| self.row(i))
    }

    /// All rows as one row-major slice (len() × dof()).
    #[must_use]
    pub fn as_flat(&self) -> &[f64] {
        &self.data
    }

    /// The rows as vectors (for serialisation).
    #[must_use]
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        self.rows().map(<[f64]>::to_vec).collect()
    }
}
