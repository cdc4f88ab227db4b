use thiserror::Error;

/// Errors of the kinematics entry points.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A joint vector of the wrong length or with NaN/∞, or a workspace built for another
    /// robot size.
    #[error(transparent)]
    Input(#[from] linalg::InputError),
}
