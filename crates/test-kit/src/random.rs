//! Seeded random robots, configurations and vectors for property tests and cross-checks.
//!
//! Drawn from [`SplitMix64`] (linalg's, which ik-solver's restarts use too), so that every
//! crate's tests and `cargo xtask validate` draw the same robots from the same seed without a
//! random-number dependency. A robot's draws depend only on its seed, the joint count and the
//! options.

use dh_model::{Convention, CoulombSpec, JointSpec, JointType, Robot, RobotSpec, RotorModel};
pub use linalg::SplitMix64;

/// What [`random_robot`] may put in a robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomRobotOptions {
    /// DH convention.
    pub convention: Convention,
    /// Probability of a prismatic joint.
    pub prismatic_probability: f64,
    /// Add rotors (inertia, mass, gear ratio), friction.
    pub drives: bool,
    /// Rotor model when `drives` is set.
    pub rotor_model: RotorModel,
    /// Random base and tool transforms.
    pub base_and_tool: bool,
}

impl Default for RandomRobotOptions {
    fn default() -> Self {
        Self {
            convention: Convention::Standard,
            prismatic_probability: 0.3,
            drives: false,
            rotor_model: RotorModel::Reflected,
            base_and_tool: true,
        }
    }
}

impl RandomRobotOptions {
    /// Everything the dynamics model: the convention (`modified`), prismatic joints
    /// (probability 0.35), drives (rotors and friction) in the reflected or the full rotor
    /// model (`full`), a random base and tool.
    #[must_use]
    pub fn dynamics(modified: bool, drives: bool, full: bool) -> Self {
        Self {
            convention: if modified { Convention::Modified } else { Convention::Standard },
            prismatic_probability: 0.35,
            drives,
            rotor_model: if full { RotorModel::Full } else { RotorModel::Reflected },
            base_and_tool: true,
        }
    }
}

/// `count` random robots of every kind the dynamics model, seed k of 1 + k mod 8 joints:
/// [`RandomRobotOptions::dynamics`] with the modified convention for odd seeds, drives unless
/// k mod 3 = 0, the full rotor model for k mod 4 < 2.
#[must_use]
pub fn random_robots(count: u64) -> Vec<Robot> {
    (0..count)
        .map(|seed| {
            let opts = RandomRobotOptions::dynamics(seed % 2 == 1, seed % 3 != 0, seed % 4 < 2);
            random_robot(seed, 1 + (seed as usize % 8), opts)
        })
        .collect()
}

fn random_rotation_rows(rng: &mut SplitMix64) -> [[f64; 3]; 3] {
    let axis = linalg::DVec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    let axis = if axis.length() < 1e-3 { linalg::DVec3::Z } else { axis.normalize() };
    let r = linalg::DMat3::from_axis_angle(axis, rng.uniform(-3.0, 3.0));
    linalg::mat3_to_rows(&r)
}

fn random_transform(rng: &mut SplitMix64) -> Vec<Vec<f64>> {
    let r = random_rotation_rows(rng);
    let mut rows: Vec<Vec<f64>> = r.iter().map(|row| row.to_vec()).collect();
    for row in &mut rows {
        row.push(rng.uniform(-0.5, 0.5));
    }
    rows.push(vec![0.0, 0.0, 0.0, 1.0]);
    rows
}

/// A random n-joint robot with off-diagonal, physically valid inertias (positive definite,
/// triangle inequality satisfied), random DH parameters and joint types, limits, offsets.
#[must_use]
pub fn random_robot_spec(seed: u64, n: usize, opts: RandomRobotOptions) -> RobotSpec {
    let mut rng = SplitMix64::new(seed);
    let joints = (0..n)
        .map(|i| {
            let prismatic = rng.unit() < opts.prismatic_probability;
            let (a, alpha) = (rng.uniform(-0.6, 0.6), rng.uniform(-3.1, 3.1));
            let mut j = if prismatic {
                JointSpec::prismatic(a, alpha, rng.uniform(-3.1, 3.1)).with_limits(0.0, 0.8)
            } else {
                JointSpec::revolute(a, alpha, rng.uniform(-0.5, 0.5)).with_limits(-2.8, 2.8)
            };
            j.offset = rng.uniform(-0.5, 0.5);
            // inertia R·diag(p)·Rᵀ with p satisfying the triangle inequality
            let p = [rng.uniform(0.02, 0.5), rng.uniform(0.02, 0.5), 0.0];
            let p = [p[0], p[1], rng.uniform((p[0] - p[1]).abs() + 0.01, p[0] + p[1])];
            let r = random_rotation_rows(&mut rng);
            let mut inertia = [[0.0; 3]; 3];
            for a in 0..3 {
                for b in 0..3 {
                    inertia[a][b] = (0..3).map(|k| r[a][k] * p[k] * r[b][k]).sum();
                }
            }
            for a in 0..3 {
                for b in 0..a {
                    inertia[a][b] = inertia[b][a];
                }
            }
            let com = [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)];
            j = j.with_inertia(rng.uniform(0.5, 5.0), com, inertia);
            if opts.drives {
                j.motor_inertia = rng.uniform(1e-5, 1e-3);
                j.motor_mass = rng.uniform(0.1, 1.0);
                j.gear_ratio = rng.uniform(20.0, 100.0) * if rng.unit() < 0.3 { -1.0 } else { 1.0 };
                j.viscous = rng.uniform(0.0, 1e-4);
                j.coulomb = CoulombSpec::Pair(vec![rng.uniform(0.0, 0.01), -rng.uniform(0.0, 0.01)]);
                j.link_viscous = rng.uniform(0.0, 0.1);
                j.link_coulomb = CoulombSpec::Symmetric(rng.uniform(0.0, 0.3));
            }
            j.name = Some(format!("{}{}", if prismatic { "d" } else { "q" }, i + 1));
            j
        })
        .collect();
    let mut spec = RobotSpec::new(format!("random-{seed}"), opts.convention, joints);
    spec.gravity = vec![rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), -9.81];
    if opts.drives {
        spec.rotor_model = opts.rotor_model;
    }
    if opts.base_and_tool {
        spec.base = Some(random_transform(&mut rng));
        spec.tool = Some(random_transform(&mut rng));
    }
    spec
}

/// [`random_robot_spec`], validated.
///
/// # Panics
/// Never: the generated specs are valid by construction (a failure is a bug in this module).
#[must_use]
pub fn random_robot(seed: u64, n: usize, opts: RandomRobotOptions) -> Robot {
    Robot::new(&random_robot_spec(seed, n, opts)).expect("random robots are valid by construction")
}

/// A random configuration inside the joint limits (revolute joints without limits:
/// [−π, π]; prismatic joints without limits: [0, 1]).
#[must_use]
pub fn random_configuration(robot: &Robot, rng: &mut SplitMix64) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .map(|j| match (j.qlim(), j.kind()) {
            (Some([lo, hi]), _) => rng.uniform(lo, hi),
            (None, JointType::Revolute) => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            (None, JointType::Prismatic) => rng.uniform(0.0, 1.0),
        })
        .collect()
}

/// A random vector of length n, entries uniform in [lo, hi).
#[must_use]
pub fn random_vector(n: usize, lo: f64, hi: f64, rng: &mut SplitMix64) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(lo, hi)).collect()
}
