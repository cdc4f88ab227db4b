//! Forward dynamics by the RNEA-column method of the Advanced Robotics report this project reproduces: M(q) from n RNEA columns, τ′ from one RNEA call with
//! q̈ = 0, then a Cholesky solve (Siciliano et al. 2009, §7.6: "the inertia matrix …
//! column by column"; Walker & Orin 1982, method 1).

use crate::{RneaOptions, mass_matrix_rnea_unchecked};
use dh_model::Robot;

use crate::fd_workspace::{dense_forward_dynamics, qdd_or_nan};
use crate::{DynamicsError, FdWorkspace};

/// Forward dynamics `q̈ = M(q)⁻¹·(τ − τ′(q, q̇))` with M(q) from n RNEA columns
/// ([`mass_matrix_rnea`](crate::mass_matrix_rnea)) and τ′ = C(q, q̇)·q̇ + g(q)
/// (+ friction) from RNEA with q̈ = 0, then `L·Lᵀ = M`, two triangular solves.
///
/// M is *solved with*, never inverted (the report computes M⁻¹): a Cholesky factorisation plus
/// two triangular solves costs n³/6 + 2n² flops against ≈ n³ + n² for an inverse and a
/// product, it is backward stable (the error is that of a nearby M, whatever the condition
/// number), and it reports an indefinite M (a broken model) instead of returning garbage.
///
/// `q`, `qd`, `tau`: length `robot.dof()` (rad or m, rad/s or m/s, N·m or N, link side).
/// `opts`: gravity, friction (evaluated at `qd`, subtracted from τ) and rotors (every rotor
/// model, the full one included). O(n³) overall (n RNEA passes of O(n) each make M in
/// O(n²)). The result lands in the workspace ([`FdWorkspace::qdd`]).
///
/// # Errors
/// [`DynamicsError::Input`] for a bad vector or a workspace built for another robot size;
/// [`DynamicsError::Linalg`] if M is not positive definite (a joint without inertia).
pub fn fd_rnea_columns<'w>(
    robot: &Robot,
    ws: &'w mut FdWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, q, qd, tau)?;
    dense_forward_dynamics(robot, ws, q, qd, tau, opts, mass_matrix_rnea_unchecked)?;
    Ok(&ws.qdd)
}

/// [`fd_rnea_columns`] without the input checks (as [`fd_crba_unchecked`](crate::fd_crba_unchecked):
/// wrong lengths panic, NaN propagates, an indefinite M gives NaN accelerations).
pub fn fd_rnea_columns_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut FdWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    let r = dense_forward_dynamics(robot, ws, q, qd, tau, opts, mass_matrix_rnea_unchecked);
    qdd_or_nan(ws, r)
}
