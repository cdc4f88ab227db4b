//! Cross-crate checks on the built-in robots and on seeded random robots (both DH
//! conventions, revolute and prismatic joints, drives with both rotor models): each
//! algorithm against an independent way of computing the same thing.

use dh_model::{
    BUILTIN_NAMES, Convention, RandomRobotOptions, Robot, RotorModel, SplitMix64, random_configuration, random_robot,
    random_vector,
};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::so3_log;

use super::row::{ErrorStats, Row};

/// A robot the checks run on, with the label of its rows.
#[derive(Debug, Clone)]
pub struct CheckRobot {
    /// Row label: the built-in name or `random-<conv>[-drives-<rotor>]-<n>`.
    pub label: String,
    /// The robot.
    pub robot: Robot,
}

/// The random robots: seed, joints, options.
fn random_specs() -> Vec<(&'static str, u64, usize, RandomRobotOptions)> {
    let base = RandomRobotOptions::default();
    vec![
        ("random-std-6", 101, 6, RandomRobotOptions { convention: Convention::Standard, ..base }),
        ("random-mod-6", 102, 6, RandomRobotOptions { convention: Convention::Modified, ..base }),
        (
            "random-std-drives-reflected-7",
            103,
            7,
            RandomRobotOptions {
                convention: Convention::Standard,
                drives: true,
                rotor_model: RotorModel::Reflected,
                ..base
            },
        ),
        (
            "random-mod-drives-full-7",
            104,
            7,
            RandomRobotOptions {
                convention: Convention::Modified,
                drives: true,
                rotor_model: RotorModel::Full,
                ..base
            },
        ),
    ]
}

/// Every built-in robot and four seeded random robots.
///
/// # Panics
/// If a built-in robot does not build (a dh-model bug).
#[must_use]
pub fn check_robots() -> Vec<CheckRobot> {
    let mut robots: Vec<CheckRobot> = BUILTIN_NAMES
        .iter()
        .map(|name| CheckRobot {
            label: (*name).to_string(),
            robot: Robot::builtin(name).unwrap_or_else(|e| panic!("built-in robot {name}: {e}")),
        })
        .collect();
    for (label, seed, n, opts) in random_specs() {
        robots.push(CheckRobot { label: label.to_string(), robot: random_robot(seed, n, opts) });
    }
    robots
}

/// A joint state of a check.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Joint coordinates inside the limits.
    pub q: Vec<f64>,
    /// Joint velocities in [−2, 2].
    pub qd: Vec<f64>,
    /// Joint accelerations in [−2, 2].
    pub qdd: Vec<f64>,
    /// Joint torques in [−20, 20].
    pub tau: Vec<f64>,
}

/// `count` seeded random states of `robot`.
#[must_use]
pub fn states(robot: &Robot, seed: u64, count: usize) -> Vec<State> {
    let mut rng = SplitMix64::new(seed);
    let n = robot.dof();
    (0..count)
        .map(|_| State {
            q: random_configuration(robot, &mut rng),
            qd: random_vector(n, -2.0, 2.0, &mut rng),
            qdd: random_vector(n, -2.0, 2.0, &mut rng),
            tau: random_vector(n, -20.0, 20.0, &mut rng),
        })
        .collect()
}

/// States per robot and check.
pub const STATES_PER_CHECK: usize = 5;

/// Tolerance of the Jacobian against central differences (step 1e-6: truncation ~1e-12,
/// rounding ~1e-10 relative).
pub const JACOBIAN_FD_TOLERANCE: f64 = 1e-7;

/// Geometric Jacobian against central finite differences of forward kinematics: linear rows
/// from the end-effector position, angular rows from `log(R(q + h·e_i)·R(q − h·e_i)ᵀ) / 2h`.
#[must_use]
pub fn jacobian_vs_finite_differences(label: &str, robot: &Robot, states: &[State]) -> Row {
    jacobian_of_one_vs_differences_of_other(label, robot, robot, states)
}

/// The Jacobian of `robot` against finite differences of the FK of `fk_robot` (the same robot
/// in the check; another one in the test that shows the check can fail).
fn jacobian_of_one_vs_differences_of_other(label: &str, robot: &Robot, fk_robot: &Robot, states: &[State]) -> Row {
    let mut ws = KinematicsWorkspace::new(robot);
    let mut stats = ErrorStats::new(JACOBIAN_FD_TOLERANCE);
    let n = robot.dof();
    let h = 1e-6;
    for (index, s) in states.iter().enumerate() {
        let analytic = match jacobian(robot, &mut ws, &s.q) {
            Ok(j) => (0..6).flat_map(|r| (0..n).map(move |c| j[(r, c)])).collect::<Vec<f64>>(),
            Err(e) => {
                stats.fail(index, format!("state {index}: {e}"));
                continue;
            }
        };
        let mut fd = vec![0.0; 6 * n];
        for c in 0..n {
            let (mut qp, mut qm) = (s.q.clone(), s.q.clone());
            qp[c] += h;
            qm[c] -= h;
            let (Ok(tp), Ok(tm)) = (
                forward_kinematics(fk_robot, &mut ws, &qp).copied(),
                forward_kinematics(fk_robot, &mut ws, &qm).copied(),
            ) else {
                stats.fail(index, format!("state {index}: FK failed"));
                continue;
            };
            let v = (tp.translation - tm.translation) / (2.0 * h);
            let w = so3_log(&(tp.matrix3 * tm.matrix3.transpose())) / (2.0 * h);
            for (r, x) in [v.x, v.y, v.z, w.x, w.y, w.z].into_iter().enumerate() {
                fd[r * n + c] = x;
            }
        }
        stats.add(index, &analytic, &fd);
    }
    stats.into_row(label, "check:jacobian_fd", "J vs central differences of FK")
}

/// Checks that need a crate the workspace does not have yet: one MISSING row each.
fn missing_checks() -> Vec<Row> {
    [
        ("check:crba_vs_rnea_columns", "rnea-dynamics"),
        ("check:lagrangian_3link_vs_rnea", "rnea-dynamics"),
        ("check:kinetic_energy_vs_bodies", "rnea-dynamics"),
        ("check:fd_methods_agree", "fdyn-sim"),
        ("check:rnea_fd_round_trip", "rnea-dynamics and fdyn-sim"),
        ("check:rk4_energy_conservation", "fdyn-sim"),
        ("check:ik_fk_round_trip", "ik-solver"),
    ]
    .into_iter()
    .map(|(check, krate)| Row::missing("(all)", check, format!("needs crate {krate} (not in the workspace yet)")))
    .collect()
}

/// Every check on every robot of [`check_robots`].
#[must_use]
pub fn run_checks() -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, CheckRobot { label, robot }) in check_robots().iter().enumerate() {
        let s = states(robot, 7000 + k as u64, STATES_PER_CHECK);
        rows.push(jacobian_vs_finite_differences(label, robot, &s));
    }
    rows.extend(missing_checks());
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::Status;

    #[test]
    fn robots_cover_both_conventions_prismatic_joints_and_drives() {
        let robots = check_robots();
        assert!(robots.iter().any(|r| r.robot.convention() == Convention::Modified));
        assert!(robots.iter().any(|r| r.robot.joints().iter().any(|j| !j.is_revolute())));
        assert!(robots.iter().any(|r| r.robot.rotor_model() == RotorModel::Full && r.robot.has_rotor_coupling()));
        assert!(robots.iter().any(|r| r.robot.has_friction()));
    }

    #[test]
    fn jacobian_check_passes_and_catches_a_wrong_jacobian() {
        let puma = Robot::builtin("puma560").unwrap();
        let s = states(&puma, 1, 3);
        assert_eq!(jacobian_vs_finite_differences("puma560", &puma, &s).status, Status::Pass);
        // against the FK of a robot whose tool is 1 mm longer the check must fail
        let tool = *puma.tool() * linalg::DAffine3::from_translation(linalg::DVec3::new(0.0, 0.0, 1e-3));
        let longer = puma.clone().with_tool(tool);
        let row = jacobian_of_one_vs_differences_of_other("puma560", &puma, &longer, &s);
        assert_eq!(row.status, Status::Fail, "{row:?}");
    }
}
