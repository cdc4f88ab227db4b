use thiserror::Error;

/// Errors of forward dynamics and simulation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A joint vector of the wrong length or with NaN/∞ (the model's check).
    #[error(transparent)]
    Input(#[from] dh_model::ModelError),
    /// An error of the inverse-dynamics layer (rnea-dynamics).
    #[error(transparent)]
    Dynamics(#[from] rnea_dynamics::DynamicsError),
    /// A dense factorisation failed (e.g. a mass matrix that is not positive definite).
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
    /// The chosen algorithm does not support a feature of the robot model.
    #[error("{algorithm} does not support {feature}")]
    Unsupported {
        /// The algorithm (`"aba"`).
        algorithm: &'static str,
        /// The model feature it cannot represent.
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
    /// The simulated state, the acceleration or the actuation torque became NaN or infinite:
    /// the run stopped (typically an explicit integrator diverging with too large a step).
    #[error("simulation diverged at step {step} (t = {time} s): {what}[{index}] = {value}")]
    NonFinite {
        /// Index of the time step that produced it (1-based: step k goes from t_{k−1} to t_k).
        step: usize,
        /// Time at the start of that step (s).
        time: f64,
        /// Which quantity: `"q"`, `"qd"`, `"qdd"`, `"tau"`, or an energy of a recorded
        /// sample or of the state: `"kinetic_energy"`, `"potential_energy"`, `"dissipated"`,
        /// `"actuator_work"` (index 0).
        what: &'static str,
        /// 0-based joint index.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// An option is out of its valid range.
    #[error("invalid option `{option}` = {value}: {reason}")]
    InvalidOption {
        /// Option name as in [`SimOptions`](crate::SimOptions).
        option: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// The adaptive integrator needed a step below its minimum.
    #[error("adaptive step size fell to {h:e} s at t = {time} s (minimum {h_min:e} s)")]
    StepSizeTooSmall {
        /// Time reached (s).
        time: f64,
        /// Step size proposed (s).
        h: f64,
        /// The minimum allowed (s).
        h_min: f64,
    },
    /// Writing a trajectory failed.
    #[error("cannot write trajectory: {0}")]
    Io(String),
}
