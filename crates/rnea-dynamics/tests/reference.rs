//! Every quantity of every shared reference file (roboticstoolbox-python 1.5.0 and
//! pinocchio 4.1.0, rotor quantities cross-checked by Lagrange's equations), every case, to
//! 1e-10 on the reference data's relative measure.

use rnea_dynamics::{RneaOptions, aba_supports};
use test_kit::quantity::{Checked, Tol, Via, check_derivative_reference, check_reference, for_each_case, ways};
use test_kit::reference::{
    CASES_PER_FILE, DERIVATIVE_FILE_COUNT, DERIVATIVE_QUANTITIES, REFERENCE_FILE_COUNT, derivative_tolerance,
};

/// Checks each key, computed by its algorithm, in every case of every file.
fn every_case(checks: &[(&str, Via)]) {
    for &(key, via) in checks {
        let compared = check_reference(key, via, Tol::Rel(1e-10));
        assert_eq!(compared, REFERENCE_FILE_COUNT * CASES_PER_FILE, "{key} ({via})");
    }
}

#[test]
fn tau_and_tau_rigid() {
    every_case(&[("tau", Via::Rnea), ("tau_rigid", Via::Rnea)]);
}

#[test]
fn gravity_and_coriolis_torques() {
    every_case(&[("gravity_torque", Via::GravityTorques), ("coriolis_torque", Via::CoriolisTorques)]);
}

#[test]
fn mass_matrices_from_rnea_columns() {
    every_case(&[("M", Via::RneaColumns), ("M_rigid", Via::RneaColumns)]);
}

#[test]
fn mass_matrices_by_crba() {
    every_case(&[("M", Via::Crba), ("M_rigid", Via::Crba)]);
}

#[test]
fn kinetic_energy_where_present() {
    let compared = check_reference("kinetic_energy", Via::KineticEnergy, Tol::Rel(1e-10));
    assert_eq!(compared, 60, "three rotor files of 20 cases");
}

#[test]
fn aba_matches_qdd_fd_and_qdd_fd_rigid() {
    let (mut passed, mut refused) = (0, 0);
    for_each_case(|case, eval| {
        for (opts, key) in [(RneaOptions::RIGID, "qdd_fd_rigid"), (RneaOptions::FULL, "qdd_fd")] {
            match eval.check(case, key, Via::Aba, Tol::Rel(1e-10)) {
                Checked::Passed(_) => passed += 1,
                // ABA refuses only the full rotor model with coupled rotors
                Checked::Unsupported(why) => {
                    assert!(!aba_supports(case.robot, opts), "{}: {why}", case.at(key));
                    refused += 1;
                }
                Checked::Absent => panic!("{}: missing from the reference file", case.at(key)),
            }
        }
    });
    assert_eq!(passed + refused, 2 * REFERENCE_FILE_COUNT * CASES_PER_FILE);
    assert!(passed > 0 && refused > 0, "{passed} {refused}");
}

/// Every key of the derivative reference (`tests/data/reference/derivatives/`) through the
/// test kit's map, relative to the matrix's largest entry; the full-model velocity
/// derivatives are absent in the cases with some q̇_i = 0 (Coulomb friction's kink).
#[test]
fn every_derivative_key_through_the_test_kit() {
    for key in DERIVATIVE_QUANTITIES {
        let via = ways(key)[0];
        let compared = check_derivative_reference(key, via, |r| Tol::RelToMax(derivative_tolerance(r, key)));
        let all = DERIVATIVE_FILE_COUNT * CASES_PER_FILE;
        if key.starts_with("dtau_dqd") || key.starts_with("dqdd_dqd") {
            assert!(compared > all / 2 && compared <= all, "{key}: {compared}");
        } else {
            assert_eq!(compared, all, "{key}");
        }
    }
}
