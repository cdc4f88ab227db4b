//! Forward dynamics q̈(q, q̇, τ) by a method chosen at run time ([`FdMethod`]): the one
//! function that dispatches it, [`forward_dynamics`].

use dh_model::Robot;

use crate::crba::crba_at_last_dh;
use crate::fd_workspace::{dense_forward_dynamics, qdd_or_nan};
use crate::{DynamicsError, FdWorkspace, RneaOptions, aba_supports, aba_unchecked, mass_matrix_rnea_unchecked};

/// How forward dynamics is computed. All methods give the same q̈ to rounding: the tests check
/// 1e-10 relative agreement with each other and with the reference data's `qdd_fd`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FdMethod {
    /// The method of the Advanced Robotics report this project reproduces (Siciliano et al.
    /// 2009, §7.6; Walker & Orin 1982, method 1): M(q) from n RNEA columns
    /// ([`mass_matrix_rnea`](crate::mass_matrix_rnea)), τ′ = C(q, q̇)·q̇ + g(q) (+ friction)
    /// from RNEA with q̈ = 0, then `L·Lᵀ = M` and two triangular solves. M is *solved with*,
    /// never inverted (the report computes M⁻¹): a Cholesky factorisation and two solves cost
    /// n³/6 + 2n² flops against ≈ n³ + n² for an inverse and a product, are backward stable,
    /// and report an indefinite M (a broken model). O(n³). Every rotor model.
    RneaColumns,
    /// M(q) by the composite-rigid-body algorithm ([`crba`](crate::crba), O(n²)) and τ′ by one
    /// RNEA pass with q̈ = 0, solved by Cholesky (Pinocchio's `crba` + `nonLinearEffects` +
    /// `cholesky::solve`). Every rotor model.
    Crba,
    /// Articulated-body algorithm ([`aba`](crate::aba)), O(n); not for the full rotor
    /// model.
    Aba,
    /// ABA where it supports the model, CRBA + Cholesky otherwise (the full rotor model). The
    /// DH-specialised ABA is faster than CRBA + Cholesky on every benchmarked robot (puma560,
    /// panda, planar chains of 1 … 100 links: `cargo xtask bench`), so no size threshold.
    #[default]
    Auto,
}

impl FdMethod {
    /// The concrete method `self` stands for on `robot` with `opts` (resolves `Auto`).
    #[must_use]
    pub fn resolve(self, robot: &Robot, opts: RneaOptions) -> FdMethod {
        match self {
            FdMethod::Auto if aba_supports(robot, opts) => FdMethod::Aba,
            FdMethod::Auto => FdMethod::Crba,
            m => m,
        }
    }

    /// [`FdMethod::resolve`], if the method supports `robot` with `opts`.
    ///
    /// # Errors
    /// [`DynamicsError::Unsupported`] for [`FdMethod::Aba`] on a model it does not support.
    pub fn resolve_supported(self, robot: &Robot, opts: RneaOptions) -> Result<FdMethod, DynamicsError> {
        let method = self.resolve(robot, opts);
        if method == FdMethod::Aba && !aba_supports(robot, opts) {
            return Err(DynamicsError::Unsupported {
                algorithm: "aba",
                feature: "the full rotor model (rotor coupling)",
            });
        }
        Ok(method)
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
/// [`DynamicsError::Input`] for a bad vector or a workspace built for another robot size,
/// [`DynamicsError::Linalg`] (M not positive definite), and for [`FdMethod::Aba`]
/// [`DynamicsError::Unsupported`] (full rotor model) or [`DynamicsError::Singular`].
pub fn forward_dynamics<'w>(
    robot: &Robot,
    ws: &'w mut FdWorkspace,
    method: FdMethod,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, q, qd, tau)?;
    let method = method.resolve_supported(robot, opts)?;
    forward_dynamics_core(robot, ws, method, q, qd, tau, opts)?;
    Ok(&ws.qdd)
}

/// [`forward_dynamics`] without the input checks, for hot loops whose inputs are known to be
/// valid (`method` must be supported; `Auto` is resolved here again): wrong lengths panic, NaN
/// propagates, and where the checked form reports a numerical failure (M not positive
/// definite, a joint without inertia) every acceleration is NaN.
pub fn forward_dynamics_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut FdWorkspace,
    method: FdMethod,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    let r = forward_dynamics_core(robot, ws, method, q, qd, tau, opts);
    qdd_or_nan(ws, r)
}

/// [`forward_dynamics`] without the input checks but with the numerical failures reported:
/// the evaluation behind [`forward_dynamics`], [`forward_dynamics_unchecked`] and the
/// simulator of `fdyn-sim`, which checks its state once per step.
///
/// # Errors
/// [`DynamicsError::Linalg`] (M not positive definite), [`DynamicsError::Singular`] (ABA,
/// D_i ≤ 0).
pub fn forward_dynamics_core(
    robot: &Robot,
    ws: &mut FdWorkspace,
    method: FdMethod,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<(), DynamicsError> {
    match method.resolve(robot, opts) {
        FdMethod::RneaColumns => dense_forward_dynamics(robot, ws, q, qd, tau, opts, mass_matrix_rnea_unchecked),
        // the bias pass leaves the DH variables at q in the workspace
        FdMethod::Crba | FdMethod::Auto => dense_forward_dynamics(robot, ws, q, qd, tau, opts, crba_at_last_dh),
        FdMethod::Aba => {
            let qdd = aba_unchecked(robot, &mut ws.dynamics, q, qd, tau, opts);
            ws.qdd.copy_from_slice(qdd);
            ws.dynamics.check_articulated_inertias()
        }
    }
}
