//! Cross-crate checks on the built-in robots and on seeded random robots (both DH
//! conventions, revolute and prismatic joints, drives with both rotor models): each
//! algorithm against an independent way of computing the same thing.

use dh_model::{BUILTIN_NAMES, Convention, CoulombSpec, JointSpec, Robot, RobotSpec, RotorModel};
use fdyn_sim::{FdMethod, Integrator, SimOptions, Simulator, ZeroTorque};
use ik_solver::{IkOptions, IkSolver, Target};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::{Mat, affine_to_rows, so3_log};
use rnea_dynamics::{
    DynamicsWorkspace, FdWorkspace, Motors, Planar3, RneaOptions, aba_supports, crba, forward_dynamics, kinetic_energy,
    mass_matrix_rnea, rnea,
};
use test_kit::{RandomRobotOptions, SplitMix64, random_configuration, random_robot, random_vector, rows};

use super::energy::{kinetic_energy_by_bodies, potential_energy};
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

/// A seeded random 3-link planar arm (standard DH, α = 0, centres of mass on the link x axes,
/// offsets, in-plane gravity): the closed-form Lagrangian model applies to it.
#[must_use]
pub fn random_planar3(seed: u64) -> Robot {
    let mut rng = SplitMix64::new(seed);
    let joints = (0..3)
        .map(|_| {
            let a = rng.uniform(0.3, 1.2);
            let (ixx, iyy, izz) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
            JointSpec::revolute(a, 0.0, rng.uniform(-0.2, 0.2))
                .with_inertia(
                    rng.uniform(0.5, 5.0),
                    [-rng.uniform(0.1, 0.9) * a, 0.0, rng.uniform(-0.1, 0.1)],
                    [[ixx, 0.0, 0.0], [0.0, iyy, 0.0], [0.0, 0.0, izz]],
                )
                .with_offset(rng.uniform(-0.5, 0.5))
        })
        .collect();
    let mut spec = RobotSpec::new("random-planar3", Convention::Standard, joints);
    spec.gravity = vec![rng.uniform(-3.0, 3.0), -9.81, 0.0];
    Robot::new(&spec).expect("random planar arms are valid by construction")
}

/// Robots on which the closed-form 3-link model must apply (a FAIL row if it does not).
pub const PLANAR3_ROBOTS: &[&str] = &["planar3", "pendulum3", "random-planar3"];

/// Every built-in robot, four seeded random robots and a random 3-link planar arm.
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
    robots.push(CheckRobot { label: "random-planar3".to_string(), robot: random_planar3(105) });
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

/// Tolerance of the comparisons of two exact algorithms (rounding only).
pub const EXACT_TOLERANCE: f64 = 1e-11;

/// CRBA against RNEA columns `M e_i = rnea(q, 0, e_i) − rnea(q, 0, 0)` (without gravity and
/// friction), for the rigid links and with the rotors; and `mass_matrix_rnea` against CRBA.
#[must_use]
pub fn crba_vs_rnea_columns(label: &str, robot: &Robot, states: &[State]) -> Row {
    let mut ws = DynamicsWorkspace::new(robot);
    let mut stats = ErrorStats::new(EXACT_TOLERANCE);
    let n = robot.dof();
    for (index, s) in states.iter().enumerate() {
        for motors in [Motors::None, Motors::Model] {
            let opts = RneaOptions { gravity: false, friction: false, motors };
            let zeros = vec![0.0; n];
            let result = (|| -> Result<(), rnea_dynamics::DynamicsError> {
                let base = rnea(robot, &mut ws, &s.q, &zeros, &zeros, opts)?.to_vec();
                let mut columns = Mat::zeros(n, n);
                for c in 0..n {
                    let mut e = zeros.clone();
                    e[c] = 1.0;
                    let tau = rnea(robot, &mut ws, &s.q, &zeros, &e, opts)?;
                    for r in 0..n {
                        columns[(r, c)] = tau[r] - base[r];
                    }
                }
                let m_crba = rows(crba(robot, &mut ws, &s.q, motors)?);
                stats.add(index, &m_crba, &rows(columns.as_ref()));
                let m_rnea = rows(mass_matrix_rnea(robot, &mut ws, &s.q, motors)?);
                stats.add(index, &m_rnea, &m_crba);
                Ok(())
            })();
            if let Err(e) = result {
                stats.fail(index, format!("state {index}: {e}"));
            }
        }
    }
    stats.into_row(label, "check:crba_vs_rnea_columns", "CRBA vs RNEA columns, rigid and with rotors")
}

/// ½·q̇ᵀ·M·q̇ (CRBA, with rotors) and the crate's `kinetic_energy` against the kinetic energy
/// summed body by body from FK velocities ([`kinetic_energy_by_bodies`]).
#[must_use]
pub fn kinetic_energy_vs_bodies(label: &str, robot: &Robot, states: &[State]) -> Row {
    let mut ws = DynamicsWorkspace::new(robot);
    let mut kin = KinematicsWorkspace::new(robot);
    let mut stats = ErrorStats::new(EXACT_TOLERANCE);
    let n = robot.dof();
    for (index, s) in states.iter().enumerate() {
        let bodies = match kinetic_energy_by_bodies(robot, &mut kin, &s.q, &s.qd) {
            Ok(e) => e,
            Err(e) => {
                stats.fail(index, format!("state {index}: {e}"));
                continue;
            }
        };
        match crba(robot, &mut ws, &s.q, Motors::Model) {
            Ok(m) => {
                let quad: f64 = (0..n).map(|i| (0..n).map(|j| s.qd[i] * m[(i, j)] * s.qd[j]).sum::<f64>()).sum();
                stats.add_scalar(index, 0.5 * quad, bodies);
            }
            Err(e) => stats.fail(index, format!("state {index}: {e}")),
        }
        match kinetic_energy(robot, &mut ws, &s.q, &s.qd, Motors::Model) {
            Ok(e) => stats.add_scalar(index, e, bodies),
            Err(e) => stats.fail(index, format!("state {index}: {e}")),
        }
    }
    stats.into_row(label, "check:kinetic_energy_vs_bodies", "½q̇ᵀMq̇ and kinetic_energy vs Σ bodies")
}

/// The closed-form Lagrangian model of a 3-link planar arm against RNEA (rigid links,
/// gravity) and CRBA; `None` where the model does not apply and is not expected to.
#[must_use]
pub fn lagrangian_3link_vs_rnea(label: &str, robot: &Robot, states: &[State]) -> Option<Row> {
    const CHECK: &str = "check:lagrangian_3link_vs_rnea";
    let model = match Planar3::from_robot(robot) {
        Ok(m) => m,
        Err(e) if PLANAR3_ROBOTS.contains(&label) => return Some(Row::failed(label, CHECK, e.to_string())),
        Err(_) => return None,
    };
    let mut ws = DynamicsWorkspace::new(robot);
    let mut stats = ErrorStats::new(EXACT_TOLERANCE);
    for (index, s) in states.iter().enumerate() {
        let q3 = [s.q[0], s.q[1], s.q[2]];
        let qd3 = [s.qd[0], s.qd[1], s.qd[2]];
        let qdd3 = [s.qdd[0], s.qdd[1], s.qdd[2]];
        match rnea(robot, &mut ws, &s.q, &s.qd, &s.qdd, RneaOptions::RIGID) {
            Ok(tau) => stats.add(index, &model.inverse_dynamics(&q3, &qd3, &qdd3), tau),
            Err(e) => stats.fail(index, format!("state {index}: {e}")),
        }
        match crba(robot, &mut ws, &s.q, Motors::None) {
            Ok(m) => stats.add(index, &model.mass_matrix(&q3).concat(), &rows(m)),
            Err(e) => stats.fail(index, format!("state {index}: {e}")),
        }
    }
    Some(stats.into_row(label, CHECK, "closed-form τ and M vs RNEA and CRBA"))
}

/// The forward-dynamics methods the workspace has for `opts` on `robot`.
fn fd_methods(robot: &Robot, opts: RneaOptions) -> Vec<FdMethod> {
    let mut m = vec![FdMethod::RneaColumns, FdMethod::Crba];
    if aba_supports(robot, opts) {
        m.push(FdMethod::Aba);
    }
    m
}

/// Tolerance of forward dynamics (a solve with M: rounding times its condition number).
pub const FD_TOLERANCE: f64 = 1e-9;

/// Every forward-dynamics method (RNEA columns + Cholesky, ABA where it applies) against
/// CRBA + Cholesky, with everything (gravity, friction, rotors) and for the rigid links.
#[must_use]
pub fn fd_methods_agree(label: &str, robot: &Robot, states: &[State]) -> Row {
    let mut ws = FdWorkspace::new(robot);
    let mut stats = ErrorStats::new(FD_TOLERANCE);
    let mut compared = Vec::new();
    for (index, s) in states.iter().enumerate() {
        for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
            let reference = match forward_dynamics(robot, &mut ws, FdMethod::Crba, &s.q, &s.qd, &s.tau, opts) {
                Ok(qdd) => qdd.to_vec(),
                Err(e) => {
                    stats.fail(index, format!("state {index}: crba: {e}"));
                    continue;
                }
            };
            for method in fd_methods(robot, opts).into_iter().filter(|m| *m != FdMethod::Crba) {
                if !compared.contains(&method.name()) {
                    compared.push(method.name());
                }
                match forward_dynamics(robot, &mut ws, method, &s.q, &s.qd, &s.tau, opts) {
                    Ok(qdd) => stats.add(index, qdd, &reference),
                    Err(e) => stats.fail(index, format!("state {index}: {}: {e}", method.name())),
                }
            }
        }
    }
    let what = format!("{} vs crba, full and rigid", compared.join(", "));
    stats.into_row(label, "check:fd_methods_agree", &what)
}

/// RNEA ∘ FD round trips for every method, with everything and rigid:
/// `rnea(q, q̇, FD(q, q̇, τ)) = τ` and `FD(q, q̇, rnea(q, q̇, q̈)) = q̈`.
#[must_use]
pub fn rnea_fd_round_trip(label: &str, robot: &Robot, states: &[State]) -> Row {
    let mut fd = FdWorkspace::new(robot);
    let mut dynamics = DynamicsWorkspace::new(robot);
    let mut stats = ErrorStats::new(FD_TOLERANCE);
    for (index, s) in states.iter().enumerate() {
        for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
            for method in fd_methods(robot, opts) {
                let result = (|| -> Result<(), String> {
                    let qdd = forward_dynamics(robot, &mut fd, method, &s.q, &s.qd, &s.tau, opts)
                        .map_err(|e| e.to_string())?
                        .to_vec();
                    let tau = rnea(robot, &mut dynamics, &s.q, &s.qd, &qdd, opts).map_err(|e| e.to_string())?;
                    stats.add(index, tau, &s.tau);
                    let tau =
                        rnea(robot, &mut dynamics, &s.q, &s.qd, &s.qdd, opts).map_err(|e| e.to_string())?.to_vec();
                    let qdd =
                        forward_dynamics(robot, &mut fd, method, &s.q, &s.qd, &tau, opts).map_err(|e| e.to_string())?;
                    stats.add(index, qdd, &s.qdd);
                    Ok(())
                })();
                if let Err(e) = result {
                    stats.fail(index, format!("state {index}: {}: {e}", method.name()));
                }
            }
        }
    }
    stats.into_row(label, "check:rnea_fd_round_trip", "rnea(FD(τ)) = τ and FD(rnea(q̈)) = q̈, every method")
}

/// Tolerance of the IK round trip on the pose (the solver's tolerance is 1e-9 m and rad).
pub const IK_TOLERANCE: f64 = 1e-8;

/// IK(FK(q)) round trip: from a start 0.3 rad (or m) away from q, Levenberg–Marquardt with the
/// precise tolerance must reach the pose FK(q); compares FK(solution) with FK(q).
#[must_use]
pub fn ik_fk_round_trip(label: &str, robot: &Robot, states: &[State]) -> Row {
    let mut kin = KinematicsWorkspace::new(robot);
    let mut stats = ErrorStats::new(IK_TOLERANCE);
    let mut solver = match IkSolver::new(robot, IkOptions::precise()) {
        Ok(s) => s,
        Err(e) => return Row::failed(label, "check:ik_fk_round_trip", e.to_string()),
    };
    let mut rng = SplitMix64::new(4242);
    for (index, s) in states.iter().enumerate() {
        let goal = match forward_kinematics(robot, &mut kin, &s.q) {
            Ok(t) => *t,
            Err(e) => {
                stats.fail(index, format!("state {index}: {e}"));
                continue;
            }
        };
        let q0: Vec<f64> =
            s.q.iter()
                .zip(robot.joints())
                .map(|(&x, j)| {
                    let y = x + rng.uniform(-0.3, 0.3);
                    j.qlim().map_or(y, |[lo, hi]| y.clamp(lo, hi))
                })
                .collect();
        match solver.solve(robot, &Target::pose(goal), &q0) {
            Ok(r) if r.converged() => match forward_kinematics(robot, &mut kin, &r.q) {
                Ok(t) => stats.add(index, &affine_to_rows(t).concat(), &affine_to_rows(&goal).concat()),
                Err(e) => stats.fail(index, format!("state {index}: {e}")),
            },
            Ok(r) => {
                stats.cases += 1;
                stats.fail(index, format!("state {index}: not converged ({:?}, error {:.2e})", r.status, r.error.norm));
            }
            Err(e) => stats.fail(index, format!("state {index}: {e}")),
        }
    }
    stats.into_row(label, "check:ik_fk_round_trip", "FK(IK(FK(q))) vs FK(q), LM precise")
}

/// The robot without any friction (energy is conserved without actuation).
fn frictionless(robot: &Robot) -> Result<Robot, dh_model::ModelError> {
    let mut spec = robot.to_spec();
    for j in &mut spec.joints {
        j.viscous = 0.0;
        j.coulomb = CoulombSpec::Symmetric(0.0);
        j.link_viscous = 0.0;
        j.link_coulomb = CoulombSpec::Symmetric(0.0);
    }
    Robot::new(&spec)
}

/// Duration (s) of the energy-conservation run.
pub const RK4_DURATION: f64 = 0.5;
/// Tolerance on the total-energy drift of that run, relative to 1 + |E(0)|.
pub const RK4_ENERGY_TOLERANCE: f64 = 1e-6;

/// Energy conservation of a short frictionless, unactuated RK4 run (Δt = 1 ms, rotors and
/// gravity on): the total energy `kinetic_energy_by_bodies + potential_energy` (evaluated
/// independently of the simulator) at every step against its initial value.
#[must_use]
pub fn rk4_energy_conservation(label: &str, robot: &Robot, states: &[State]) -> Row {
    const CHECK: &str = "check:rk4_energy_conservation";
    let robot = match frictionless(robot) {
        Ok(r) => r,
        Err(e) => return Row::failed(label, CHECK, e.to_string()),
    };
    let opts = SimOptions {
        integrator: Integrator::Rk4,
        dt: 1e-3,
        duration: RK4_DURATION,
        record_every: 10,
        fd_method: FdMethod::Auto,
        model: RneaOptions::FULL,
        stick_slip: false,
    };
    let mut stats = ErrorStats::new(RK4_ENERGY_TOLERANCE);
    let mut kin = KinematicsWorkspace::new(&robot);
    let Some(s) = states.first() else { return Row::failed(label, CHECK, "no state") };
    let result = (|| -> Result<(), String> {
        let mut sim = Simulator::new(&robot, opts).map_err(|e| e.to_string())?;
        let traj = sim.simulate(&s.q, &s.qd, &mut ZeroTorque).map_err(|e| e.to_string())?;
        let mut energy = |q: &[f64], qd: &[f64]| -> Result<f64, String> {
            let k = kinetic_energy_by_bodies(&robot, &mut kin, q, qd).map_err(|e| e.to_string())?;
            Ok(k + potential_energy(&robot, &mut kin, q).map_err(|e| e.to_string())?)
        };
        let e0 = energy(traj.q(0), traj.qd(0))?;
        for k in 1..traj.len() {
            stats.add_scalar(k, energy(traj.q(k), traj.qd(k))?, e0);
        }
        Ok(())
    })();
    if let Err(e) = result {
        stats.fail(0, e);
    }
    stats.into_row(label, CHECK, &format!("E(t) vs E(0) over {RK4_DURATION} s, Δt = 1 ms, every 10th step"))
}

/// Every check on every robot of [`check_robots`], grouped by check.
#[must_use]
pub fn run_checks() -> Vec<Row> {
    let robots = check_robots();
    let sets: Vec<Vec<State>> =
        robots.iter().enumerate().map(|(k, r)| states(&r.robot, 7000 + k as u64, STATES_PER_CHECK)).collect();
    type Check = fn(&str, &Robot, &[State]) -> Row;
    let checks: [Check; 6] = [
        jacobian_vs_finite_differences,
        crba_vs_rnea_columns,
        kinetic_energy_vs_bodies,
        fd_methods_agree,
        rnea_fd_round_trip,
        ik_fk_round_trip,
    ];
    let mut rows = Vec::new();
    for check in checks {
        for (r, s) in robots.iter().zip(&sets) {
            rows.push(check(&r.label, &r.robot, s));
        }
    }
    let lagrange: Vec<Row> =
        robots.iter().zip(&sets).filter_map(|(r, s)| lagrangian_3link_vs_rnea(&r.label, &r.robot, s)).collect();
    if lagrange.is_empty() {
        rows.push(Row::failed("(all)", "check:lagrangian_3link_vs_rnea", "no robot fits the closed-form model"));
    }
    rows.extend(lagrange);
    for (r, s) in robots.iter().zip(&sets) {
        rows.push(rk4_energy_conservation(&r.label, &r.robot, s));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::Status;

    #[test]
    fn every_check_passes_on_puma560_and_the_random_planar_arm() {
        for robot in [Robot::builtin("puma560").unwrap(), random_planar3(1)] {
            let s = states(&robot, 3, 2);
            let rows = [
                crba_vs_rnea_columns("r", &robot, &s),
                kinetic_energy_vs_bodies("r", &robot, &s),
                fd_methods_agree("r", &robot, &s),
                rnea_fd_round_trip("r", &robot, &s),
                ik_fk_round_trip("r", &robot, &s),
                rk4_energy_conservation("r", &robot, &s),
            ];
            for row in rows {
                assert_eq!(row.status, Status::Pass, "{row:?}");
            }
        }
        let planar = random_planar3(1);
        let row = lagrangian_3link_vs_rnea("random-planar3", &planar, &states(&planar, 3, 2)).unwrap();
        assert_eq!(row.status, Status::Pass, "{row:?}");
        assert!(lagrangian_3link_vs_rnea("puma560", &Robot::builtin("puma560").unwrap(), &[]).is_none());
    }

    #[test]
    fn energy_check_fails_with_friction_left_in() {
        // the same measure on a run that dissipates (pendulum3 keeps its friction) must fail
        let robot = Robot::builtin("pendulum3").unwrap();
        let s = &states(&robot, 3, 1)[0];
        let opts = SimOptions { duration: 0.3, stick_slip: false, ..SimOptions::default() };
        let mut sim = Simulator::new(&robot, opts).unwrap();
        let traj = sim.simulate(&s.q, &s.qd, &mut ZeroTorque).unwrap();
        let mut kin = KinematicsWorkspace::new(&robot);
        let mut e = |k: usize| {
            kinetic_energy_by_bodies(&robot, &mut kin, traj.q(k), traj.qd(k)).unwrap()
                + potential_energy(&robot, &mut kin, traj.q(k)).unwrap()
        };
        let e0 = e(0);
        let mut stats = ErrorStats::new(RK4_ENERGY_TOLERANCE);
        stats.add_scalar(1, e(traj.len() - 1), e0);
        assert!(!stats.passed(), "friction must dissipate energy");
    }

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
