//! A fixed workload for instruction counts of FK and the Jacobian (deterministic under
//! `valgrind --tool=callgrind`): 10,000 calls cycling through 1000 seeded configurations.
//!
//! ```text
//! cargo build --release --example jacobian_count -p kinematics
//! valgrind --tool=callgrind --toggle-collect='*workload*' \
//!     target/release/examples/jacobian_count jacobian puma560
//! ```
//! First argument `jacobian` (default) or `fk`; second the built-in robot (default puma560).

use dh_model::Robot;
use kinematics::{KinematicsWorkspace, forward_kinematics_unchecked, jacobian_unchecked};
use std::hint::black_box;
use test_kit::SplitMix64;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let what = args.first().map_or("jacobian", String::as_str);
    let robot = Robot::builtin(args.get(1).map_or("puma560", String::as_str))?;
    let mut rng = SplitMix64::new(1);
    let qs: Vec<Vec<f64>> = (0..1000)
        .map(|_| (0..robot.dof()).map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)).collect())
        .collect();
    let mut ws = KinematicsWorkspace::new(&robot);
    let sum = workload(&robot, &mut ws, &qs, what == "fk");
    println!("{what} {} × 10000: checksum {sum:.12e}", robot.name());
    Ok(())
}

/// The measured loop, not inlined so that `--toggle-collect='*workload*'` isolates it.
#[inline(never)]
fn workload(robot: &Robot, ws: &mut KinematicsWorkspace, qs: &[Vec<f64>], fk_only: bool) -> f64 {
    let mut sum = 0.0;
    for k in 0..10_000 {
        let q = black_box(&qs[k % qs.len()]);
        // opaque robot and workspace: nothing robot-dependent is hoisted out of the loop,
        // as in a caller that computes one Jacobian at a time
        let (robot, ws) = (black_box(robot), black_box(&mut *ws));
        if fk_only {
            forward_kinematics_unchecked(robot, ws, q);
            sum += black_box(ws.end_effector()).translation.x;
        } else {
            jacobian_unchecked(robot, ws, q);
            sum += black_box(ws.jacobian())[(0, 0)];
        }
    }
    sum
}
