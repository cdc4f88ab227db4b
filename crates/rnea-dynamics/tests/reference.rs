//! Every quantity of every shared reference file (roboticstoolbox-python 1.5.0 and
//! pinocchio 4.1.0, rotor quantities cross-checked by Lagrange's equations), every case, to
//! 1e-10 on the reference data's relative measure.

use test_kit::quantity::{Tol, Via, check_reference};
use test_kit::reference::{CASES_PER_FILE, REFERENCE_FILE_COUNT};

const TOL: Tol = Tol::Rel(1e-10);
/// Every case of every file.
const ALL: usize = REFERENCE_FILE_COUNT * CASES_PER_FILE;

#[test]
fn tau_and_tau_rigid() {
    assert_eq!(check_reference("tau", Via::Rnea, TOL), ALL);
    assert_eq!(check_reference("tau_rigid", Via::Rnea, TOL), ALL);
}

#[test]
fn gravity_and_coriolis_torques() {
    assert_eq!(check_reference("gravity_torque", Via::GravityTorques, TOL), ALL);
    assert_eq!(check_reference("coriolis_torque", Via::CoriolisTorques, TOL), ALL);
}

#[test]
fn mass_matrices_from_rnea_columns() {
    assert_eq!(check_reference("M", Via::RneaColumns, TOL), ALL);
    assert_eq!(check_reference("M_rigid", Via::RneaColumns, TOL), ALL);
}

#[test]
fn mass_matrices_by_crba() {
    assert_eq!(check_reference("M", Via::Crba, TOL), ALL);
    assert_eq!(check_reference("M_rigid", Via::Crba, TOL), ALL);
}

#[test]
fn kinetic_energy_where_present() {
    assert_eq!(check_reference("kinetic_energy", Via::KineticEnergy, TOL), 60, "three rotor files of 20 cases");
}
