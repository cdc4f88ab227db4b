use thiserror::Error;

/// Errors of the kinematics entry points.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A joint vector of the wrong length or with NaN/∞ (the model's check).
    #[error(transparent)]
    Input(#[from] dh_model::ModelError),
    /// The workspace was built for a robot with another number of joints.
    #[error("workspace built for {workspace} joints, robot has {robot}")]
    WorkspaceMismatch {
        /// Joints the workspace was built for.
        workspace: usize,
        /// Joints of the robot passed in.
        robot: usize,
    },
}
