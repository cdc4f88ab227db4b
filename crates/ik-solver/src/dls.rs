//! The seed's damped least-squares iteration with a null-space secondary goal
//! (Siciliano et al. 2009, §3.7, eqs. 3.51–3.54; damped inverse §3.5.4):
//!
//! `q(t+1) = q(t) + q̇(t)·Δt`, `q̇ = J*·K·e + (I − J*·J)·q̇₀`, `J* = Jᵀ(J·Jᵀ + k²·I)⁻¹`,
//! `q̇₀ = K₀·(q_des − q)`, computed with one damped solve per iteration as
//! `q̇ = q̇₀ + J*·(K·e − J·q̇₀)`.

use dh_model::Robot;
use kinematics::jacobian_unchecked;

use crate::damped::mul_j;
use crate::task::CompiledTask;
use crate::workspace::{AttemptEnd, Work};
use crate::{DlsParams, TaskError, Tolerance};

/// Runs one attempt from `w.q`. On return `w.q` holds the best iterate of the attempt and the
/// returned error is its error; the count is the number of steps taken.
pub(crate) fn attempt(
    robot: &Robot,
    w: &mut Work,
    task: &CompiledTask,
    p: &DlsParams,
    tolerance: &Tolerance,
    max_iterations: usize,
    q_des: Option<&[f64]>,
) -> (AttemptEnd, TaskError, usize) {
    let (n, m) = (w.n, task.m);
    let mut best = TaskError { norm: f64::INFINITY, ..TaskError::default() };
    let mut t = 0;
    w.q_c.copy_from_slice(&w.q);
    let end = loop {
        jacobian_unchecked(robot, &mut w.kin, &w.q);
        let err = task.error(w.kin.end_effector(), &mut w.e);
        if !err.norm.is_finite() {
            break AttemptEnd::NonFinite;
        }
        if err.norm < best.norm {
            best = err;
            w.q_c.copy_from_slice(&w.q);
        }
        if tolerance.met(&err) {
            best = err;
            w.q_c.copy_from_slice(&w.q);
            break AttemptEnd::Converged;
        }
        if t >= max_iterations {
            break AttemptEnd::IterationLimit;
        }
        task.select_rows(w.kin.jacobian(), &mut w.j);
        for i in 0..m {
            w.r[i] = p.gain[task.rows[i]] * w.e[i];
        }
        match q_des {
            Some(qd) => {
                for k in 0..n {
                    w.qd0[k] = p.secondary_gain * (qd[k] - w.q[k]);
                }
                let mut jqd0 = [0.0; 6];
                mul_j(&w.j, m, &w.qd0, &mut jqd0);
                for i in 0..m {
                    w.r[i] -= jqd0[i];
                }
            }
            None => w.qd0.fill(0.0),
        }
        if !w.damped.solve(&mut w.backend, &w.j, m, &w.r[..m], p.damping * p.damping, &mut w.dq) {
            break AttemptEnd::NonFinite;
        }
        for k in 0..n {
            w.q[k] += p.dt * (w.qd0[k] + w.dq[k]);
        }
        if w.limited {
            w.limits.project(&mut w.q);
        }
        t += 1;
        w.record_q();
    };
    // the attempt's answer is its best iterate (the last one when it converged)
    std::mem::swap(&mut w.q, &mut w.q_c);
    (end, best, t)
}

#[cfg(test)]
mod tests {
    //! The seed's experiments (seed report, section B, question 2).
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    use dh_model::Robot;

    use crate::{IkOptions, IkResult, IkSolver, IkStatus, Target, Tolerance};

    fn distance(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
    }

    fn seed_solve(robot: &Robot, target: &Target, q_des: &[f64], mq: bool, tolerance: f64) -> IkResult {
        let options = IkOptions::seed().with_secondary_goal(mq).with_tolerance(Tolerance::ErrorNorm(tolerance));
        let mut solver = IkSolver::new(robot, options).unwrap();
        solver.solve_with_secondary(robot, target, &vec![0.0; robot.dof()], q_des).unwrap()
    }

    /// Checks the planar task error of `q` against the target from the robot's FK.
    fn planar_error(robot: &Robot, q: &[f64], x: f64, y: f64, phi: f64) -> f64 {
        let t = kinematics::end_effector_pose(robot, q).unwrap();
        let dphi = crate::wrap_angle(phi - t.matrix3.x_axis.y.atan2(t.matrix3.x_axis.x));
        ((x - t.translation.x).powi(2) + (y - t.translation.y).powi(2) + dphi * dphi).sqrt()
    }

    #[test]
    fn letters_on_the_20_link_arm() {
        let robot = Robot::builtin("planar20").unwrap();
        let target = Target::planar(0.0, 10.0, -FRAC_PI_4);
        let mut r = vec![0.0; 20];
        r[0] = FRAC_PI_2;
        r[11] = -FRAC_PI_2;
        let mut c = vec![0.0; 20];
        c[0] = PI;
        let s = vec![0.0; 20];
        let mut first_joint = vec![];
        for (letter, q_des) in [("R", &r), ("C", &c), ("S", &s)] {
            let on = seed_solve(&robot, &target, q_des, true, 0.5);
            // the secondary goal off is the seed's "half-heart" (the same for every q_des)
            let off = seed_solve(&robot, &target, q_des, false, 0.5);
            for (res, mq) in [(&on, true), (&off, false)] {
                let IkStatus::Converged { iterations } = res.status else {
                    panic!("{letter} Mq={mq}: {:?}", res.status)
                };
                assert!((60..=80).contains(&iterations), "{letter} Mq={mq}: {iterations} iterations");
                assert!(res.error.norm < 0.5);
                let e = planar_error(&robot, &res.q, 0.0, 10.0, -FRAC_PI_4);
                assert!((e - res.error.norm).abs() < 1e-9, "{letter}: reported error {} vs FK {e}", res.error.norm);
                let traj = res.trajectory.as_ref().unwrap();
                assert_eq!(traj.len(), iterations + 1);
                assert_eq!(traj.row(0).unwrap(), &[0.0; 20]);
                assert_eq!(traj.last().unwrap(), res.q.as_slice());
            }
            let (d_on, d_off) = (distance(&on.q, q_des), distance(&off.q, q_des));
            assert!(d_on < d_off, "{letter}: ‖q − q_des‖ {d_on} with the secondary goal, {d_off} without");
            first_joint.push(on.q[0]);
        }
        assert!((first_joint[1] - 2.9).abs() < 0.15, "C: first joint {}", first_joint[1]);
        assert!(first_joint[2] < 1.0, "S: first joint {}", first_joint[2]);
    }

    #[test]
    fn three_link_secondary_goal() {
        let robot = Robot::builtin("planar3").unwrap();
        let target = Target::planar(2.0, 2.0, FRAC_PI_2);
        let q_des = [0.0, FRAC_PI_2, 0.0];
        let off = seed_solve(&robot, &target, &q_des, false, 0.5);
        let on = seed_solve(&robot, &target, &q_des, true, 0.5);
        assert!(off.converged() && on.converged(), "{:?} {:?}", off.status, on.status);
        assert!(off.error.norm < 0.5 && on.error.norm < 0.5);
        let (d_off, d_on) = (distance(&off.q, &q_des), distance(&on.q, &q_des));
        // the seed's figures E and F: about 1.4 without and 0.8 with the secondary goal
        assert!((d_off - 1.4).abs() < 0.1, "off: {d_off}");
        assert!((d_on - 0.8).abs() < 0.1, "on: {d_on}");
    }

    #[test]
    fn three_link_target_is_not_exactly_reachable() {
        let robot = Robot::builtin("planar3").unwrap();
        let target = Target::planar(2.0, 2.0, FRAC_PI_2);
        let q_des = [0.0, FRAC_PI_2, 0.0];
        for mq in [false, true] {
            let res = seed_solve(&robot, &target, &q_des, mq, 1e-6);
            let IkStatus::IterationLimit { error } = res.status else { panic!("Mq={mq}: {:?}", res.status) };
            assert_eq!(res.iterations, 1000);
            assert_eq!(error, res.error.norm);
            // the wrist cannot get closer than √5 − 2 m to (2, 1): the error stays well above 0
            assert!(error > 0.1, "Mq={mq}: {error}");
            let e = planar_error(&robot, &res.q, 2.0, 2.0, FRAC_PI_2);
            assert!((e - error).abs() < 1e-12);
            // the best iterate is returned: no recorded iterate has a smaller error
            for row in res.trajectory.as_ref().unwrap().rows() {
                assert!(planar_error(&robot, row, 2.0, 2.0, FRAC_PI_2) >= error - 1e-12);
            }
        }
    }

    #[test]
    fn seed_step_matches_the_formula() {
        // one iteration by hand: q₁ = q₀ + Δt·(J*·e + (I − J*J)·(q_des − q₀)) with
        // J* = Jᵀ(JJᵀ + k²I)⁻¹, on planar3 from q₀ = (0.3, −0.2, 0.5)
        let robot = Robot::builtin("planar3").unwrap();
        let q0 = [0.3, -0.2, 0.5];
        let q_des = [0.1, 0.2, -0.3];
        let target = Target::planar(1.0, 2.0, 0.4);
        let options = IkOptions::seed().with_max_iterations(1).with_tolerance(Tolerance::ErrorNorm(1e-12));
        let mut solver = IkSolver::new(&robot, options).unwrap();
        let res = solver.solve_with_secondary(&robot, &target, &q0, &q_des).unwrap();
        let q1 = res.trajectory.unwrap().row(1).unwrap().to_vec();

        let mut ws = kinematics::KinematicsWorkspace::new(&robot);
        let jf = kinematics::jacobian(&robot, &mut ws, &q0).unwrap().to_owned();
        let rows = [0, 1, 5];
        let j = |i: usize, c: usize| jf[(rows[i], c)];
        let t = ws.end_effector();
        let e = [1.0 - t.translation.x, 2.0 - t.translation.y, 0.4 - (q0[0] + q0[1] + q0[2])];
        // A = JJᵀ + k²I (3×3), solved by Cramer's rule
        let mut a = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] = (0..3).map(|k| j(r, k) * j(c, k)).sum::<f64>() + if r == c { 0.09 } else { 0.0 };
            }
        }
        let det = |m: &[[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let solve = |b: [f64; 3]| {
            let d = det(&a);
            let mut y = [0.0; 3];
            for i in 0..3 {
                let mut m = a;
                for r in 0..3 {
                    m[r][i] = b[r];
                }
                y[i] = det(&m) / d;
            }
            y
        };
        let jstar = |v: [f64; 3]| {
            let y = solve(v);
            [0, 1, 2].map(|k| (0..3).map(|r| j(r, k) * y[r]).sum::<f64>())
        };
        let qd0 = [0, 1, 2].map(|k| q_des[k] - q0[k]);
        let jqd0 = [0, 1, 2].map(|r| (0..3).map(|k| j(r, k) * qd0[k]).sum::<f64>());
        let (a1, a2) = (jstar(e), jstar(jqd0));
        for k in 0..3 {
            let expected = q0[k] + 0.05 * (a1[k] + qd0[k] - a2[k]);
            assert!((q1[k] - expected).abs() < 1e-14, "joint {k}: {} vs {expected}", q1[k]);
        }
    }
}
