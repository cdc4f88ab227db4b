//! Inverse kinematics across crates: reference poses (computed by roboticstoolbox-python, not
//! by our FK) solved to 1e-9, robots built from the seed's DH matrix form, trajectories
//! replayed through the kinematics crate.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use dh_model::{Convention, Robot};
use ik_solver::{IkError, IkOptions, IkSolver, IkStatus, Target, TaskMask, Tolerance};
use kinematics::{KinematicsWorkspace, end_effector_pose, forward_kinematics};
use linalg::{DAffine3, DVec3, rows_to_affine, so3_log};
use test_kit::reference::reference_data;
use test_kit::{RandomRobotOptions, SplitMix64, random_configuration, random_robot};

fn pose_distance(a: &DAffine3, b: &DAffine3) -> (f64, f64) {
    ((a.translation - b.translation).length(), so3_log(&(a.matrix3 * b.matrix3.transpose())).length())
}

fn reference_pose(rows: &[Vec<f64>]) -> DAffine3 {
    let mut m = [[0.0; 4]; 4];
    for (r, row) in rows.iter().enumerate() {
        m[r].copy_from_slice(row);
    }
    rows_to_affine(&m)
}

#[test]
fn reference_poses_are_solved_to_1e9() {
    for reference in reference_data() {
        let robot = reference.robot();
        let mut in_limits = IkSolver::new(robot, IkOptions::precise()).unwrap();
        let mut free = IkSolver::new(robot, IkOptions::precise().with_limits(false)).unwrap();
        for case in reference.cases() {
            let at = case.at("T");
            let goal = reference_pose(case.data.matrix("T").unwrap());
            // case 0 (q = 0) may lie outside the limits, and then so may every pose like it
            let limited = robot.within_limits(&case.data.q);
            let solver = if limited { &mut in_limits } else { &mut free };
            // planar arms reach planar poses only: control x, y and the rotation about z
            let target = if robot.name().starts_with("planar") || robot.name().starts_with("pendulum") {
                Target::masked(goal, TaskMask::PLANAR)
            } else {
                Target::pose(goal)
            };
            let res = solver.solve(robot, &target, &vec![0.1; robot.dof()]).unwrap();
            assert!(res.converged(), "{at}: {:?}", res.status);
            if limited {
                assert!(robot.within_limits(&res.q), "{at}: outside the limits");
            }
            let (dp, dr) = pose_distance(&end_effector_pose(robot, &res.q).unwrap(), &goal);
            assert!(dp < 1e-9 && dr < 1e-9, "{at}: {dp} m, {dr} rad from the reference pose");
        }
    }
}

#[test]
fn seed_three_link_arm_from_its_dh_matrix() {
    // the seed's table: three links of 1 m, [theta d a alpha sigma] rows
    let arm = Robot::from_dh_matrix(&[[0.0, 0.0, 1.0, 0.0, 0.0]; 3], Convention::Standard).unwrap();
    let builtin = Robot::builtin("planar3").unwrap();
    let target = Target::planar(2.0, 2.0, FRAC_PI_2);
    let q_des = [0.0, FRAC_PI_2, 0.0];
    for mq in [false, true] {
        let mut a = IkSolver::new(&arm, IkOptions::seed().with_secondary_goal(mq)).unwrap();
        let mut b = IkSolver::new(&builtin, IkOptions::seed().with_secondary_goal(mq)).unwrap();
        let ra = a.solve_with_secondary(&arm, &target, &[0.0; 3], &q_des).unwrap();
        let rb = b.solve_with_secondary(&builtin, &target, &[0.0; 3], &q_des).unwrap();
        assert!(ra.converged());
        // same kinematics, same iterates: masses and gravity play no part in IK
        assert_eq!(ra.q, rb.q);
        assert_eq!(ra.trajectory, rb.trajectory);
    }
}

#[test]
fn trajectory_replays_through_forward_kinematics() {
    let robot = Robot::builtin("planar20").unwrap();
    let mut solver = IkSolver::new(&robot, IkOptions::seed()).unwrap();
    let mut q_des = vec![0.0; 20];
    q_des[0] = std::f64::consts::PI;
    let res = solver.solve_with_secondary(&robot, &Target::planar(0.0, 10.0, -FRAC_PI_4), &[0.0; 20], &q_des).unwrap();
    let traj = res.trajectory.unwrap();
    let mut ws = KinematicsWorkspace::new(&robot);
    let goal = DVec3::new(0.0, 10.0, 0.0);
    let distances: Vec<f64> =
        traj.rows().map(|q| (forward_kinematics(&robot, &mut ws, q).unwrap().translation - goal).length()).collect();
    // the end effector approaches the target along the recorded path: 5 % of the error per step
    assert!(distances[0] > 20.0);
    assert!(distances.windows(2).all(|w| w[1] < w[0]), "the distance to the target never grows");
    assert!(*distances.last().unwrap() < 0.5);
    // every row is a planar configuration of the arm: the arm stays in the plane z = 0
    for q in traj.rows() {
        assert!(forward_kinematics(&robot, &mut ws, q).unwrap().translation.z.abs() < 1e-12);
    }
}

#[test]
fn unreachable_and_invalid_targets() {
    let panda = Robot::builtin("panda").unwrap();
    let mut solver = IkSolver::new(&panda, IkOptions::default().with_max_restarts(2)).unwrap();
    // 2 m straight up is beyond the panda's reach (its stretched arm is about 1.3 m tall)
    let res = solver.solve(&panda, &Target::position(DVec3::new(0.0, 0.0, 2.0)), &[0.0; 7]).unwrap();
    assert!(matches!(res.status, IkStatus::Stalled { .. } | IkStatus::IterationLimit { .. }), "{:?}", res.status);
    assert!(panda.within_limits(&res.q));
    let reach = end_effector_pose(&panda, &res.q).unwrap().translation;
    assert!(((reach - DVec3::new(0.0, 0.0, 2.0)).length() - res.error.norm).abs() < 1e-12);
    assert!(res.error.norm > 0.5);
    let nan = Target::pose(DAffine3::from_translation(DVec3::new(0.3, f64::NAN, 0.5)));
    assert!(matches!(solver.solve(&panda, &nan, &[0.0; 7]), Err(IkError::NonFiniteTarget { .. })));
    // a tolerance the seed's DLS cannot meet in a few iterations ends with the limit status
    let mut seed =
        IkSolver::new(&panda, IkOptions::seed().with_tolerance(Tolerance::ErrorNorm(1e-9)).with_max_iterations(20))
            .unwrap();
    let goal = end_effector_pose(&panda, &[0.1, 0.2, 0.0, -1.5, 0.0, 1.5, 0.3]).unwrap();
    let res = seed.solve(&panda, &Target::pose(goal), &[0.0, 0.0, 0.0, -1.4, 0.0, 1.4, 0.0]).unwrap();
    assert!(matches!(res.status, IkStatus::IterationLimit { .. }), "{:?}", res.status);
    assert_eq!(res.iterations, 20);
}

#[test]
fn random_robots_with_prismatic_joints_base_and_tool() {
    // random 6- and 7-joint DH robots (both conventions, prismatic joints, offsets, base and tool
    // transforms, limits): every FK pose of an in-limit configuration is reached inside the limits
    let mut solved = 0;
    let mut total = 0;
    for seed in 0..24u64 {
        let convention = if seed % 2 == 0 { Convention::Standard } else { Convention::Modified };
        let opts = RandomRobotOptions { convention, ..Default::default() };
        let robot = random_robot(seed, 6 + (seed % 2) as usize, opts);
        let mut rng = SplitMix64::new(seed);
        let mut solver = IkSolver::new(&robot, IkOptions::precise()).unwrap();
        for _ in 0..5 {
            let goal = end_effector_pose(&robot, &random_configuration(&robot, &mut rng)).unwrap();
            let start = random_configuration(&robot, &mut rng);
            let res = solver.solve(&robot, &Target::pose(goal), &start).unwrap();
            total += 1;
            assert!(robot.within_limits(&res.q));
            let (dp, dr) = pose_distance(&end_effector_pose(&robot, &res.q).unwrap(), &goal);
            assert!((dp - res.error.position).abs() < 1e-12 && (dr - res.error.orientation).abs() < 1e-12);
            if res.converged() {
                assert!(dp < 1e-9 && dr < 1e-9);
                solved += 1;
            }
        }
    }
    assert!(solved * 100 >= total * 95, "only {solved} of {total} random-robot targets solved");
}
