//! FK and the Jacobians never allocate once the workspace is built: a counting global
//! allocator (this test binary holds a single test, so no other thread allocates meanwhile).

use dh_model::{Convention, Robot};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian, jacobian_ee};
use test_kit::{CountingAllocator, RandomRobotOptions, count_allocations, random_robot};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn fk_and_jacobians_do_not_allocate() {
    let mut robots: Vec<Robot> =
        ["puma560", "panda", "stanford", "planar100"].map(|n| Robot::builtin(n).unwrap()).into();
    robots.push(random_robot(3, 9, RandomRobotOptions { convention: Convention::Modified, ..Default::default() }));
    for robot in &robots {
        let mut ws = KinematicsWorkspace::new(robot);
        // angles near multiples of π/2 take the exact path of the sine/cosine too
        let qs: Vec<Vec<f64>> = [0.3, std::f64::consts::FRAC_PI_2, -3.0, 1e6]
            .iter()
            .map(|&x| (0..robot.dof()).map(|i| x + 0.01 * i as f64).collect())
            .collect();
        let ((), n) = count_allocations(|| {
            for q in &qs {
                forward_kinematics(robot, &mut ws, q).unwrap();
                jacobian(robot, &mut ws, q).unwrap();
                jacobian_ee(robot, &mut ws, q).unwrap();
            }
        });
        assert_eq!(n.this_thread, 0, "{}: {n:?}", robot.name());
    }
}
