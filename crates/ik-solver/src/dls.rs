//! The seed's damped least-squares iteration with a null-space secondary goal
//! (Siciliano et al. 2009, §3.7, eqs. 3.51–3.54; damped inverse §3.5.4):
//!
//! `q(t+1) = q(t) + q̇(t)·Δt`, `q̇ = J*·K·e + (I − J*·J)·q̇₀`, `J* = Jᵀ(J·Jᵀ + k²·I)⁻¹`,
//! `q̇₀ = K₀·(q_des − q)`, computed with one damped solve per iteration as
//! `q̇ = q̇₀ + J*·(K·e − J·q̇₀)`.

use dh_model::Robot;
use kinematics::jacobian_unchecked;
use linalg::DenseBackend;

use crate::task::CompiledTask;
use crate::workspace::{AttemptEnd, Work};
use crate::{DlsParams, TaskError, Tolerance};

/// Runs one attempt from `w.q`. On return `w.q` holds the best iterate of the attempt and the
/// returned error is its error; the count is the number of steps taken.
pub(crate) fn attempt<B: DenseBackend>(
    robot: &Robot,
    w: &mut Work<B>,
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
        task.select_rows(w.kin.jacobian(), w.j.as_mut());
        let j = w.j.as_ref().submatrix(0, 0, m, n);
        for i in 0..m {
            w.r[i] = p.gain[task.rows[i]] * w.e[i];
        }
        match q_des {
            Some(qd) => {
                for k in 0..n {
                    w.qd0[k] = p.secondary_gain * (qd[k] - w.q[k]);
                }
                for i in 0..m {
                    let mut s = 0.0;
                    for k in 0..n {
                        s += j[(i, k)] * w.qd0[k];
                    }
                    w.r[i] -= s;
                }
            }
            None => w.qd0.fill(0.0),
        }
        if w.backend.dls_solve(j, &w.r[..m], p.damping, &mut w.dq).is_err() {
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
