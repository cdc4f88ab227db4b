use rnea_dynamics::DynamicsError;
use thiserror::Error;

/// Errors of forward dynamics and simulation. Each failure has one variant: bad input is
/// always [`SimError::Input`], never nested in another variant.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A joint vector of the wrong length or with NaN/∞, an actuation made for another number
    /// of joints, or a workspace built for another robot size.
    #[error(transparent)]
    Input(#[from] linalg::InputError),
    /// A failure of the rigid-body algorithms (rnea-dynamics) on valid input: the chosen
    /// method does not support a feature of the model ([`DynamicsError::Unsupported`]), or a
    /// joint has no inertia in the articulated-body recursion ([`DynamicsError::Singular`]).
    /// Never an input error: converting a [`DynamicsError`] turns those into
    /// [`SimError::Input`].
    #[error(transparent)]
    Dynamics(DynamicsError),
    /// A dense factorisation failed (a mass matrix that is not positive definite).
    #[error(transparent)]
    Linalg(#[from] linalg::LinalgError),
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

impl From<DynamicsError> for SimError {
    /// Flattens a dynamics error: its input errors become [`SimError::Input`], its
    /// factorisation errors [`SimError::Linalg`], the rest [`SimError::Dynamics`].
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::Input(e) => SimError::Input(e),
            DynamicsError::Linalg(e) => SimError::Linalg(e),
            e => SimError::Dynamics(e),
        }
    }
}
