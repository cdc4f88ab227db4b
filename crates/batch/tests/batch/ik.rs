//! One independent IK solve per row, equal to the scalar solver's.

use batch::{BatchError, BatchModel, IkOptions, Target};
use ik_solver::IkSolver;

use crate::support::states;

#[test]
fn every_row_is_the_scalar_solve() {
    for name in ["puma560", "panda", "planar3"] {
        let m = BatchModel::builtin(name).unwrap();
        let robot = m.robot();
        let n = m.dof();
        for rows in [0, 1, 13, 150] {
            let goal = states(robot, rows, 11);
            let start = states(robot, rows, 12);
            let mut t = vec![0.0; rows * 16];
            batch::fk(&m, &goal.q, &mut t).unwrap();
            let targets: Vec<Target> = t
                .chunks(16)
                .map(|p| {
                    let rows4 = [
                        [p[0], p[1], p[2], p[3]],
                        [p[4], p[5], p[6], p[7]],
                        [p[8], p[9], p[10], p[11]],
                        [p[12], p[13], p[14], p[15]],
                    ];
                    let pose = linalg::rows_to_affine(&rows4);
                    if name == "planar3" { Target::position(pose.translation) } else { Target::pose(pose) }
                })
                .collect();
            let opts = IkOptions::default();
            let mut q = vec![f64::NAN; rows * n];
            let status = batch::ik(&m, &targets, &start.q, &opts, &mut q).unwrap();
            assert_eq!(status.len(), rows);
            let mut solver = IkSolver::new(robot, opts).unwrap();
            for row in 0..rows {
                let mut want = start.q[row * n..(row + 1) * n].to_vec();
                let outcome = solver.solve_in_place(robot, &targets[row], &mut want, None).unwrap();
                assert_eq!(status[row], outcome, "{name} row {row}");
                assert_eq!(&q[row * n..(row + 1) * n], &want[..], "{name} row {row}");
            }
            if rows == 150 {
                let converged = status.iter().filter(|s| s.converged()).count();
                assert!(converged > 100, "{name}: {converged} of 150 reachable targets solved");
            }
        }
    }
}

#[test]
fn bad_targets_and_options_are_errors() {
    let m = BatchModel::builtin("puma560").unwrap();
    let n = m.dof();
    let q0 = vec![0.1; 3 * n];
    let mut q = vec![0.0; 3 * n];
    let good = Target::position(linalg::DVec3::new(0.3, 0.2, 0.1));
    let bad = Target::position(linalg::DVec3::new(0.3, f64::NAN, 0.1));
    let e = batch::ik(&m, &[good, good, bad], &q0, &IkOptions::default(), &mut q).unwrap_err();
    assert!(matches!(e, BatchError::Target { row: 2, .. }), "{e:?}");
    let e = batch::ik(&m, &[good, good], &q0, &IkOptions::default(), &mut q).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "targets", got: 2, rows: Some(3), width: 1 }), "{e:?}");
    let e = batch::ik(&m, &[good; 3], &q0, &IkOptions::seed(), &mut q).unwrap_err();
    assert!(matches!(e, BatchError::Options(_)), "{e:?}");
    let mut q0_bad = q0.clone();
    q0_bad[n + 1] = f64::NAN;
    let e = batch::ik(&m, &[good; 3], &q0_bad, &IkOptions::default(), &mut q).unwrap_err();
    assert_eq!(e.row(), Some(1));
}
