use thiserror::Error;

/// What went wrong in one row's algorithm: the scalar kernel's own error.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AlgorithmError {
    /// A kinematics algorithm failed.
    #[error(transparent)]
    Kinematics(kinematics::KinematicsError),
    /// A rigid-body algorithm failed (a joint without inertia in the ABA, `D_i ≤ 0`; a mass
    /// matrix that is not positive definite in CRBA + Cholesky forward dynamics).
    #[error(transparent)]
    Dynamics(rnea_dynamics::DynamicsError),
}

/// Errors of the batch entry points. Every error about one configuration names its row
/// (0-based, counted from the start of the call or, for [`for_each_chunk`](crate::for_each_chunk),
/// of the stream), e.g. ``row 1234: `q[2]` is not finite (NaN)``.
///
/// When a call returns an error, the content of its output buffers is unspecified (rows
/// before and after the failing one may or may not have been written).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BatchError {
    /// An entry of a row is NaN or infinite (`source` names the argument and the column).
    #[error("row {row}: {source}")]
    Input {
        /// 0-based row (configuration) index.
        row: usize,
        /// The bad entry.
        source: linalg::InputError,
    },
    /// A buffer that does not hold the call's rows: the state buffer whose length sets them
    /// (`q`, `q0`) not a whole number of rows (`rows: None`), or another one (`qd`, `tau`,
    /// `poses`, `jac` …) whose length is not `rows` × `width`.
    #[error("`{what}` has {got} values, {}", expected_rows(*rows, *width))]
    Length {
        /// Which argument (`"q"`, `"qd"`, `"tau"`, `"poses"` …).
        what: &'static str,
        /// Values received.
        got: usize,
        /// Values per row.
        width: usize,
        /// Rows (configurations) of the call; `None` for the buffer that sets them.
        rows: Option<usize>,
    },
    /// The robot could not be loaded ([`BatchModel::builtin`](crate::BatchModel::builtin)).
    #[error(transparent)]
    Model(#[from] dh_model::ModelError),
    /// The algorithm failed on one row's valid input.
    #[error("row {row}: {source}")]
    Algorithm {
        /// 0-based row index.
        row: usize,
        /// The scalar kernel's error.
        source: AlgorithmError,
    },
    /// One row's result is not finite although its inputs are (they overflow the arithmetic,
    /// e.g. q̇ = 1e200): a NaN/∞ is never handed back as a result.
    #[error("row {row}: {} is not finite (entry {index} is {value}): the inputs overflow", result_of(*quantity))]
    NonFinite {
        /// 0-based row index.
        row: usize,
        /// The entry within the row's result.
        index: usize,
        /// Its value (NaN or ±∞).
        value: f64,
        /// Which of several quantities a call computes, by its result's name (`tau`, `M`, `T`,
        /// `J`, `qdd_fd`, `dtau`, `dqdd`; `T or J` for the pose and Jacobian computed
        /// together): [`for_each_chunk`]'s errors, where the row alone does not say which
        /// result overflowed. `None` for a call of one quantity.
        ///
        /// [`for_each_chunk`]: crate::for_each_chunk
        quantity: Option<&'static str>,
    },
    /// One row's IK target is invalid (not finite, not a rotation, an empty mask).
    #[error("row {row}: {source}")]
    Target {
        /// 0-based row index.
        row: usize,
        /// The solver's error.
        source: ik_solver::IkError,
    },
    /// The IK options are invalid (out of range, or a trajectory recording requested: batch
    /// solves do not record trajectories).
    #[error("IK options: {0}")]
    Options(ik_solver::IkError),
    /// A name that is none of the quantities asked among (`known`, as listed in the message).
    #[error("unknown key `{name}`; the keys are {known}")]
    UnknownQuantity {
        /// The name given.
        name: String,
        /// The names accepted, comma-separated.
        known: &'static str,
    },
    /// An empty name in a list of quantities.
    #[error("an empty key; give one or more of {known} separated by commas")]
    EmptyQuantity {
        /// The names accepted, comma-separated.
        known: &'static str,
    },
    /// A quantity named twice in a list.
    #[error("`{name}` is given twice")]
    RepeatedQuantity {
        /// The name given twice.
        name: String,
    },
}

impl BatchError {
    /// The row the error is about, if it is about one.
    #[must_use]
    pub fn row(&self) -> Option<usize> {
        match self {
            Self::Input { row, .. }
            | Self::Algorithm { row, .. }
            | Self::Target { row, .. }
            | Self::NonFinite { row, .. } => Some(*row),
            _ => None,
        }
    }

    /// The same error with its row moved by `offset`: for a caller that hands a long table to
    /// the batch kernels in blocks (and for a chunk's first row in a stream).
    #[must_use]
    pub fn offset_row(mut self, offset: usize) -> Self {
        if let Self::Input { row, .. }
        | Self::Algorithm { row, .. }
        | Self::Target { row, .. }
        | Self::NonFinite { row, .. } = &mut self
        {
            *row += offset;
        }
        self
    }

    /// The error with a [`BatchError::NonFinite`] named as the result `quantity`'s; any other
    /// error as it is.
    #[must_use]
    pub(crate) fn of_quantity(self, quantity: &'static str) -> Self {
        match self {
            Self::NonFinite { row, index, value, .. } => {
                Self::NonFinite { row, index, value, quantity: Some(quantity) }
            }
            e => e,
        }
    }

    /// A scalar dynamics error at `row`: bad input as [`BatchError::Input`], the rest as
    /// [`BatchError::Algorithm`].
    pub(crate) fn dynamics(row: usize, e: rnea_dynamics::DynamicsError) -> Self {
        match e {
            rnea_dynamics::DynamicsError::Input(source) => Self::Input { row, source },
            e => Self::Algorithm { row, source: AlgorithmError::Dynamics(e) },
        }
    }

    /// A kinematics error at `row`.
    pub(crate) fn kinematics(row: usize, e: kinematics::KinematicsError) -> Self {
        match e {
            kinematics::KinematicsError::Input(source) => Self::Input { row, source },
            e => Self::Algorithm { row, source: AlgorithmError::Kinematics(e) },
        }
    }
}

/// The end of [`BatchError::Length`]'s message: what the buffer should hold.
fn expected_rows(rows: Option<usize>, width: usize) -> String {
    match rows {
        None => format!("not a whole number of rows of {width}"),
        Some(rows) => format!("expected {} ({rows} rows of {width})", rows.saturating_mul(width)),
    }
}

/// What [`BatchError::NonFinite`]'s message says is not finite.
fn result_of(quantity: Option<&'static str>) -> String {
    quantity.map_or_else(|| "the result".to_string(), |q| format!("`{q}`"))
}
