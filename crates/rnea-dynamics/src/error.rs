use thiserror::Error;

/// Errors of the dynamics entry points.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A joint vector of the wrong length or with NaN/∞ (naming the argument: `q`, `qd`,
    /// `qdd`, `tau`, `wrench` …), or a workspace built for another robot size.
    #[error(transparent)]
    Input(#[from] linalg::InputError),
    /// A dense factorisation failed (the mass matrix of a derivative computation is not
    /// positive definite, e.g. a link chain without inertia).
    #[error(transparent)]
    Linalg(#[from] linalg::LinalgError),
    /// The algorithm does not cover this robot.
    #[error("{algorithm} does not support {feature}")]
    Unsupported {
        /// Which algorithm (`"aba"`).
        algorithm: &'static str,
        /// What about the robot it cannot handle.
        feature: &'static str,
    },
    /// A joint has no inertia in the articulated-body recursion (D_i ≤ 0 or not finite).
    #[error("joint {} has no effective inertia (D = {pivot:e})", joint + 1)]
    Singular {
        /// 0-based joint index.
        joint: usize,
        /// The articulated inertia D_i found.
        pivot: f64,
    },
}
