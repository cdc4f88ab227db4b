//! The one vocabulary of the quantities every interface computes ([`Quantity`]: its name as
//! the command line spells it, its shape per state, the inputs it reads, its reference-data
//! keys) and the one entry point that evaluates any of them for N states ([`compute`]).

use std::fmt;
use std::str::FromStr;

use rnea_dynamics::{Motors, RneaOptions};

use crate::derivatives::{ForwardDynamicsDerivativesOut, RneaDerivativesOut};
use crate::{BatchError, BatchModel, Lanes};

/// Which terms of the model a dynamics quantity includes (docs/conventions.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Terms {
    /// Everything the robot file models: rigid links, gravity, friction, rotors
    /// ([`RneaOptions::FULL`], [`Motors::Model`]).
    Full,
    /// The rigid links alone with gravity: no rotors, no friction ([`RneaOptions::RIGID`],
    /// [`Motors::None`]).
    Rigid,
}

impl Terms {
    /// [`Terms::Rigid`] if `rigid`, else [`Terms::Full`].
    #[must_use]
    pub fn of(rigid: bool) -> Self {
        if rigid { Self::Rigid } else { Self::Full }
    }

    /// The RNEA options of these terms.
    #[must_use]
    pub fn options(self) -> RneaOptions {
        match self {
            Self::Full => RneaOptions::FULL,
            Self::Rigid => RneaOptions::RIGID,
        }
    }

    /// The rotor terms of the mass matrix.
    #[must_use]
    pub fn motors(self) -> Motors {
        self.options().motors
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
#[non_exhaustive]
pub enum Quantity {
    /// The end-effector pose T, 4 × 4 row-major ([`fk`](crate::fk)).
    Pose,
    /// The geometric Jacobian J, 6 × n, world frame, rows `vx vy vz ωx ωy ωz`.
    Jacobian,
    /// Inverse dynamics τ(q, q̇, q̈) ([`rnea_with`](crate::rnea_with)).
    Torque(Terms),
    /// Gravity torques g(q) with the rotor masses, without friction ([`gravity`](crate::gravity)).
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

    /// The quantity whose part the reference key `key` is, if any.
    #[must_use]
    pub fn of_reference_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.reference_keys().contains(&key))
    }

    /// The name of each part of its result, in the order of [`compute`]'s output: the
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

impl FromStr for Quantity {
    type Err = BatchError;

    /// The quantity of a [`name`](Quantity::name).
    ///
    /// # Errors
    /// [`BatchError::UnknownQuantity`] for any other text.
    fn from_str(name: &str) -> Result<Self, BatchError> {
        Self::ALL
            .into_iter()
            .find(|q| q.name() == name)
            .ok_or_else(|| BatchError::UnknownQuantity { name: name.to_string(), known: Self::NAMES })
    }
}

/// The state inputs of a call, each N × n row-major (N = `q.len() / n`); those a quantity
/// does not read may be empty.
#[derive(Debug, Clone, Copy, Default)]
pub struct States<'a> {
    /// Joint positions.
    pub q: &'a [f64],
    /// Joint velocities.
    pub qd: &'a [f64],
    /// Joint accelerations.
    pub qdd: &'a [f64],
    /// Input torques of forward dynamics.
    pub tau: &'a [f64],
}

impl<'a> States<'a> {
    /// The same states with `input` set to `values`.
    #[must_use]
    pub fn with(mut self, input: Input, values: &'a [f64]) -> Self {
        *match input {
            Input::Q => &mut self.q,
            Input::Qd => &mut self.qd,
            Input::Qdd => &mut self.qdd,
            Input::Tau => &mut self.tau,
        } = values;
        self
    }
}

/// The derivatives' own τ or q̈ and Coulomb-kink flags, which [`compute`] does not hand back:
/// kept by the model between calls, grown to the largest call.
#[derive(Debug, Default)]
struct DerivativeScratch {
    vector: Vec<f64>,
    kink: Vec<bool>,
}

/// `quantity` at the N states `states` (N = `states.q.len() / n`) into `out`, N ×
/// `quantity.width(n)` values: each state's result row-major, for the derivatives each part
/// (in the order of [`Quantity::part_names`]) N × n² after the other. The one entry point
/// every interface computes a batch through: on the SIMD lanes and threads as the functions
/// of this crate (at the model's [`Lanes`](crate::Lanes)), every result checked finite. One
/// state given as such (not a batch of one) is [`compute_one`]'s.
///
/// # Errors
/// [`BatchError::Length`] for buffers of the wrong size, [`BatchError::Input`] naming the row
/// for a NaN/∞ in an input the quantity reads, [`BatchError::Algorithm`] where the algorithm
/// fails on a row, [`BatchError::NonFinite`] for a result that overflows.
///
/// # Example
/// ```
/// use batch::{BatchModel, Quantity, States, Terms, compute};
///
/// let m = BatchModel::builtin("puma560")?;
/// let q = vec![0.1; 2 * m.dof()];
/// let quantity: Quantity = "M".parse()?;
/// assert_eq!(quantity, Quantity::MassMatrix(Terms::Full));
/// let mut mass = vec![0.0; 2 * quantity.width(m.dof())];
/// compute(&m, quantity, States { q: &q, ..States::default() }, &mut mass)?;
/// assert!(mass[0] > 0.0);
/// # Ok::<(), batch::BatchError>(())
/// ```
pub fn compute(m: &BatchModel, quantity: Quantity, states: States<'_>, out: &mut [f64]) -> Result<(), BatchError> {
    compute_at(m, m.lanes(), quantity, states, out)
}

/// `quantity` at one state (each input it reads n values, `out` `quantity.width(n)`) on the
/// scalar kernels of `kinematics` and `rnea_dynamics`, on the calling thread, with the
/// workspaces the model keeps: no allocation once they are built, no chunk transposition, no
/// thread pool; the result checked finite. The errors are [`compute`]'s, of row 0.
///
/// # Errors
/// As [`compute`]; [`BatchError::Length`] also for a `q` of more than one state.
pub fn compute_one(m: &BatchModel, quantity: Quantity, states: States<'_>, out: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    if states.q.len() != n {
        return Err(BatchError::Length { what: "q", got: states.q.len(), width: n, rows: Some(1) });
    }
    compute_at(m, Lanes::PerRow, quantity, states, out)
}

/// [`compute`] at `lanes`.
fn compute_at(
    m: &BatchModel,
    lanes: Lanes,
    quantity: Quantity,
    states: States<'_>,
    out: &mut [f64],
) -> Result<(), BatchError> {
    let States { q, qd, qdd, tau } = states;
    match quantity {
        Quantity::Pose => crate::fk::fk_at(m, lanes, q, out),
        Quantity::Jacobian => crate::fk::jacobians(m, lanes, q, out),
        Quantity::Torque(t) => crate::rnea::torques(m, lanes, [q, qd], Some(qdd), out, t.options()),
        Quantity::Gravity => crate::rnea::gravity_at(m, lanes, q, out),
        Quantity::Bias(t) => crate::rnea::torques(m, lanes, [q, qd], None, out, t.options()),
        Quantity::MassMatrix(t) => crate::crba::mass_matrix_with(m, lanes, q, out, t.motors()),
        Quantity::Acceleration(t) => crate::forward::forward_dynamics_with(m, lanes, [q, qd, tau], out, t.options()),
        Quantity::TorqueDerivatives(t) => derivatives(m, q, out, |v, kink, out| {
            let (dtau_dq, dtau_dqd) = out.split_at_mut(out.len() / 2);
            let out = RneaDerivativesOut { tau: v, dtau_dq, dtau_dqd, coulomb_kink: kink };
            crate::rnea_derivatives(m, q, qd, qdd, t.options(), out)
        }),
        Quantity::AccelerationDerivatives(t) => derivatives(m, q, out, |v, kink, out| {
            let (dqdd_dq, rest) = out.split_at_mut(out.len() / 3);
            let (dqdd_dqd, dqdd_dtau) = rest.split_at_mut(rest.len() / 2);
            let out = ForwardDynamicsDerivativesOut { qdd: v, dqdd_dq, dqdd_dqd, dqdd_dtau, coulomb_kink: kink };
            crate::forward_dynamics_derivatives(m, q, qd, tau, t.options(), out)
        }),
    }
}

/// A derivative call `f(vector, kink, out)` with the scratch for its vector and flags (N × n
/// each) leased from the model; `out` must hold whole parts of N × n² (checked by `f`'s
/// function, which sees parts of the wrong size).
fn derivatives(
    m: &BatchModel,
    q: &[f64],
    out: &mut [f64],
    f: impl FnOnce(&mut [f64], &mut [bool], &mut [f64]) -> Result<(), BatchError>,
) -> Result<(), BatchError> {
    let len = m.rows("q", q)? * m.dof();
    let mut scratch = m.workspaces().lease(0, DerivativeScratch::default);
    let DerivativeScratch { vector, kink } = &mut *scratch;
    if vector.len() < len {
        vector.resize(len, 0.0);
        kink.resize(len, false);
    }
    f(&mut vector[..len], &mut kink[..len], out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_parses_back_and_unknown_names_are_typed_errors() {
        let mut names = Vec::new();
        for q in Quantity::ALL {
            assert_eq!(q.name().parse::<Quantity>(), Ok(q));
            assert_eq!(q.to_string(), q.name());
            if !names.contains(&q.name()) {
                names.push(q.name());
            }
        }
        assert_eq!(names.join(", "), Quantity::NAMES);
        let e = "dM".parse::<Quantity>().unwrap_err();
        assert!(matches!(&e, BatchError::UnknownQuantity { name, .. } if name == "dM"), "{e:?}");
        assert!(e.to_string().starts_with("unknown key `dM`; the keys are T, J, tau"), "{e}");
    }

    #[test]
    fn reference_keys_name_their_quantity_and_its_terms() {
        for q in Quantity::ALL {
            for key in q.reference_keys() {
                assert_eq!(Quantity::of_reference_key(key), Some(q), "{key}");
                assert_eq!(key.ends_with("_rigid"), q.name().ends_with("_rigid"), "{key}");
            }
            assert_eq!(q.part_names().len(), q.reference_keys().len().max(1));
        }
        assert_eq!(Quantity::of_reference_key("qdd_fd"), Some(Quantity::Acceleration(Terms::Full)));
        assert_eq!(Quantity::of_reference_key("coriolis_torque"), None);
        assert_eq!(Quantity::Acceleration(Terms::Rigid).result_name(), "qdd_fd_rigid");
        assert_eq!(Quantity::TorqueDerivatives(Terms::Full).result_name(), "dtau");
        assert_eq!(Quantity::Bias(Terms::Full).result_name(), "bias");
    }

    #[test]
    fn shapes_and_inputs() {
        let n = 7;
        let dims = |q: Quantity| q.shape(n).dims().to_vec();
        assert_eq!(dims(Quantity::Pose), [4, 4]);
        assert_eq!(dims(Quantity::Jacobian), [6, 7]);
        assert_eq!(dims(Quantity::Gravity), [7]);
        assert_eq!(dims(Quantity::MassMatrix(Terms::Rigid)), [7, 7]);
        assert_eq!(Quantity::AccelerationDerivatives(Terms::Full).width(n), 3 * 49);
        assert_eq!(Quantity::Bias(Terms::Rigid).width(n), 7);
        assert!(Quantity::Torque(Terms::Full).shape(n).is_vector() && !Quantity::Pose.shape(n).is_vector());
        assert!(Quantity::Pose.shape(0).len() == 16 && Quantity::Gravity.shape(0).is_empty());
        assert!(Quantity::Acceleration(Terms::Full).reads(Input::Tau));
        assert!(!Quantity::Acceleration(Terms::Full).reads(Input::Qdd));
        assert_eq!(Quantity::Bias(Terms::Full).inputs(), [Input::Q, Input::Qd]);
        assert_eq!(Input::ALL.map(Input::key), ["q", "qd", "qdd", "tau_in"]);
        assert_eq!(Terms::of(true).options(), RneaOptions::RIGID);
        assert_eq!(Terms::of(false).motors(), Motors::Model);
        let s = States::default().with(Input::Tau, &[1.0]).with(Input::Qdd, &[2.0]);
        assert_eq!((s.q.len(), s.qd.len(), s.qdd, s.tau), (0, 0, &[2.0][..], &[1.0][..]));
    }
}
