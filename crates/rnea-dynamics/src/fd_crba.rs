//! Forward dynamics by the composite-rigid-body algorithm and a Cholesky solve (Featherstone
//! 2008, ch. 6: "the joint-space inertia matrix", §6.5 sparse factorisation aside).

use crate::{RneaOptions, crba_unchecked};
use dh_model::Robot;

use crate::fd_workspace::{dense_forward_dynamics, qdd_or_nan};
use crate::{DynamicsError, FdWorkspace};

/// Forward dynamics `q̈ = M(q)⁻¹·(τ − τ′(q, q̇))` with M(q) by the composite-rigid-body
/// algorithm ([`crba`](crate::crba), O(n²)) and τ′ = C·q̇ + g (+ friction) by one RNEA
/// pass with q̈ = 0, solved by Cholesky (`L·Lᵀ = M`; solved with, not inverted: see
/// [`fd_rnea_columns`](crate::fd_rnea_columns)). Pinocchio's `crba` + `nonLinearEffects` +
/// `cholesky::solve`.
///
/// Supports every model feature, Siciliano's full rotor model included. `q`, `qd`, `tau`:
/// length `robot.dof()`; the result lands in [`FdWorkspace::qdd`].
///
/// # Errors
/// [`DynamicsError::Input`] for a bad vector or a workspace built for another robot size;
/// [`DynamicsError::Linalg`] if M is not positive definite.
pub fn fd_crba<'w>(
    robot: &Robot,
    ws: &'w mut FdWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, q, qd, tau)?;
    dense_forward_dynamics(robot, ws, q, qd, tau, opts, crba_unchecked)?;
    Ok(&ws.qdd)
}

/// [`fd_crba`] without the input checks, for hot loops whose inputs are known to be valid:
/// wrong lengths panic, NaN propagates, and a mass matrix that is not positive definite gives
/// NaN accelerations instead of an error.
pub fn fd_crba_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut FdWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    let r = dense_forward_dynamics(robot, ws, q, qd, tau, opts, crba_unchecked);
    qdd_or_nan(ws, r)
}
