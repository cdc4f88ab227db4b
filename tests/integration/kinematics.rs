//! Kinematics across crates: reference files through dh-model's loader and the test kit's
//! key map.

use test_kit::quantity::{Tol, Via, check_reference};
use test_kit::reference::{CASES_PER_FILE, REFERENCE_FILE_COUNT};

#[test]
fn reference_poses_and_jacobians() {
    for (key, via) in [("J", Via::Jacobian), ("T", Via::Fk)] {
        assert_eq!(check_reference(key, via, Tol::Abs(1e-12)), REFERENCE_FILE_COUNT * CASES_PER_FILE, "{key}");
    }
}
