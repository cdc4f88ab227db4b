//! Kinematics across crates: reference files through dh-model's loader.

use dh_model::load_reference;
use kinematics::{KinematicsWorkspace, jacobian};
use serialink_tests::{max_abs_diff, reference_files};

#[test]
fn reference_poses_and_jacobians() {
    for path in reference_files() {
        let r = load_reference(&path).unwrap();
        let mut ws = KinematicsWorkspace::new(&r.robot);
        for case in &r.cases {
            let j = jacobian(&r.robot, &mut ws, &case.q).unwrap();
            let flat: Vec<f64> =
                (0..6).flat_map(|row| (0..r.robot.dof()).map(move |c| (row, c))).map(|(row, c)| j[(row, c)]).collect();
            let want: Vec<f64> = case.matrix("J").unwrap().iter().flatten().copied().collect();
            assert!(max_abs_diff(&flat, &want) < 1e-12, "{}", path.display());
        }
    }
}
