//! Cross-checks of FK and the Jacobian on random robots: finite differences, standard vs
//! modified DH, the end-effector-frame Jacobian, and the input errors.

use dh_model::{Convention, Robot, RobotSpec};
use kinematics::{KinematicsError, KinematicsWorkspace, end_effector_pose, forward_kinematics, jacobian, jacobian_ee};
use linalg::{DAffine3, DVec3, InputError, affine_to_rows, so3_log};
use test_kit::{RandomRobotOptions, SplitMix64, random_configuration, random_robot, random_robot_spec};

fn options(convention: Convention) -> RandomRobotOptions {
    RandomRobotOptions { convention, prismatic_probability: 0.4, base_and_tool: true, ..Default::default() }
}

/// Random robots of both conventions, 1 to 9 joints, mixed joint types, base and tool.
fn robots() -> impl Iterator<Item = (u64, Robot)> {
    (0..40u64).map(|seed| {
        let conv = if seed % 2 == 0 { Convention::Standard } else { Convention::Modified };
        (seed, random_robot(seed, 1 + (seed as usize * 7) % 9, options(conv)))
    })
}

fn pose(robot: &Robot, ws: &mut KinematicsWorkspace, q: &[f64]) -> DAffine3 {
    *forward_kinematics(robot, ws, q).unwrap()
}

#[test]
fn jacobian_matches_central_differences_of_fk() {
    let h = 1e-6;
    let mut checked_prismatic = 0;
    for (seed, robot) in robots() {
        let mut rng = SplitMix64::new(seed + 1000);
        let mut ws = KinematicsWorkspace::new(&robot);
        for _ in 0..5 {
            let q = random_configuration(&robot, &mut rng);
            let j = jacobian(&robot, &mut ws, &q).unwrap().to_owned();
            for i in 0..robot.dof() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[i] += h;
                qm[i] -= h;
                let (tp, tm) = (pose(&robot, &mut ws, &qp), pose(&robot, &mut ws, &qm));
                let v = (tp.translation - tm.translation) / (2.0 * h);
                // R(q + h) ≈ exp([ω]·2h)·R(q − h): ω from the log of the relative rotation
                let w = so3_log(&(tp.matrix3 * tm.matrix3.transpose())) / (2.0 * h);
                let jv = DVec3::new(j[(0, i)], j[(1, i)], j[(2, i)]);
                let jw = DVec3::new(j[(3, i)], j[(4, i)], j[(5, i)]);
                assert!((v - jv).length() < 1e-7, "seed {seed} joint {i}: linear {v} vs {jv}");
                assert!((w - jw).length() < 1e-7, "seed {seed} joint {i}: angular {w} vs {jw}");
                if !robot.joints()[i].is_revolute() {
                    assert_eq!(jw, DVec3::ZERO);
                    checked_prismatic += 1;
                }
            }
        }
    }
    assert!(checked_prismatic > 20, "the random robots must include prismatic joints");
}

/// The same arm in modified DH: joint i takes a_{i−1}, α_{i−1} of the standard table
/// (a_0 = α_0 = 0), and the tool gets Tx(a_n)·Rx(α_n) in front.
fn to_modified(standard: &RobotSpec) -> RobotSpec {
    let mut m = standard.clone();
    m.convention = Convention::Modified;
    let n = standard.joints.len();
    for i in 0..n {
        let (a, alpha) = if i == 0 { (0.0, 0.0) } else { (standard.joints[i - 1].a, standard.joints[i - 1].alpha) };
        m.joints[i].a = a;
        m.joints[i].alpha = alpha;
    }
    let last = &standard.joints[n - 1];
    let tool = Robot::new(standard).unwrap().tool().to_owned();
    let tool = DAffine3::from_translation(DVec3::new(last.a, 0.0, 0.0)) * DAffine3::from_rotation_x(last.alpha) * tool;
    m.tool = Some(affine_to_rows(&tool).iter().map(|r| r.to_vec()).collect());
    m
}

#[test]
fn standard_and_modified_dh_of_the_same_arm_agree() {
    let mut arms = vec![dh_model::Robot::builtin("puma560").unwrap().to_spec()];
    arms.extend((0..30).map(|seed| random_robot_spec(seed, 1 + seed as usize % 8, options(Convention::Standard))));
    for (k, spec) in arms.iter().enumerate() {
        let std_robot = Robot::new(spec).unwrap();
        let mod_robot = Robot::new(&to_modified(spec)).unwrap();
        assert_eq!(mod_robot.convention(), Convention::Modified);
        let (mut ws_s, mut ws_m) = (KinematicsWorkspace::new(&std_robot), KinematicsWorkspace::new(&mod_robot));
        let mut rng = SplitMix64::new(k as u64);
        for _ in 0..10 {
            let q = random_configuration(&std_robot, &mut rng);
            let ts = affine_to_rows(&pose(&std_robot, &mut ws_s, &q));
            let tm = affine_to_rows(&pose(&mod_robot, &mut ws_m, &q));
            for r in 0..4 {
                for c in 0..4 {
                    assert!((ts[r][c] - tm[r][c]).abs() < 1e-12, "arm {k}: T[{r}][{c}] {} vs {}", ts[r][c], tm[r][c]);
                }
            }
            // same motion, so the same Jacobian
            let js = jacobian(&std_robot, &mut ws_s, &q).unwrap().to_owned();
            let jm = jacobian(&mod_robot, &mut ws_m, &q).unwrap();
            for r in 0..6 {
                for c in 0..std_robot.dof() {
                    assert!((js[(r, c)] - jm[(r, c)]).abs() < 1e-12, "arm {k}: J[{r}][{c}]");
                }
            }
        }
    }
}

#[test]
fn end_effector_jacobian_is_the_rotated_world_jacobian() {
    for (seed, robot) in robots() {
        let mut ws = KinematicsWorkspace::new(&robot);
        let q = random_configuration(&robot, &mut SplitMix64::new(seed));
        let je = jacobian_ee(&robot, &mut ws, &q).unwrap().to_owned();
        let r = ws.end_effector().matrix3;
        let jw = ws.jacobian();
        for i in 0..robot.dof() {
            let v = r * DVec3::new(je[(0, i)], je[(1, i)], je[(2, i)]);
            let w = r * DVec3::new(je[(3, i)], je[(4, i)], je[(5, i)]);
            let (v0, w0) =
                (DVec3::new(jw[(0, i)], jw[(1, i)], jw[(2, i)]), DVec3::new(jw[(3, i)], jw[(4, i)], jw[(5, i)]));
            assert!((v - v0).length() < 1e-12 && (w - w0).length() < 1e-12, "seed {seed} column {i}");
        }
        assert_eq!(ws.jacobian_ee().ncols(), robot.dof());
    }
}

#[test]
fn frames_and_axes_are_consistent() {
    for (seed, robot) in robots() {
        let mut ws = KinematicsWorkspace::new(&robot);
        let q = random_configuration(&robot, &mut SplitMix64::new(seed + 7));
        let ee = pose(&robot, &mut ws, &q);
        let n = robot.dof();
        assert_eq!(ws.frames().len(), n + 1);
        assert_eq!(ws.frame(0), robot.base());
        assert!((*ws.frame(n) * *robot.tool()).abs_diff_eq(ee, 1e-15));
        assert_eq!(end_effector_pose(&robot, &q).unwrap(), ee);
        for i in 0..n {
            // standard: joint i moves about z_{i−1}; modified: about z_i
            let f = if robot.convention() == Convention::Standard { ws.frame(i) } else { ws.frame(i + 1) };
            assert_eq!(ws.joint_axes()[i], f.matrix3.z_axis);
            assert_eq!(ws.joint_points()[i], f.translation);
        }
        // every frame is a rigid transform
        for f in ws.frames() {
            let e = (f.matrix3.transpose() * f.matrix3 - linalg::DMat3::IDENTITY).abs();
            assert!(e.to_cols_array().iter().all(|x| *x < 1e-13), "seed {seed}");
        }
    }
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let puma = Robot::builtin("puma560").unwrap();
    let mut ws = KinematicsWorkspace::new(&puma);
    let short = [0.0; 5];
    let long = [0.0; 7];
    let mut nan = [0.1; 6];
    nan[3] = f64::NAN;
    let mut inf = [0.1; 6];
    inf[0] = f64::NEG_INFINITY;
    let wrong_len = |got| KinematicsError::Input(InputError::DimensionMismatch { what: "q", expected: 6, got });
    assert_eq!(forward_kinematics(&puma, &mut ws, &short).unwrap_err(), wrong_len(5));
    assert_eq!(jacobian(&puma, &mut ws, &long).unwrap_err(), wrong_len(7));
    assert_eq!(jacobian_ee(&puma, &mut ws, &[]).unwrap_err(), wrong_len(0));
    assert_eq!(end_effector_pose(&puma, &short).unwrap_err(), wrong_len(5));
    for (q, index) in [(&nan, 3), (&inf, 0)] {
        for e in [
            forward_kinematics(&puma, &mut ws, q).map(|_| ()).unwrap_err(),
            jacobian(&puma, &mut ws, q).map(|_| ()).unwrap_err(),
            jacobian_ee(&puma, &mut ws, q).map(|_| ()).unwrap_err(),
            end_effector_pose(&puma, q).map(|_| ()).unwrap_err(),
        ] {
            assert!(
                matches!(e, KinematicsError::Input(InputError::NonFinite { what: "q", index: i, .. }) if i == index),
                "{e:?}"
            );
        }
    }
    let e = forward_kinematics(&puma, &mut ws, &short).unwrap_err();
    assert_eq!(e.to_string(), "`q` has length 5, expected 6 (the robot's number of joints)");
    // a workspace built for another robot size
    let panda = Robot::builtin("panda").unwrap();
    let e = forward_kinematics(&panda, &mut ws, &[0.0; 7]).unwrap_err();
    assert_eq!(e, KinematicsError::Input(InputError::WorkspaceMismatch { workspace: 6, robot: 7 }));
    assert!(jacobian(&panda, &mut ws, &[0.0; 7]).is_err());
    assert!(jacobian_ee(&panda, &mut ws, &[0.0; 7]).is_err());
    assert_eq!(e.to_string(), "workspace built for 6 joints, robot has 7");
    // the workspace still works after the errors
    assert!(jacobian(&puma, &mut ws, &[0.0; 6]).is_ok());
}
