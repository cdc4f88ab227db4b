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
use linalg::DenseBackend;

use crate::task::CompiledTask;
use crate::workspace::{AttemptEnd, Work};
use crate::{LmParams, TaskError, Tolerance};

/// Largest damping multiplier μ: beyond it a step is numerically zero anyway.
const MU_MAX: f64 = 1e12;

/// Runs one attempt from `w.q`. On return `w.q` holds the attempt's best (last accepted)
/// iterate and the returned error is its error; the count is the number of candidate
/// evaluations (accepted or rejected).
pub(crate) fn attempt<B: DenseBackend>(
    robot: &Robot,
    w: &mut Work<B>,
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
    task.select_rows(w.kin.jacobian(), w.j.as_mut());
    let mut energy = 0.5 * err.norm * err.norm;
    let mut mu = 1.0f64;
    let mut stall = 0usize;
    for it in 1..=max_iterations {
        let lambda = mu * (p.error_weight * energy + p.bias);
        if !step(w, m, lambda, p.secondary_gain, q_des, false) {
            return (AttemptEnd::NonFinite, err, it - 1);
        }
        // active set: hold the joints that sit on a limit and are pushed out, and re-solve
        if w.limited && (0..n).any(|k| w.limits.blocks(k, w.q[k], w.dq[k])) {
            for k in 0..n {
                let held = w.limits.blocks(k, w.q[k], w.dq[k]);
                for i in 0..m {
                    w.j_held[(i, k)] = if held { 0.0 } else { w.j[(i, k)] };
                }
            }
            if !step(w, m, lambda, p.secondary_gain, q_des, true) {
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
            task.select_rows(w.kin.jacobian(), w.j.as_mut());
            energy = energy_c;
            err = err_c;
            mu = (mu / p.rejection_factor).max(1.0);
            w.record_q();
            if tolerance.met(&err) {
                return (AttemptEnd::Converged, err, it);
            }
            progress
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
fn step<B: DenseBackend>(
    w: &mut Work<B>,
    m: usize,
    lambda: f64,
    secondary_gain: f64,
    q_des: Option<&[f64]>,
    held: bool,
) -> bool {
    let n = w.n;
    let j = if held { w.j_held.as_ref() } else { w.j.as_ref() }.submatrix(0, 0, m, n);
    match q_des {
        Some(qd) => {
            for k in 0..n {
                let free = !held || (0..m).any(|i| j[(i, k)] != 0.0);
                w.qd0[k] = if free { secondary_gain * (qd[k] - w.q[k]) } else { 0.0 };
            }
            for i in 0..m {
                let mut s = 0.0;
                for k in 0..n {
                    s += j[(i, k)] * w.qd0[k];
                }
                w.r[i] = w.e[i] - s;
            }
            let ok = w.backend.dls_solve(j, &w.r[..m], lambda.sqrt(), &mut w.dq).is_ok();
            for k in 0..n {
                w.dq[k] += w.qd0[k];
            }
            ok
        }
        None => w.backend.dls_solve(j, &w.e[..m], lambda.sqrt(), &mut w.dq).is_ok(),
    }
}
