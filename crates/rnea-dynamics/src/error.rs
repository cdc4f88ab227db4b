use thiserror::Error;

/// Errors of the dynamics entry points.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A joint vector of the wrong length or with NaN/∞ (the model's check, naming the
    /// argument: `q`, `qd`, `qdd`, `wrench` …).
    #[error(transparent)]
    Input(#[from] dh_model::ModelError),
    /// A dense linear-algebra operation failed.
    #[error(transparent)]
    Linalg(#[from] linalg::LinalgError),
    /// The workspace was built for a robot with another number of joints.
    #[error("workspace built for {workspace} joints, robot has {robot}")]
    WorkspaceMismatch {
        /// Joints the workspace was built for.
        workspace: usize,
        /// Joints of the robot passed in.
        robot: usize,
    },
    /// The algorithm does not cover this robot.
    #[error("{algorithm} does not support {feature}")]
    Unsupported {
        /// Which algorithm.
        algorithm: &'static str,
        /// What about the robot it cannot handle.
        feature: &'static str,
    },
}
