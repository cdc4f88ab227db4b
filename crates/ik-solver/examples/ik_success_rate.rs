//! Success rate and time per solve over random reachable 6-D targets.
//!
//! Targets are the FK of random in-limit configurations; starts are random in-limit
//! configurations; tolerance 1e-6 m and 1e-6 rad; a solve succeeds when it converges, its
//! solution lies inside the joint limits and its FK matches the target.
//!
//! `cargo run --release -p ik-solver --example ik_success_rate [-- COUNT [ROBOT...]]`
//! (default 10000 targets, puma560 and panda). Wall-clock times are noisy on a shared machine.

use std::time::Instant;

use dh_model::Robot;
use ik_solver::{IkOptions, IkSolver, Target};
use kinematics::end_effector_pose;
use test_kit::{SplitMix64, random_configuration};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let count: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(10_000);
    let mut robots: Vec<String> = args.collect();
    if robots.is_empty() {
        robots = vec!["puma560".into(), "panda".into()];
    }
    println!("{count} random reachable 6-D targets per robot, tolerance 1e-6 m / 1e-6 rad, limits respected");
    println!(
        "{:<10} {:>9} {:>10} {:>10} {:>10} {:>9} {:>9}",
        "robot", "success", "median", "p90", "p99", "mean it", "restarts"
    );
    for name in &robots {
        let robot = Robot::builtin(name)?;
        let mut rng = SplitMix64::new(2024);
        let cases: Vec<(Target, Vec<f64>)> = (0..count)
            .map(|_| {
                let goal = random_configuration(&robot, &mut rng);
                let start = random_configuration(&robot, &mut rng);
                (Target::pose(end_effector_pose(&robot, &goal).expect("valid q")), start)
            })
            .collect();
        let mut solver = IkSolver::new(&robot, IkOptions::default())?;
        let mut q = vec![0.0; robot.dof()];
        let mut times = Vec::with_capacity(count);
        let (mut ok, mut iterations, mut restarts) = (0usize, 0usize, 0usize);
        for (target, start) in &cases {
            q.copy_from_slice(start);
            let t0 = Instant::now();
            let out = solver.solve_in_place(&robot, target, &mut q, None)?;
            times.push(t0.elapsed().as_secs_f64() * 1e6);
            iterations += out.iterations;
            restarts += out.restarts;
            let Target::Pose(goal) = target else { unreachable!() };
            let pose = end_effector_pose(&robot, &q)?;
            let dp = (pose.translation - goal.translation).length();
            let dr = linalg::so3_log(&(goal.matrix3 * pose.matrix3.transpose())).length();
            if out.converged() && robot.within_limits(&q) && dp < 1e-6 && dr < 1e-6 {
                ok += 1;
            }
        }
        times.sort_by(f64::total_cmp);
        let pct = |p: f64| times[((times.len() as f64 * p) as usize).min(times.len() - 1)];
        println!(
            "{:<10} {:>8.2}% {:>8.1}µs {:>8.1}µs {:>8.1}µs {:>9.1} {:>9.3}",
            name,
            100.0 * ok as f64 / count as f64,
            pct(0.5),
            pct(0.9),
            pct(0.99),
            iterations as f64 / count as f64,
            restarts as f64 / count as f64
        );
    }
    Ok(())
}
