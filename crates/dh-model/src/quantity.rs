//! The one vocabulary of the quantities every interface computes per state ([`Quantity`]):
//! its name as the command line's `--compute` and Python spell it, the shape of one state's
//! result, the inputs it reads ([`Input`]) and its keys in the reference data
//! (`tests/data/reference/README.md`). Batch evaluates any of them (`batch::compute`); the
//! CLI's tables, Python, Ray and test-kit name them through it.

use std::fmt;

/// Which terms of the model a dynamics quantity includes (docs/conventions.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Terms {
    /// Everything the robot file models: rigid links, gravity, friction, rotors (the
    /// reference keys without a suffix).
    Full,
    /// The rigid links alone with gravity: no rotors, no friction (the `_rigid` keys).
    Rigid,
}

impl Terms {
    /// [`Terms::Rigid`] if `rigid`, else [`Terms::Full`].
    #[must_use]
    pub fn of(rigid: bool) -> Self {
        if rigid { Self::Rigid } else { Self::Full }
    }
}

/// A state input a quantity reads: one row of n values per state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Input {
    /// Joint positions q (rad or m).
    Q,
    /// Joint velocities q̇.
    Qd,
    /// Joint accelerations q̈.
    Qdd,
    /// Input torques τ_in (link side, N·m or N) of forward dynamics.
    Tau,
}

impl Input {
    /// Every input, in the order of a table's state blocks.
    pub const ALL: [Input; 4] = [Input::Q, Input::Qd, Input::Qdd, Input::Tau];

    /// Its reference-data key, which also names its table columns: `q`, `qd`, `qdd`, `tau_in`.
    #[must_use]
    pub const fn key(self) -> &'static str {
        match self {
            Self::Q => "q",
            Self::Qd => "qd",
            Self::Qdd => "qdd",
            Self::Tau => "tau_in",
        }
    }
}

/// A quantity the interfaces compute per state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// The end-effector pose T, 4 × 4 row-major (batch `fk`).
    Pose,
    /// The geometric Jacobian J, 6 × n, world frame, rows `vx vy vz ωx ωy ωz`.
    Jacobian,
    /// Inverse dynamics τ(q, q̇, q̈) (batch `rnea_with`).
    Torque(Terms),
    /// Gravity torques g(q) with the rotor masses, without friction (batch `gravity`).
    Gravity,
    /// Bias torques τ(q, q̇, 0) = C(q, q̇)·q̇ + g(q) (+ friction with [`Terms::Full`]).
    Bias(Terms),
    /// The joint-space mass matrix M(q), n × n, by the CRBA.
    MassMatrix(Terms),
    /// Forward dynamics q̈(q, q̇, τ).
    Acceleration(Terms),
    /// ∂τ/∂q and ∂τ/∂q̇ at (q, q̇, q̈), two n × n matrices.
    TorqueDerivatives(Terms),
    /// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ at (q, q̇, τ), three n × n matrices.
    AccelerationDerivatives(Terms),
}

/// The shape of one state's result (of each part, for the derivatives): `(4, 4)`, `(6, n)`,
/// `(n, n)` or `(n,)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape {
    dims: [usize; 2],
    rank: usize,
}

impl Shape {
    /// The dimensions, numpy's order.
    #[must_use]
    pub fn dims(&self) -> &[usize] {
        &self.dims[..self.rank]
    }

    /// The values it holds.
    #[must_use]
    pub fn len(&self) -> usize {
        self.dims().iter().product()
    }

    /// Whether it holds no value (a robot of no joints).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether it is a vector (rank 1).
    #[must_use]
    pub fn is_vector(&self) -> bool {
        self.rank == 1
    }
}

impl Quantity {
    /// Every quantity, in the order of [`Quantity::NAMES`].
    pub const ALL: [Quantity; 15] = [
        Quantity::Pose,
        Quantity::Jacobian,
        Quantity::Torque(Terms::Full),
        Quantity::Torque(Terms::Rigid),
        Quantity::Gravity,
        Quantity::Bias(Terms::Full),
        Quantity::Bias(Terms::Rigid),
        Quantity::MassMatrix(Terms::Full),
        Quantity::MassMatrix(Terms::Rigid),
        Quantity::Acceleration(Terms::Full),
        Quantity::Acceleration(Terms::Rigid),
        Quantity::TorqueDerivatives(Terms::Full),
        Quantity::TorqueDerivatives(Terms::Rigid),
        Quantity::AccelerationDerivatives(Terms::Full),
        Quantity::AccelerationDerivatives(Terms::Rigid),
    ];

    /// The names of every quantity, as an error lists them.
    pub const NAMES: &'static str = "T, J, tau, tau_rigid, gravity, bias, bias_rigid, M, M_rigid, qdd, qdd_rigid, \
                                     dtau, dtau_rigid, dqdd, dqdd_rigid";

    /// Its name, as the command line's `--compute` spells it: `T`, `J`, `tau`, `tau_rigid`,
    /// `gravity`, `bias`, `bias_rigid`, `M`, `M_rigid`, `qdd`, `qdd_rigid`, `dtau`,
    /// `dtau_rigid`, `dqdd`, `dqdd_rigid`.
    #[must_use]
    pub fn name(self) -> &'static str {
        use Terms::{Full, Rigid};
        match self {
            Self::Pose => "T",
            Self::Jacobian => "J",
            Self::Torque(Full) => "tau",
            Self::Torque(Rigid) => "tau_rigid",
            Self::Gravity => "gravity",
            Self::Bias(Full) => "bias",
            Self::Bias(Rigid) => "bias_rigid",
            Self::MassMatrix(Full) => "M",
            Self::MassMatrix(Rigid) => "M_rigid",
            Self::Acceleration(Full) => "qdd",
            Self::Acceleration(Rigid) => "qdd_rigid",
            Self::TorqueDerivatives(Full) => "dtau",
            Self::TorqueDerivatives(Rigid) => "dtau_rigid",
            Self::AccelerationDerivatives(Full) => "dqdd",
            Self::AccelerationDerivatives(Rigid) => "dqdd_rigid",
        }
    }

    /// Its keys in the reference data (`tests/data/reference/README.md`), one per part: `T`,
    /// `J`, `tau`/`tau_rigid`, `gravity_torque`, `M`/`M_rigid`, `qdd_fd`/`qdd_fd_rigid`,
    /// `dtau_dq`, `dtau_dqd` (`_rigid`), `dqdd_dq`, `dqdd_dqd`, `dqdd_dtau` (`_rigid`); none for
    /// the bias torques.
    #[must_use]
    pub fn reference_keys(self) -> &'static [&'static str] {
        use Terms::{Full, Rigid};
        match self {
            Self::Pose => &["T"],
            Self::Jacobian => &["J"],
            Self::Torque(Full) => &["tau"],
            Self::Torque(Rigid) => &["tau_rigid"],
            Self::Gravity => &["gravity_torque"],
            Self::Bias(_) => &[],
            Self::MassMatrix(Full) => &["M"],
            Self::MassMatrix(Rigid) => &["M_rigid"],
            Self::Acceleration(Full) => &["qdd_fd"],
            Self::Acceleration(Rigid) => &["qdd_fd_rigid"],
            Self::TorqueDerivatives(Full) => &["dtau_dq", "dtau_dqd"],
            Self::TorqueDerivatives(Rigid) => &["dtau_dq_rigid", "dtau_dqd_rigid"],
            Self::AccelerationDerivatives(Full) => &["dqdd_dq", "dqdd_dqd", "dqdd_dtau"],
            Self::AccelerationDerivatives(Rigid) => &["dqdd_dq_rigid", "dqdd_dqd_rigid", "dqdd_dtau_rigid"],
        }
    }

    /// The terms of a dynamics quantity; `None` for the pose, the Jacobian and the gravity
    /// torques (which have one form).
    #[must_use]
    pub fn terms(self) -> Option<Terms> {
        match self {
            Self::Pose | Self::Jacobian | Self::Gravity => None,
            Self::Torque(t)
            | Self::Bias(t)
            | Self::MassMatrix(t)
            | Self::Acceleration(t)
            | Self::TorqueDerivatives(t)
            | Self::AccelerationDerivatives(t) => Some(t),
        }
    }

    /// The quantity of a [`name`](Quantity::name), if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }

    /// The quantity whose part the reference key `key` is, if any.
    #[must_use]
    pub fn of_reference_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.reference_keys().contains(&key))
    }

    /// The name of each part of its result, in the order of batch `compute`'s output: the
    /// reference keys, or its name where it has none.
    #[must_use]
    pub fn part_names(self) -> &'static [&'static str] {
        match self {
            Self::Bias(Terms::Full) => &["bias"],
            Self::Bias(Terms::Rigid) => &["bias_rigid"],
            q => q.reference_keys(),
        }
    }

    /// The name of its result where one name says it: its reference key for a quantity of
    /// one part (`tau`, `M`, `T`, `qdd_fd` …), else its name (`bias`, `dtau`, `dqdd`).
    #[must_use]
    pub fn result_name(self) -> &'static str {
        match self.reference_keys() {
            [key] => key,
            _ => self.name(),
        }
    }

    /// The shape of one state's result for a robot of `n` joints (of each part, for the
    /// derivatives).
    #[must_use]
    pub fn shape(self, n: usize) -> Shape {
        let (dims, rank) = match self {
            Self::Pose => ([4, 4], 2),
            Self::Jacobian => ([6, n], 2),
            Self::MassMatrix(_) | Self::TorqueDerivatives(_) | Self::AccelerationDerivatives(_) => ([n, n], 2),
            Self::Torque(_) | Self::Gravity | Self::Bias(_) | Self::Acceleration(_) => ([n, 0], 1),
        };
        Shape { dims, rank }
    }

    /// The values of one state's result, all parts together: `parts · shape(n).len()`.
    #[must_use]
    pub fn width(self, n: usize) -> usize {
        self.part_names().len() * self.shape(n).len()
    }

    /// The inputs it reads, in the order of its arguments.
    #[must_use]
    pub fn inputs(self) -> &'static [Input] {
        match self {
            Self::Pose | Self::Jacobian | Self::Gravity | Self::MassMatrix(_) => &[Input::Q],
            Self::Torque(_) | Self::TorqueDerivatives(_) => &[Input::Q, Input::Qd, Input::Qdd],
            Self::Bias(_) => &[Input::Q, Input::Qd],
            Self::Acceleration(_) | Self::AccelerationDerivatives(_) => &[Input::Q, Input::Qd, Input::Tau],
        }
    }

    /// Whether it reads `input`.
    #[must_use]
    pub fn reads(self, input: Input) -> bool {
        self.inputs().contains(&input)
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_reference_keys_lead_back_to_their_quantity() {
        for q in Quantity::ALL {
            assert_eq!(Quantity::from_name(q.name()), Some(q));
            for key in q.reference_keys() {
                assert_eq!(Quantity::of_reference_key(key), Some(q), "{key}");
            }
        }
        assert_eq!(Quantity::from_name("dM"), None);
        assert_eq!(Quantity::MassMatrix(Terms::Rigid).terms(), Some(Terms::Rigid));
        assert_eq!(Quantity::Gravity.terms(), None);
        assert_eq!(Quantity::of_reference_key("kinetic_energy"), None);
        let listed: Vec<&str> = Quantity::NAMES.split(", ").collect();
        assert_eq!(listed, Quantity::ALL.map(Quantity::name));
    }
}
