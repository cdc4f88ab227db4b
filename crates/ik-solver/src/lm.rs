//! Levenberg–Marquardt inverse kinematics with Sugihara's damping (Sugihara 2011,
//! "Solvability-unconcerned inverse kinematics by the Levenberg–Marquardt method",
//! IEEE Trans. Robotics 27(5), 984–991):
//!
//! `Δq = (JᵀJ + λ·I)⁻¹·Jᵀ·e = Jᵀ(J·Jᵀ + λ·I)⁻¹·e` (the m × m damped system, m ≤ 6),
//! `λ = μ·(w·E + w_n)`, `E = ½·eᵀe`. A step is accepted only if it lowers E; a rejected
//! step raises μ by the rejection factor and is retried from the same point with the same
//! Jacobian, an accepted one lowers μ again (down to 1). Each candidate is projected onto the
//! joint-limit box before it is evaluated. An attempt that stops making progress reports
//! itself stalled so the driver can restart it elsewhere.

use dh_model::Robot;
use kinematics::jacobian_unchecked;

use crate::damped::mul_j;
use crate::task::CompiledTask;
use crate::workspace::{AttemptEnd, Work};
use crate::{LmParams, TaskError, Tolerance};

/// Largest damping multiplier μ: beyond it a step is numerically zero anyway.
const MU_MAX: f64 = 1e12;

/// Runs one attempt from `w.q`. On return `w.q` holds the attempt's best (last accepted)
/// iterate and the returned error is its error; the count is the number of candidate
/// evaluations (accepted or rejected).
pub(crate) fn attempt(
    robot: &Robot,
    w: &mut Work,
    task: &CompiledTask,
    p: &LmParams,
    tolerance: &Tolerance,
    max_iterations: usize,
    q_des: Option<&[f64]>,
) -> (AttemptEnd, TaskError, usize) {
    let (n, m) = (w.n, task.m);
    jacobian_unchecked(robot, &mut w.kin, &w.q);
    let mut err = task.error(w.kin.end_effector(), &mut w.e);
    if !err.norm.is_finite() {
        return (AttemptEnd::NonFinite, err, 0);
    }
    if tolerance.met(&err) {
        return (AttemptEnd::Converged, err, 0);
    }
    task.select_rows(w.kin.jacobian(), &mut w.j);
    let mut energy = 0.5 * err.norm * err.norm;
    let mut mu = 1.0f64;
    let mut stall = 0usize;
    // effective secondary gain: cut after a rejected or a slow step, so that the null-space
    // motion (which raises E at second order) never keeps the task from converging
    let mut g = if q_des.is_some() { p.secondary_gain } else { 0.0 };
    for it in 1..=max_iterations {
        let lambda = mu * (p.error_weight * energy + p.bias);
        if !step(w, m, lambda, g, q_des, false) {
            return (AttemptEnd::NonFinite, err, it - 1);
        }
        // active set: hold the joints that sit on a limit and are pushed out, and re-solve
        if w.limited && (0..n).any(|k| w.limits.blocks(k, w.q[k], w.dq[k])) {
            for k in 0..n {
                let held = w.limits.blocks(k, w.q[k], w.dq[k]);
                let dst = &mut w.j_held.col_as_slice_mut(k)[..m];
                if held {
                    dst.fill(0.0);
                } else {
                    dst.copy_from_slice(&w.j.col_as_slice(k)[..m]);
                }
            }
            if !step(w, m, lambda, g, q_des, true) {
                return (AttemptEnd::NonFinite, err, it - 1);
            }
        }
        for k in 0..n {
            w.q_c[k] = w.q[k] + w.dq[k];
        }
        if w.limited {
            w.limits.project(&mut w.q_c);
        }
        jacobian_unchecked(robot, &mut w.kin, &w.q_c);
        let err_c = task.error(w.kin.end_effector(), &mut w.e_c);
        let energy_c = 0.5 * err_c.norm * err_c.norm;
        let progress = if energy_c < energy {
            let progress = (energy - energy_c) / energy;
            std::mem::swap(&mut w.q, &mut w.q_c);
            w.e = w.e_c;
            task.select_rows(w.kin.jacobian(), &mut w.j);
            energy = energy_c;
            err = err_c;
            mu = (mu / p.rejection_factor).max(1.0);
            if progress < 0.5 {
                // slower than Gauss–Newton: the null-space motion is holding the task back
                g *= 0.5;
            }
            w.record_q();
            if tolerance.met(&err) {
                return (AttemptEnd::Converged, err, it);
            }
            progress
        } else if g.abs() > 1e-6 * p.secondary_gain.abs() {
            // first drop the secondary motion, then raise the damping
            g *= 0.25;
            continue;
        } else {
            mu = (mu * p.rejection_factor).min(MU_MAX);
            0.0
        };
        if p.stall_iterations > 0 {
            if progress < p.stall_ratio {
                stall += 1;
                if stall >= p.stall_iterations {
                    return (AttemptEnd::Stalled, err, it);
                }
            } else {
                stall = 0;
            }
        }
    }
    (AttemptEnd::IterationLimit, err, max_iterations)
}

/// The damped step `w.dq` at `w.q` with damping λ, from `w.j` (or `w.j_held`, whose zero
/// columns mark held joints). With a secondary goal: `Δq = Δq₀ + J*(e − J·Δq₀)`,
/// `Δq₀ = g·(q_des − q)` on the joints that are not held. Returns false if the solve failed.
fn step(w: &mut Work, m: usize, lambda: f64, secondary_gain: f64, q_des: Option<&[f64]>, held: bool) -> bool {
    let n = w.n;
    let j = if held { &w.j_held } else { &w.j };
    match q_des {
        Some(qd) => {
            for k in 0..n {
                let free = !held || j.col_as_slice(k)[..m].iter().any(|&v| v != 0.0);
                w.qd0[k] = if free { secondary_gain * (qd[k] - w.q[k]) } else { 0.0 };
            }
            let mut jqd0 = [0.0; 6];
            mul_j(j, m, &w.qd0, &mut jqd0);
            for i in 0..m {
                w.r[i] = w.e[i] - jqd0[i];
            }
            let ok = w.damped.solve(&mut w.backend, j, m, &w.r[..m], lambda, &mut w.dq);
            for k in 0..n {
                w.dq[k] += w.qd0[k];
            }
            ok
        }
        None => w.damped.solve(&mut w.backend, j, m, &w.e[..m], lambda, &mut w.dq),
    }
}

#[cfg(test)]
mod tests {
    use dh_model::Robot;
    use kinematics::end_effector_pose;
    use linalg::{DAffine3, DVec3, so3_log};
    use test_kit::{SplitMix64, random_configuration};

    use crate::{IkOptions, IkSolver, IkStatus, Target, TaskMask};

    fn pose_error(a: &DAffine3, b: &DAffine3) -> (f64, f64) {
        ((a.translation - b.translation).length(), so3_log(&(a.matrix3 * b.matrix3.transpose())).length())
    }

    fn random_targets_to_1e9(name: &str, count: usize) {
        let robot = Robot::builtin(name).unwrap();
        let mut rng = SplitMix64::new(11);
        let mut solver = IkSolver::new(&robot, IkOptions::precise()).unwrap();
        for case in 0..count {
            let goal = end_effector_pose(&robot, &random_configuration(&robot, &mut rng)).unwrap();
            let start = random_configuration(&robot, &mut rng);
            let res = solver.solve(&robot, &Target::pose(goal), &start).unwrap();
            assert!(res.converged(), "{name} case {case}: {:?}", res.status);
            assert!(robot.within_limits(&res.q), "{name} case {case}: {:?} outside the limits", res.q);
            let (dp, dr) = pose_error(&end_effector_pose(&robot, &res.q).unwrap(), &goal);
            assert!(dp < 1e-9 && dr < 1e-9, "{name} case {case}: FK off by {dp} m, {dr} rad");
            assert!((dp - res.error.position).abs() < 1e-12 && (dr - res.error.orientation).abs() < 1e-12);
        }
    }

    #[test]
    fn puma560_poses_to_1e9() {
        random_targets_to_1e9("puma560", 100);
    }

    #[test]
    fn panda_poses_to_1e9() {
        random_targets_to_1e9("panda", 100);
    }

    #[test]
    fn stanford_poses_with_a_prismatic_joint() {
        random_targets_to_1e9("stanford", 30);
    }

    #[test]
    fn masked_tasks_control_only_their_rows() {
        let robot = Robot::builtin("panda").unwrap();
        let mut rng = SplitMix64::new(5);
        let mut solver = IkSolver::new(&robot, IkOptions::precise()).unwrap();
        let masks = [
            TaskMask::POSITION,
            TaskMask::ORIENTATION,
            TaskMask::from_rows([true, false, true, false, false, true]),
            TaskMask::from_rows([false, true, false, true, true, false]),
        ];
        for mask in masks {
            for _ in 0..10 {
                let goal = end_effector_pose(&robot, &random_configuration(&robot, &mut rng)).unwrap();
                let start = random_configuration(&robot, &mut rng);
                let res = solver.solve(&robot, &Target::masked(goal, mask), &start).unwrap();
                assert!(res.converged(), "{mask:?}: {:?}", res.status);
                let t = end_effector_pose(&robot, &res.q).unwrap();
                let dp = goal.translation - t.translation;
                let dw = so3_log(&(goal.matrix3 * t.matrix3.transpose()));
                let full = [dp.x, dp.y, dp.z, dw.x, dw.y, dw.z];
                for (row, v) in full.iter().enumerate() {
                    if mask.contains(row) {
                        assert!(v.abs() < 1e-9, "{mask:?} row {row}: {v}");
                    }
                }
            }
        }
        // position only through its own variant
        let goal = end_effector_pose(&robot, &random_configuration(&robot, &mut rng)).unwrap();
        let res = solver.solve(&robot, &Target::position(goal.translation), &[0.0; 7]).unwrap();
        assert!(res.converged() && res.error.orientation == 0.0);
        let t = end_effector_pose(&robot, &res.q).unwrap();
        assert!((t.translation - goal.translation).length() < 1e-9);
    }

    #[test]
    fn singular_targets_are_handled_by_the_damping() {
        // Puma 560 at q = 0: wrist singular (q5 = 0), the start of the classic singularity cases
        let puma = Robot::builtin("puma560").unwrap();
        let mut solver = IkSolver::new(&puma, IkOptions::precise()).unwrap();
        let goal = end_effector_pose(&puma, &[0.0; 6]).unwrap();
        let res = solver.solve(&puma, &Target::pose(goal), &[0.2, -0.3, 0.4, 0.5, 0.3, -0.2]).unwrap();
        assert!(res.converged(), "{:?}", res.status);
        // starting exactly on the singular configuration, towards a nearby pose
        let goal = end_effector_pose(&puma, &[0.1, 0.1, -0.1, 0.2, 0.05, 0.3]).unwrap();
        let res = solver.solve(&puma, &Target::pose(goal), &[0.0; 6]).unwrap();
        assert!(res.converged(), "{:?}", res.status);
        // planar3 fully stretched: the target lies on the workspace boundary (rank-2 Jacobian)
        let planar3 = Robot::builtin("planar3").unwrap();
        let mut solver = IkSolver::new(&planar3, IkOptions::default()).unwrap();
        let res = solver.solve(&planar3, &Target::planar(3.0, 0.0, 0.0), &[0.3, -0.2, 0.1]).unwrap();
        assert!(res.converged(), "{:?}", res.status);
        assert!(res.q.iter().all(|x| crate::wrap_angle(*x).abs() < 2e-3), "{:?}", res.q);
    }

    #[test]
    fn unreachable_target_ends_with_the_best_error() {
        let puma = Robot::builtin("puma560").unwrap();
        let options = IkOptions::default().with_max_restarts(3);
        let mut solver = IkSolver::new(&puma, options).unwrap();
        // 3 m away: the Puma reaches less than 1 m
        let target = Target::position(DVec3::new(3.0, 0.0, 0.5));
        let res = solver.solve(&puma, &target, &[0.0; 6]).unwrap();
        let (IkStatus::Stalled { error } | IkStatus::IterationLimit { error }) = res.status else {
            panic!("{:?}", res.status)
        };
        assert_eq!(error, res.error.norm);
        assert!(error > 2.0 && error < 3.0, "{error}");
        assert!(puma.within_limits(&res.q));
        assert_eq!(res.restarts, 3);
        assert!(res.iterations <= options.max_iterations * 4);
        let t = end_effector_pose(&puma, &res.q).unwrap();
        assert!(((t.translation - DVec3::new(3.0, 0.0, 0.5)).length() - error).abs() < 1e-12);
    }

    #[test]
    fn secondary_goal_moves_a_redundant_arm_towards_q_des() {
        let panda = Robot::builtin("panda").unwrap();
        let goal = end_effector_pose(&panda, &[0.3, -0.4, 0.2, -2.0, 0.1, 1.6, 0.5]).unwrap();
        let q_des = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.8];
        let start = [0.5, 0.2, -0.3, -1.8, 0.4, 1.2, 0.0];
        let distance = |q: &[f64]| q.iter().zip(&q_des).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        let mut results = vec![];
        for on in [false, true] {
            let mut solver = IkSolver::new(&panda, IkOptions::precise().with_secondary_goal(on)).unwrap();
            let res = solver.solve_with_secondary(&panda, &Target::pose(goal), &start, &q_des).unwrap();
            assert!(res.converged(), "{on}: {:?}", res.status);
            results.push(distance(&res.q));
        }
        assert!(results[1] < results[0], "‖q − q_des‖: {} without, {} with the secondary goal", results[0], results[1]);
    }
}
