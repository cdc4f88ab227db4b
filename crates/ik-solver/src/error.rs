use thiserror::Error;

/// Errors of the inverse-kinematics entry points: bad input, caught before any iteration.
///
/// A target that cannot be reached is not an error: the solve ends with an
/// [`IkStatus`](crate::IkStatus) that says so and carries the best error found.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IkError {
    /// A joint vector (`q0`, `q_des`) has the wrong length or a NaN/∞ entry, or the solver
    /// was built for a robot with another number of joints.
    #[error(transparent)]
    Input(#[from] linalg::InputError),
    /// A component of the target is NaN or infinite.
    #[error("target `{component}` is not finite ({value})")]
    NonFiniteTarget {
        /// Which component (`x`, `y`, `phi`, `position`, `rotation`).
        component: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The target rotation is not a rotation matrix (RᵀR ≠ I or det R ≠ 1).
    #[error("target rotation is not orthonormal (max |RᵀR − I| = {deviation:e}, det = {det})")]
    InvalidRotation {
        /// Largest entry of |RᵀR − I|.
        deviation: f64,
        /// The determinant.
        det: f64,
    },
    /// A task mask that selects no row.
    #[error("task mask selects no row")]
    EmptyMask,
    /// An option outside its valid range.
    #[error("option `{field}` = {value} is invalid: {reason}")]
    InvalidOption {
        /// Field name in [`IkOptions`](crate::IkOptions) or its method parameters.
        field: &'static str,
        /// The value.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
}
