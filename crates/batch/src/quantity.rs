//! The one entry point that evaluates any quantity of dh-model's vocabulary ([`Quantity`]:
//! its name as the command line spells it, its shape per state, the inputs it reads, its
//! reference-data keys; re-exported here) for N states ([`compute`]), or for one state given
//! as such ([`compute_one`]).

use rnea_dynamics::RneaOptions;

pub use dh_model::{Input, Quantity, Shape, Terms};

use crate::derivatives::{ForwardDynamicsDerivativesOut, RneaDerivativesOut};
use crate::{BatchError, BatchModel, Lanes};

/// The quantity of a [`name`](Quantity::name).
///
/// # Errors
/// [`BatchError::UnknownQuantity`] for any other text.
pub fn quantity_named(name: &str) -> Result<Quantity, BatchError> {
    Quantity::from_name(name)
        .ok_or_else(|| BatchError::UnknownQuantity { name: name.to_string(), known: Quantity::NAMES })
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
/// use batch::{BatchModel, Quantity, States, Terms, compute, quantity_named};
///
/// let m = BatchModel::builtin("puma560")?;
/// let q = vec![0.1; 2 * m.dof()];
/// let quantity = quantity_named("M")?;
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
        Quantity::Torque(t) => crate::rnea::torques(m, lanes, [q, qd], Some(qdd), out, RneaOptions::of(t)),
        Quantity::Gravity => crate::rnea::gravity_at(m, lanes, q, out),
        Quantity::Bias(t) => crate::rnea::torques(m, lanes, [q, qd], None, out, RneaOptions::of(t)),
        Quantity::MassMatrix(t) => crate::crba::mass_matrix_with(m, lanes, q, out, RneaOptions::of(t).motors),
        Quantity::Acceleration(t) => {
            crate::forward::forward_dynamics_with(m, lanes, [q, qd, tau], out, RneaOptions::of(t))
        }
        Quantity::TorqueDerivatives(t) => derivatives(m, q, out, |v, kink, out| {
            let (dtau_dq, dtau_dqd) = out.split_at_mut(out.len() / 2);
            let out = RneaDerivativesOut { tau: v, dtau_dq, dtau_dqd, coulomb_kink: kink };
            crate::rnea_derivatives(m, q, qd, qdd, RneaOptions::of(t), out)
        }),
        Quantity::AccelerationDerivatives(t) => derivatives(m, q, out, |v, kink, out| {
            let (dqdd_dq, rest) = out.split_at_mut(out.len() / 3);
            let (dqdd_dqd, dqdd_dtau) = rest.split_at_mut(rest.len() / 2);
            let out = ForwardDynamicsDerivativesOut { qdd: v, dqdd_dq, dqdd_dqd, dqdd_dtau, coulomb_kink: kink };
            crate::forward_dynamics_derivatives(m, q, qd, tau, RneaOptions::of(t), out)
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
            assert_eq!(quantity_named(q.name()), Ok(q));
            assert_eq!(q.to_string(), q.name());
            if !names.contains(&q.name()) {
                names.push(q.name());
            }
        }
        assert_eq!(names.join(", "), Quantity::NAMES);
        let e = quantity_named("dM").unwrap_err();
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
        assert_eq!(RneaOptions::of(Terms::of(true)), RneaOptions::RIGID);
        assert_eq!(RneaOptions::of(Terms::of(false)).motors, rnea_dynamics::Motors::Model);
        let s = States::default().with(Input::Tau, &[1.0]).with(Input::Qdd, &[2.0]);
        assert_eq!((s.q.len(), s.qd.len(), s.qdd, s.tau), (0, 0, &[2.0][..], &[1.0][..]));
    }
}
