//! Coulomb friction at q̇ = 0: stick–slip handling by locking joints (Karnopp, *Computer
//! simulation of stick-slip friction in mechanical dynamic systems*, J. Dyn. Syst. Meas.
//! Control 107, 1985, generalised to coupled joints by solving the locked system).
//!
//! Friction enters the simulation as a link-side torque τ_f with `M·q̈ + C·q̇ + g + τ_f = τ_act`:
//! * a **moving** joint (q̇_i ≠ 0) feels `(G²B + B_link)·q̇_i + Tc_i(q̇_i)`;
//! * a **stuck** joint has q̇_i = 0 and q̈_i = 0, and τ_f,i is whatever holds it — the holding
//!   torque `h_i = τ_act,i − bias_i − (M·q̈)_i` of the system with every stuck joint locked —
//!   as long as it lies in the static band `Tc⁻_i ≤ h_i ≤ Tc⁺_i`;
//! * a joint at q̇_i = 0 that breaks away starts moving in the direction of h_i, against the
//!   kinetic level Tc± of that direction.
//!
//! Transitions happen between time steps only (the integrator sees a smooth right-hand side
//! within a step): a joint whose velocity reaches or crosses zero during a step, or a stuck
//! one, is a candidate; all candidates are locked and the one whose holding torque leaves its
//! band by most is released, repeatedly, until every locked joint holds. A joint that sticks
//! has its residual velocity (at most |q̈|·Δt) set to zero and the kinetic energy this removes
//! is booked as dissipated. No chattering: a stuck joint stays exactly at rest while its
//! holding torque is in the band; a joint reverses only if the torque exceeds the Coulomb level.

use dh_model::Robot;
use linalg::{DenseBackend, Mat};
use rnea_dynamics::{RneaOptions, bias_torques_unchecked, crba_unchecked};

use crate::{FdWorkspace, SimError};

/// Joint accelerations with the joints `locked` held at q̈_i = 0 (their q̇_i must be 0), and the
/// holding torques of the locked joints written into `fric` (the free joints' `fric` entries
/// are used as their friction torques). `masked` is n × n scratch.
///
/// Solves `M_FF·q̈_F = τ_F − τ_f,F − bias_F` through the full n × n matrix with the locked rows
/// and columns replaced by the identity (so one Cholesky of fixed size serves every set).
pub(crate) fn locked_accelerations(
    robot: &Robot,
    ws: &mut FdWorkspace,
    masked: &mut Mat,
    locked: &[bool],
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    fric: &mut [f64],
    opts: RneaOptions,
) -> Result<(), SimError> {
    let n = ws.n;
    let inner = RneaOptions { friction: false, ..opts };
    let bias = bias_torques_unchecked(robot, &mut ws.dynamics, q, qd, inner);
    ws.bias.copy_from_slice(bias);
    let m = crba_unchecked(robot, &mut ws.dynamics, q, opts.motors);
    for c in 0..n {
        for r in 0..n {
            let v = m[(r, c)];
            ws.mass[(r, c)] = v;
            masked[(r, c)] = if locked[r] || locked[c] { if r == c { 1.0 } else { 0.0 } } else { v };
        }
    }
    for i in 0..n {
        ws.qdd[i] = if locked[i] { 0.0 } else { tau[i] - fric[i] - ws.bias[i] };
    }
    ws.backend.cholesky(masked.as_ref())?;
    ws.backend.cholesky_solve_in_place(&mut ws.qdd)?;
    for i in 0..n {
        if locked[i] {
            let mut s = 0.0;
            for j in 0..n {
                s += ws.mass[(i, j)] * ws.qdd[j];
            }
            fric[i] = tau[i] - ws.bias[i] - s;
        }
    }
    Ok(())
}

/// How far a holding torque `h` lies outside the static band `[tc_neg, tc_pos]` (0 inside).
#[inline]
pub(crate) fn band_excess(h: f64, [tc_pos, tc_neg]: [f64; 2]) -> f64 {
    if h > tc_pos {
        h - tc_pos
    } else if h < tc_neg {
        tc_neg - h
    } else {
        0.0
    }
}
