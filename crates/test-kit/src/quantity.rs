//! The map from a reference key (`T`, `J`, `tau`, `M_rigid`, `qdd_fd` …) to the call that
//! computes it: [`Evaluator::compute_via`] is the one place where the reference tests of
//! every crate, `tests/integration` and `cargo xtask validate` call an algorithm on
//! reference data. A change of an algorithm's signature touches that function only.
//!
//! Feature `algorithms`; for integration tests (`tests/*.rs`) and xtask only, never for a
//! unit test inside kinematics, rnea-dynamics or fdyn-sim (see the crate doc, "Layering").
//!
//! A key names the quantity, and with it the model options (`tau`: everything, `tau_rigid`:
//! the links alone, as docs/conventions.md defines them); a [`Via`] names the algorithm, where the
//! workspace has more than one ([`ways`]: `M` by CRBA or by RNEA columns, `qdd_fd` by every
//! forward-dynamics method). The first of [`ways`] is what validate uses.

use std::fmt;

use dh_model::{Quantity, ReferenceCase, Robot};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::affine_to_rows;
use rnea_dynamics::{
    DerivativesWorkspace, DynamicsError, DynamicsWorkspace, Motors, RneaOptions, aba, coriolis_torques, crba,
    forward_dynamics_derivatives, gravity_torques, kinetic_energy, mass_matrix_rnea, rnea, rnea_derivatives,
};
use rnea_dynamics::{FdMethod, FdWorkspace, forward_dynamics};

use crate::reference::{Case, Reference, Values, derivative_data, reference_data};
use crate::{max_abs_diff, max_err_over_max, max_rel_err};

/// An algorithm that computes a reference quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Via {
    /// Forward kinematics, `kinematics::forward_kinematics` (`T`).
    Fk,
    /// The geometric Jacobian, `kinematics::jacobian` (`J`).
    Jacobian,
    /// Recursive Newton–Euler, `rnea_dynamics::rnea` (`tau`, `tau_rigid`).
    Rnea,
    /// The composite rigid-body algorithm, `rnea_dynamics::crba` (`M`, `M_rigid`).
    Crba,
    /// The mass matrix from n RNEA calls, `rnea_dynamics::mass_matrix_rnea` (`M`, `M_rigid`).
    RneaColumns,
    /// `rnea_dynamics::gravity_torques` (`gravity_torque`).
    GravityTorques,
    /// `rnea_dynamics::coriolis_torques` (`coriolis_torque`).
    CoriolisTorques,
    /// `rnea_dynamics::kinetic_energy` (`kinetic_energy`).
    KineticEnergy,
    /// The articulated-body algorithm itself, `rnea_dynamics::aba` (`qdd_fd`, `qdd_fd_rigid`).
    Aba,
    /// `rnea_dynamics::forward_dynamics` with this method (`qdd_fd`, `qdd_fd_rigid`).
    ForwardDynamics(FdMethod),
    /// The analytic inverse-dynamics derivatives, `rnea_dynamics::rnea_derivatives` at
    /// (q, q̇, q̈) (`dtau_dq`, `dtau_dqd` and their `_rigid` twins).
    RneaDerivatives,
    /// The forward-dynamics derivatives, `rnea_dynamics::forward_dynamics_derivatives` at
    /// (q, q̇, tau_in) (`dqdd_dq`, `dqdd_dqd`, `dqdd_dtau` and their `_rigid` twins).
    FdDerivatives,
}

impl fmt::Display for Via {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Via::Fk => f.write_str("forward_kinematics"),
            Via::Jacobian => f.write_str("jacobian"),
            Via::Rnea => f.write_str("rnea"),
            Via::Crba => f.write_str("crba"),
            Via::RneaColumns => f.write_str("mass_matrix_rnea"),
            Via::GravityTorques => f.write_str("gravity_torques"),
            Via::CoriolisTorques => f.write_str("coriolis_torques"),
            Via::KineticEnergy => f.write_str("kinetic_energy"),
            Via::Aba => f.write_str("aba"),
            Via::ForwardDynamics(m) => write!(f, "forward_dynamics({})", m.name()),
            Via::RneaDerivatives => f.write_str("rnea_derivatives"),
            Via::FdDerivatives => f.write_str("forward_dynamics_derivatives"),
        }
    }
}

/// Every way the workspace computes the reference quantity `key`, the one validate uses
/// first; empty for a key outside the reference format. The quantity of a key is the
/// vocabulary's ([`Quantity::of_reference_key`]); `coriolis_torque` and `kinetic_energy` are
/// reference quantities no interface computes per state, outside it.
#[must_use]
pub fn ways(key: &str) -> &'static [Via] {
    match Quantity::of_reference_key(key) {
        Some(q) => ways_of(q),
        None if key == "coriolis_torque" => &[Via::CoriolisTorques],
        None if key == "kinetic_energy" => &[Via::KineticEnergy],
        None => &[],
    }
}

/// Every way the workspace computes `quantity` (either terms), the one validate uses first.
#[must_use]
pub fn ways_of(quantity: Quantity) -> &'static [Via] {
    const FD: &[Via] = &[
        Via::ForwardDynamics(FdMethod::Auto),
        Via::ForwardDynamics(FdMethod::RneaColumns),
        Via::ForwardDynamics(FdMethod::Crba),
        Via::ForwardDynamics(FdMethod::Aba),
    ];
    match quantity {
        Quantity::Pose => &[Via::Fk],
        Quantity::Jacobian => &[Via::Jacobian],
        Quantity::Torque(_) => &[Via::Rnea],
        Quantity::Gravity => &[Via::GravityTorques],
        // no reference key: the bias torques are checked through τ and M
        Quantity::Bias(_) => &[],
        Quantity::MassMatrix(_) => &[Via::Crba, Via::RneaColumns],
        Quantity::Acceleration(_) => FD,
        Quantity::TorqueDerivatives(_) => &[Via::RneaDerivatives],
        Quantity::AccelerationDerivatives(_) => &[Via::FdDerivatives],
    }
}

/// Why a quantity has no computed value.
#[derive(Debug, Clone, PartialEq)]
pub enum NotComputed {
    /// The workspace has no computation for the key, or not by this algorithm (validate:
    /// MISSING).
    Missing(String),
    /// The algorithm refuses this robot's model by design (ABA and the full rotor model): a
    /// typed `Unsupported` error of the algorithm crate.
    Unsupported(String),
    /// The algorithm returned another error.
    Error(String),
}

impl fmt::Display for NotComputed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NotComputed::Missing(why) => write!(f, "not computed: {why}"),
            NotComputed::Unsupported(why) => write!(f, "unsupported: {why}"),
            NotComputed::Error(why) => write!(f, "error: {why}"),
        }
    }
}

fn unknown() -> NotComputed {
    NotComputed::Missing(
        "unknown quantity: not in the reference format, the workspace has no computation for it".into(),
    )
}

fn dynamics_error(e: DynamicsError) -> NotComputed {
    match e {
        DynamicsError::Unsupported { .. } => NotComputed::Unsupported(e.to_string()),
        _ => NotComputed::Error(e.to_string()),
    }
}

/// The workspaces of every algorithm for one robot, and the map from reference keys to the
/// calls that compute them.
#[derive(Debug)]
pub struct Evaluator<'r> {
    robot: &'r Robot,
    kin: KinematicsWorkspace,
    dynamics: DynamicsWorkspace,
    fd: FdWorkspace,
    derivatives: DerivativesWorkspace,
}

impl<'r> Evaluator<'r> {
    /// Workspaces for `robot`.
    #[must_use]
    pub fn new(robot: &'r Robot) -> Self {
        Self {
            robot,
            kin: KinematicsWorkspace::new(robot),
            dynamics: DynamicsWorkspace::new(robot),
            fd: FdWorkspace::new(robot),
            derivatives: DerivativesWorkspace::new(robot),
        }
    }

    /// The robot the workspaces are for.
    #[must_use]
    pub fn robot(&self) -> &'r Robot {
        self.robot
    }

    /// The reference quantity `key` of `case`, computed the way validate does (the first of
    /// [`ways`]).
    ///
    /// # Errors
    /// As [`Evaluator::compute_via`]; [`NotComputed::Missing`] for a key outside the
    /// reference format.
    pub fn compute(&mut self, key: &str, case: &ReferenceCase) -> Result<Values, NotComputed> {
        match ways(key).first() {
            Some(&via) => self.compute_via(key, via, case),
            None => Err(unknown()),
        }
    }

    /// The reference quantity `key` of `case` (inputs `q`, `qd`, `qdd`, `tau_in`) computed by
    /// `via`: the one function that maps a reference key to an algorithm call.
    ///
    /// # Errors
    /// [`NotComputed::Missing`] if `via` does not compute `key` (or the key is unknown),
    /// [`NotComputed::Unsupported`] if the algorithm refuses the model,
    /// [`NotComputed::Error`] for another error of the algorithm.
    pub fn compute_via(&mut self, key: &str, via: Via, case: &ReferenceCase) -> Result<Values, NotComputed> {
        let robot = self.robot;
        let (q, qd, qdd, tau_in) = (&case.q, &case.qd, &case.qdd, &case.tau_in);
        // the model options each key stands for (tests/data/reference/README.md)
        let quantity = Quantity::of_reference_key(key);
        let rnea_options = quantity.and_then(Quantity::terms).map_or(RneaOptions::FULL, RneaOptions::of);
        let motors = rnea_options.motors;
        let dynamics = &mut self.dynamics;
        let kin_error = |e: kinematics::KinematicsError| NotComputed::Error(e.to_string());
        match (quantity, via) {
            (Some(Quantity::Pose), Via::Fk) => {
                let t = forward_kinematics(robot, &mut self.kin, q).map_err(kin_error)?;
                Ok(Values { values: affine_to_rows(t).concat(), shape: (4, 4) })
            }
            (Some(Quantity::Jacobian), Via::Jacobian) => {
                Ok(Values::matrix(jacobian(robot, &mut self.kin, q).map_err(kin_error)?))
            }
            (Some(Quantity::Torque(_)), Via::Rnea) => {
                Ok(Values::vector(rnea(robot, dynamics, q, qd, qdd, rnea_options).map_err(dynamics_error)?))
            }
            (Some(Quantity::MassMatrix(_)), Via::Crba) => {
                Ok(Values::matrix(crba(robot, dynamics, q, motors).map_err(dynamics_error)?))
            }
            (Some(Quantity::MassMatrix(_)), Via::RneaColumns) => {
                Ok(Values::matrix(mass_matrix_rnea(robot, dynamics, q, motors).map_err(dynamics_error)?))
            }
            (Some(Quantity::Gravity), Via::GravityTorques) => {
                Ok(Values::vector(gravity_torques(robot, dynamics, q, Motors::Model).map_err(dynamics_error)?))
            }
            (None, Via::CoriolisTorques) if key == "coriolis_torque" => {
                Ok(Values::vector(coriolis_torques(robot, dynamics, q, qd, Motors::Model).map_err(dynamics_error)?))
            }
            (None, Via::KineticEnergy) if key == "kinetic_energy" => {
                Ok(Values::scalar(kinetic_energy(robot, dynamics, q, qd, Motors::Model).map_err(dynamics_error)?))
            }
            (Some(Quantity::Acceleration(_)), Via::Aba) => {
                Ok(Values::vector(aba(robot, dynamics, q, qd, tau_in, rnea_options).map_err(dynamics_error)?))
            }
            (Some(Quantity::Acceleration(_)), Via::ForwardDynamics(method)) => Ok(Values::vector(
                forward_dynamics(robot, &mut self.fd, method, q, qd, tau_in, rnea_options).map_err(dynamics_error)?,
            )),
            (Some(Quantity::TorqueDerivatives(_)), Via::RneaDerivatives) => {
                let d =
                    rnea_derivatives(robot, &mut self.derivatives, q, qd, qdd, rnea_options).map_err(dynamics_error)?;
                Ok(Values::matrix(if key.starts_with("dtau_dqd") { d.dtau_dqd } else { d.dtau_dq }))
            }
            (Some(Quantity::AccelerationDerivatives(_)), Via::FdDerivatives) => {
                let d = forward_dynamics_derivatives(robot, &mut self.derivatives, q, qd, tau_in, rnea_options)
                    .map_err(dynamics_error)?;
                Ok(Values::matrix(match key.trim_end_matches("_rigid") {
                    "dqdd_dq" => d.dqdd_dq,
                    "dqdd_dqd" => d.dqdd_dqd,
                    _ => d.dqdd_dtau,
                }))
            }
            _ if ways(key).is_empty() => Err(unknown()),
            _ => Err(NotComputed::Missing(format!("{via} does not compute {key}"))),
        }
    }

    /// Compares the quantity `key` of `case` computed by `via` with the reference value.
    ///
    /// # Panics
    /// With a message that names file, case, key and algorithm: if the value is out of
    /// `tol`, has the wrong shape, or cannot be computed for another reason than
    /// [`NotComputed::Unsupported`] (which is returned: whether a refusal is right is the
    /// caller's to check).
    pub fn check(&mut self, case: &Case<'_>, key: &str, via: Via, tol: Tol) -> Checked {
        let Some(want) = case.expected(key) else { return Checked::Absent };
        let at = || case.at(&format!("{key} ({via})"));
        let got = match self.compute_via(key, via, case.data) {
            Ok(got) => got,
            Err(NotComputed::Unsupported(why)) => return Checked::Unsupported(why),
            Err(e) => panic!("{}: {e}", at()),
        };
        assert_eq!(got.shape, want.shape, "{}: shape", at());
        let (measure, err) = match tol {
            Tol::Rel(_) => ("rel err", max_rel_err(&got.values, &want.values)),
            Tol::Abs(_) => ("abs err", max_abs_diff(&got.values, &want.values)),
            Tol::RelToMax(_) => ("err / max|ref|", max_err_over_max(&got.values, &want.values)),
        };
        assert!(
            err < tol.value(),
            "{}: {measure} {err:e} ≥ {:e}\n got  {:?}\n want {:?}",
            at(),
            tol.value(),
            got.values,
            want.values
        );
        Checked::Passed(got)
    }
}

/// A tolerance of a comparison with reference data (strict: the error must be below it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tol {
    /// On the reference data's measure, [`max_rel_err`](crate::max_rel_err).
    Rel(f64),
    /// On the largest absolute difference, [`max_abs_diff`](crate::max_abs_diff).
    Abs(f64),
    /// Relative to the largest entry of the reference value,
    /// [`max_err_over_max`](crate::max_err_over_max): stricter than [`Tol::Rel`] for values
    /// below 1 (the derivative reference tests).
    RelToMax(f64),
}

impl Tol {
    /// The bound.
    #[must_use]
    pub fn value(self) -> f64 {
        match self {
            Tol::Rel(t) | Tol::Abs(t) | Tol::RelToMax(t) => t,
        }
    }
}

/// The outcome of [`Evaluator::check`] that is not a failure.
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub enum Checked {
    /// Within the tolerance; the computed values.
    Passed(Values),
    /// The case has no such key (e.g. `kinetic_energy` outside the rotor files).
    Absent,
    /// The algorithm refuses the robot's model ([`NotComputed::Unsupported`]).
    Unsupported(String),
}

/// Runs `f` on every case of every repository reference file with an [`Evaluator`] for the
/// file's robot (built once per file).
///
/// # Panics
/// As [`reference_data`](crate::reference::reference_data).
pub fn for_each_case(f: impl FnMut(&Case<'_>, &mut Evaluator<'_>)) {
    each_case(&reference_data(), f);
}

/// Runs `f` on every case of every repository derivative reference file
/// ([`derivative_data`](crate::reference::derivative_data): the inputs of the robot file's
/// cases, the derivative matrices as values) with an [`Evaluator`] for the file's robot.
///
/// # Panics
/// As [`derivative_data`](crate::reference::derivative_data).
pub fn for_each_derivative_case(f: impl FnMut(&Case<'_>, &mut Evaluator<'_>)) {
    each_case(&derivative_data(), f);
}

fn each_case(data: &[Reference], mut f: impl FnMut(&Case<'_>, &mut Evaluator<'_>)) {
    for r in data {
        let mut eval = Evaluator::new(r.robot());
        for case in r.cases() {
            f(&case, &mut eval);
        }
    }
}

/// Checks the derivative quantity `key` computed by `via` against every case of every
/// repository derivative file that has it, with `tol(robot)` as the tolerance; returns the
/// number of cases compared.
///
/// # Panics
/// As [`Evaluator::check`], and where the algorithm refuses a model.
#[must_use]
pub fn check_derivative_reference(key: &str, via: Via, tol: impl Fn(&Robot) -> Tol) -> usize {
    let mut compared = 0;
    for_each_derivative_case(|case, eval| match eval.check(case, key, via, tol(case.robot)) {
        Checked::Passed(_) => compared += 1,
        Checked::Absent => {}
        Checked::Unsupported(why) => panic!("{}: {why}", case.at(&format!("{key} ({via})"))),
    });
    compared
}

/// Checks `key` computed by `via` against every case of every repository reference file
/// that has it; returns the number of cases compared.
///
/// # Panics
/// As [`Evaluator::check`], and where the algorithm refuses a model.
#[must_use]
pub fn check_reference(key: &str, via: Via, tol: Tol) -> usize {
    let mut compared = 0;
    for_each_case(|case, eval| match eval.check(case, key, via, tol) {
        Checked::Passed(_) => compared += 1,
        Checked::Absent => {}
        Checked::Unsupported(why) => panic!("{}: {why}", case.at(&format!("{key} ({via})"))),
    });
    compared
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{DERIVATIVE_QUANTITIES, KNOWN_QUANTITIES};
    use dh_model::RefValue;

    /// A case of `n` joints with every input `x` and no quantity.
    fn inputs(n: usize, x: f64) -> ReferenceCase {
        ReferenceCase { q: vec![x; n], qd: vec![x; n], qdd: vec![x; n], tau_in: vec![x; n], values: Default::default() }
    }

    #[test]
    fn every_known_quantity_has_a_way_and_every_way_computes_it() {
        let robot = Robot::builtin("puma560").unwrap();
        let case = inputs(6, 0.3);
        let mut eval = Evaluator::new(&robot);
        for key in KNOWN_QUANTITIES.iter().chain(DERIVATIVE_QUANTITIES) {
            assert!(!ways(key).is_empty(), "{key}");
            for &via in ways(key) {
                let v = eval.compute_via(key, via, &case).unwrap_or_else(|e| panic!("{key} {via}: {e}"));
                assert!(v.values.iter().all(|x| x.is_finite()), "{key} {via}");
            }
        }
        assert!(matches!(eval.compute_via("tau", Via::Crba, &case), Err(NotComputed::Missing(_))));
        assert!(matches!(eval.compute("jerk", &case), Err(NotComputed::Missing(_))));
        assert!(matches!(eval.compute_via("dtau_dq", Via::FdDerivatives, &case), Err(NotComputed::Missing(_))));
        assert!(matches!(eval.compute_via("dqdd_dtau", Via::RneaDerivatives, &case), Err(NotComputed::Missing(_))));
        // ∂τ/∂q̈ is no key: the mass matrix is `M`
        assert!(matches!(eval.compute("dtau_dqdd", &case), Err(NotComputed::Missing(_))));
    }

    #[test]
    fn aba_refuses_the_full_rotor_model_as_unsupported() {
        let robot = Robot::builtin("pendulum3").unwrap();
        let mut eval = Evaluator::new(&robot);
        let got = eval.compute_via("qdd_fd", Via::ForwardDynamics(FdMethod::Aba), &inputs(3, 0.0));
        assert!(matches!(got, Err(NotComputed::Unsupported(_))), "{got:?}");
        assert!(eval.compute("qdd_fd", &inputs(3, 0.0)).is_ok());
    }

    #[test]
    fn a_perturbed_value_fails_naming_file_case_key_and_algorithm() {
        let data = reference_data();
        let puma = data.iter().find(|r| r.name == "puma560").unwrap();
        let mut perturbed = puma.file.cases[7].clone();
        let case = Case { file: &puma.name, index: 7, robot: puma.robot(), data: &perturbed };
        let mut eval = Evaluator::new(puma.robot());
        assert!(matches!(eval.check(&case, "tau", Via::Rnea, Tol::Rel(1e-10)), Checked::Passed(_)));
        assert_eq!(eval.check(&case, "kinetic_energy", Via::KineticEnergy, Tol::Rel(1e-10)), Checked::Absent);
        let Some(RefValue::Vector(tau)) = perturbed.values.get_mut("tau") else { panic!("puma560 has tau") };
        tau[2] += 1e-6;
        let case = Case { file: &puma.name, index: 7, robot: puma.robot(), data: &perturbed };
        let panic = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let _ = eval.check(&case, "tau", Via::Rnea, Tol::Rel(1e-10));
        }))
        .unwrap_err();
        let message = panic.downcast_ref::<String>().unwrap();
        assert!(message.starts_with("puma560 case 7 tau (rnea): rel err"), "{message}");
    }
}
