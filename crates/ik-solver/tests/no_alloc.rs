//! The iterations allocate nothing: `solve_in_place` on a built solver makes no heap
//! allocation (counted per thread by a global allocator: the solve runs on the test's thread).

use dh_model::Robot;
use ik_solver::{IkOptions, IkSolver, Target};
use kinematics::end_effector_pose;
use test_kit::{CountingAllocator, SplitMix64, count_allocations, random_configuration};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn solve_in_place_does_not_allocate() {
    for (name, options) in [
        ("puma560", IkOptions::default()),
        ("panda", IkOptions::precise()),
        ("planar20", IkOptions::seed().with_trajectory(false)),
    ] {
        let robot = Robot::builtin(name).unwrap();
        let mut rng = SplitMix64::new(3);
        let cases: Vec<(Target, Vec<f64>, Vec<f64>)> = (0..50)
            .map(|_| {
                let goal = end_effector_pose(&robot, &random_configuration(&robot, &mut rng)).unwrap();
                let start = random_configuration(&robot, &mut rng);
                let q_des = random_configuration(&robot, &mut rng);
                let target = if name == "planar20" {
                    Target::planar(goal.translation.x, goal.translation.y, 0.3)
                } else {
                    Target::pose(goal)
                };
                (target, start, q_des)
            })
            .collect();
        let mut solver = IkSolver::new(&robot, options).unwrap();
        let mut q = vec![0.0; robot.dof()];
        let (converged, n) = count_allocations(|| {
            let mut converged = 0;
            for (target, start, q_des) in &cases {
                q.copy_from_slice(start);
                let out = solver.solve_in_place(&robot, target, &mut q, Some(q_des)).unwrap();
                converged += usize::from(out.converged());
            }
            converged
        });
        // the solver runs on this thread; the harness's own threads (timers, output capture) may
        // allocate meanwhile, which made a process-wide count flaky
        assert_eq!(n.this_thread, 0, "{name}: {n:?} in 50 solves");
        assert!(converged > 40, "{name}: only {converged} of 50 converged");
    }
}
