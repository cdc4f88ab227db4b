//! Forward dynamics by a method chosen at run time.

use dh_model::Robot;
use rnea_dynamics::RneaOptions;

use crate::{FdWorkspace, SimError, aba_supports, aba_unchecked, fd_crba_unchecked, fd_rnea_columns_unchecked};

/// How forward dynamics is computed. All methods give the same q̈ to rounding: the tests check
/// 1e-10 relative agreement with each other and with the reference data's `qdd_fd`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FdMethod {
    /// The seed's method: M from n RNEA columns + Cholesky ([`fd_rnea_columns`](crate::fd_rnea_columns)), O(n³).
    RneaColumns,
    /// CRBA + Cholesky ([`fd_crba`](crate::fd_crba)), O(n³) but with a small constant.
    Crba,
    /// Articulated-body algorithm ([`aba`](crate::aba)), O(n); not for the full rotor model.
    Aba,
    /// ABA where it supports the model and n ≥ [`AUTO_ABA_MIN_DOF`], CRBA + Cholesky otherwise
    /// (the full rotor model).
    #[default]
    Auto,
}

/// Smallest number of joints from which [`FdMethod::Auto`] takes the ABA. Measured
/// (`cargo bench --bench forward_dynamics`, and the `fd_timing` example) on puma560, panda and
/// planar chains of 3 … 100 links, the DH-specialised ABA is faster than CRBA + Cholesky at
/// every size (planar3: ≈ 250 vs 290 ns; puma560: ≈ 590 vs 780 ns), so it is taken whenever it
/// supports the model.
pub const AUTO_ABA_MIN_DOF: usize = 1;

impl FdMethod {
    /// The concrete method `self` stands for on `robot` with `opts` (resolves `Auto`).
    #[must_use]
    pub fn resolve(self, robot: &Robot, opts: RneaOptions) -> FdMethod {
        match self {
            FdMethod::Auto if robot.dof() >= AUTO_ABA_MIN_DOF && aba_supports(robot, opts) => FdMethod::Aba,
            FdMethod::Auto => FdMethod::Crba,
            m => m,
        }
    }

    /// Short name (`"rnea_columns"`, `"crba"`, `"aba"`, `"auto"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            FdMethod::RneaColumns => "rnea_columns",
            FdMethod::Crba => "crba",
            FdMethod::Aba => "aba",
            FdMethod::Auto => "auto",
        }
    }
}

impl std::str::FromStr for FdMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "rnea_columns" | "rnea" => Ok(FdMethod::RneaColumns),
            "crba" => Ok(FdMethod::Crba),
            "aba" => Ok(FdMethod::Aba),
            "auto" => Ok(FdMethod::Auto),
            _ => Err(format!("unknown forward-dynamics method `{s}` (rnea_columns, crba, aba, auto)")),
        }
    }
}

/// Forward dynamics q̈(q, q̇, τ) by `method`: the q̈ that solves
/// `τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) + friction(q̇)` with the terms `opts` selects.
///
/// `q`, `qd`, `tau`: length `robot.dof()` (rad or m, rad/s or m/s, N·m or N, link side).
/// The result (rad/s² or m/s², length n) lands in [`FdWorkspace::qdd`].
///
/// # Errors
/// [`SimError::Input`], [`SimError::WorkspaceMismatch`], [`SimError::Linalg`] (M not positive
/// definite), and for [`FdMethod::Aba`] [`SimError::Unsupported`] (full rotor model) or
/// [`SimError::Singular`].
pub fn forward_dynamics<'w>(
    robot: &Robot,
    ws: &'w mut FdWorkspace,
    method: FdMethod,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], SimError> {
    ws.check(robot, q, qd, tau)?;
    let method = method.resolve(robot, opts);
    if method == FdMethod::Aba && !aba_supports(robot, opts) {
        return Err(SimError::Unsupported { algorithm: "aba", feature: "the full rotor model (rotor coupling)" });
    }
    forward_dynamics_unchecked(robot, ws, method, q, qd, tau, opts)?;
    Ok(&ws.qdd)
}

/// [`forward_dynamics`] without the input checks; `method` must be resolved already (`Auto`
/// is resolved here again) and supported.
///
/// # Errors
/// [`SimError::Linalg`] (M not positive definite), [`SimError::Singular`] (ABA, D_i ≤ 0).
pub fn forward_dynamics_unchecked(
    robot: &Robot,
    ws: &mut FdWorkspace,
    method: FdMethod,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<(), SimError> {
    match method.resolve(robot, opts) {
        FdMethod::RneaColumns => fd_rnea_columns_unchecked(robot, ws, q, qd, tau, opts),
        FdMethod::Crba | FdMethod::Auto => fd_crba_unchecked(robot, ws, q, qd, tau, opts),
        FdMethod::Aba => {
            aba_unchecked(robot, &mut ws.aba, q, qd, tau, opts);
            if let Some(joint) = ws.aba.d_pivots().iter().rposition(|d| !d.is_finite() || *d <= 0.0) {
                return Err(SimError::Singular { joint, pivot: ws.aba.d_pivots()[joint] });
            }
            ws.qdd.copy_from_slice(ws.aba.qdd());
            Ok(())
        }
    }
}
