//! FK and Jacobian against every shared reference file (roboticstoolbox-python 1.5.0,
//! cross-checked with pinocchio 4.1.0).

use dh_model::load_reference;
use kinematics::{KinematicsWorkspace, jacobian};
use linalg::affine_to_rows;

#[test]
fn fk_and_jacobian_match_reference_to_1e12() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference");
    let mut files = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let r = load_reference(&path).unwrap();
        let mut ws = KinematicsWorkspace::new(&r.robot);
        assert_eq!(r.cases.len(), 20);
        for (k, case) in r.cases.iter().enumerate() {
            let j = jacobian(&r.robot, &mut ws, &case.q).unwrap();
            let jref = case.matrix("J").unwrap();
            for (row, jr) in jref.iter().enumerate() {
                for (col, v) in jr.iter().enumerate() {
                    assert!((j[(row, col)] - v).abs() < 1e-12, "{} case {k} J[{row}][{col}]", path.display());
                }
            }
            let t = affine_to_rows(ws.end_effector());
            for (row, tr) in case.matrix("T").unwrap().iter().enumerate() {
                for (col, v) in tr.iter().enumerate() {
                    assert!((t[row][col] - v).abs() < 1e-12, "{} case {k} T[{row}][{col}]", path.display());
                }
            }
        }
        files += 1;
    }
    assert_eq!(files, 8);
}
