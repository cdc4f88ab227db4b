//! FK and Jacobian against every shared reference file (roboticstoolbox-python 1.5.0,
//! cross-checked with pinocchio 4.1.0), every case, every entry to 1e-12 absolute.

use test_kit::quantity::{Tol, Via, check_reference};
use test_kit::reference::{CASES_PER_FILE, REFERENCE_FILE_COUNT};

const TOL: Tol = Tol::Abs(1e-12);

#[test]
fn fk_and_jacobian_match_reference_to_1e12() {
    assert_eq!(check_reference("J", Via::Jacobian, TOL), REFERENCE_FILE_COUNT * CASES_PER_FILE);
    assert_eq!(check_reference("T", Via::Fk, TOL), REFERENCE_FILE_COUNT * CASES_PER_FILE);
}
