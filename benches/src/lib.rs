//! Shared setup of the criterion benchmarks: the robots every group runs on, and random
//! states cycled through so that no benchmark times one memorised input.

use dh_model::Robot;
use test_kit::{SplitMix64, random_configuration, random_vector};

/// Robots of the kinematics and dynamics benchmarks, as in the Pinocchio anchor
/// (`shared/anchors/pinocchio`): puma560, panda and planar chains.
pub const BENCH_ROBOTS: &[&str] = &["puma560", "panda", "planar3", "planar7", "planar20", "planar50", "planar100"];

/// Number of random states cycled through in one benchmark (as the Pinocchio harness: 1000).
pub const STATES: usize = 1000;

/// Random joint states (q, q̇, q̈ or τ) of a robot, seeded.
#[derive(Debug, Clone)]
pub struct States {
    /// Configurations inside the limits.
    pub q: Vec<Vec<f64>>,
    /// Velocities in [−2, 2].
    pub qd: Vec<Vec<f64>>,
    /// Accelerations (or torques) in [−2, 2].
    pub qdd: Vec<Vec<f64>>,
}

/// `STATES` random states of `robot`.
#[must_use]
pub fn states(robot: &Robot, seed: u64) -> States {
    let mut rng = SplitMix64::new(seed);
    let n = robot.dof();
    States {
        q: (0..STATES).map(|_| random_configuration(robot, &mut rng)).collect(),
        qd: (0..STATES).map(|_| random_vector(n, -2.0, 2.0, &mut rng)).collect(),
        qdd: (0..STATES).map(|_| random_vector(n, -2.0, 2.0, &mut rng)).collect(),
    }
}

/// A built-in robot by name.
///
/// # Panics
/// If the name is not a built-in robot (bench setup bug).
#[must_use]
pub fn robot(name: &str) -> Robot {
    Robot::builtin(name).unwrap_or_else(|e| panic!("{e}"))
}

/// One criterion group `group/<robot>` over `robots`: model, states (seed 1) and the
/// workspace `workspace(robot)` built outside the timed loop; each iteration times
/// `call(robot, workspace, states, k)` with state `k` cycled through the random states.
pub fn state_group<W>(
    c: &mut criterion::Criterion,
    group: &str,
    robots: &[&str],
    workspace: impl Fn(&Robot) -> W,
    mut call: impl FnMut(&Robot, &mut W, &States, usize),
) {
    let mut g = c.benchmark_group(group);
    for name in robots {
        let r = robot(name);
        let s = states(&r, 1);
        let mut ws = workspace(&r);
        let mut k = 0;
        g.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                call(&r, &mut ws, &s, k);
            });
        });
    }
    g.finish();
}
