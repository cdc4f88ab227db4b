//! The forward-dynamics workspace: the rigid-body buffers, a Cholesky backend and the result.

use crate::{DynamicsError, DynamicsWorkspace, Motors, RneaOptions, bias_torques_unchecked};
use dh_model::Robot;
use linalg::{AutoBackend, DenseBackend};

/// Every buffer of the forward-dynamics algorithms for one robot size: the rigid-body
/// workspace (RNEA, CRBA, ABA, energies), a Cholesky backend sized once, and the result.
/// Built once; no forward-dynamics call allocates afterwards.
#[derive(Debug)]
pub struct FdWorkspace {
    pub(crate) n: usize,
    /// Rigid-body buffers (RNEA, CRBA, ABA).
    pub(crate) dynamics: DynamicsWorkspace,
    /// Dense Cholesky factor storage.
    pub(crate) backend: AutoBackend,
    /// Bias torques of the last evaluation, length n.
    pub(crate) bias: Vec<f64>,
    /// Result: joint accelerations, length n (rad/s² or m/s²).
    pub(crate) qdd: Vec<f64>,
}

impl FdWorkspace {
    /// Buffers for `robot`.
    #[must_use]
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        Self {
            n,
            dynamics: DynamicsWorkspace::new(robot),
            backend: AutoBackend::with_capacity(n),
            bias: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// Number of joints the workspace was built for.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Joint accelerations of the last forward-dynamics call (length n).
    #[must_use]
    pub fn qdd(&self) -> &[f64] {
        &self.qdd
    }

    /// The rigid-body workspace inside (for energies, RNEA round trips).
    pub fn dynamics(&mut self) -> &mut DynamicsWorkspace {
        &mut self.dynamics
    }

    pub(crate) fn check(&self, robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64]) -> Result<(), DynamicsError> {
        self.dynamics.check(robot, [("q", q), ("qd", qd), ("tau", tau)])
    }
}

/// A mass-matrix algorithm of rnea-dynamics (CRBA or RNEA columns), unchecked form.
pub(crate) type MassMatrixFn = for<'w> fn(&Robot, &'w mut DynamicsWorkspace, &[f64], Motors) -> linalg::MatRef<'w>;

/// The dense forward-dynamics body of [`FdMethod::Crba`](crate::FdMethod::Crba) and
/// [`FdMethod::RneaColumns`](crate::FdMethod::RneaColumns): τ′ by one RNEA pass with q̈ = 0 into
/// `ws.bias`, M by `mass` (called after that pass, at the same q), then `q̈ = M⁻¹(τ − τ′)` by a Cholesky solve into `ws.qdd`.
///
/// # Errors
/// [`DynamicsError::Linalg`] if M is not positive definite.
pub(crate) fn dense_forward_dynamics(
    robot: &Robot,
    ws: &mut FdWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
    mass: MassMatrixFn,
) -> Result<(), DynamicsError> {
    let bias = bias_torques_unchecked(robot, &mut ws.dynamics, q, qd, opts);
    ws.bias.copy_from_slice(bias);
    for ((x, t), b) in ws.qdd.iter_mut().zip(tau).zip(bias) {
        *x = t - b;
    }
    let m = mass(robot, &mut ws.dynamics, q, opts.motors);
    ws.backend.cholesky(m)?;
    ws.backend.cholesky_solve_in_place(&mut ws.qdd)?;
    Ok(())
}

/// What an `_unchecked` forward-dynamics twin returns: the accelerations of a successful
/// evaluation, or NaN in every entry where the checked form reports a numerical failure (a
/// mass matrix that is not positive definite, a joint without inertia).
#[inline]
pub(crate) fn qdd_or_nan(ws: &mut FdWorkspace, r: Result<(), DynamicsError>) -> &[f64] {
    if r.is_err() {
        ws.qdd.fill(f64::NAN);
    }
    &ws.qdd
}
