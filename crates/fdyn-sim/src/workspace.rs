use dh_model::Robot;
use linalg::{AutoBackend, DenseBackend, Mat};
use rnea_dynamics::{DynamicsWorkspace, Motors, RneaOptions, bias_torques_unchecked};

use crate::{AbaWorkspace, SimError};

/// Every buffer of the forward-dynamics algorithms for one robot size: the inverse-dynamics
/// workspace (RNEA, CRBA, energies), the articulated-body buffers, a Cholesky backend sized
/// once, and the result. Built once; no forward-dynamics call allocates afterwards.
#[derive(Debug)]
pub struct FdWorkspace {
    pub(crate) n: usize,
    /// Inverse-dynamics buffers (rnea-dynamics).
    pub(crate) dynamics: DynamicsWorkspace,
    /// Articulated-body buffers.
    pub(crate) aba: AbaWorkspace,
    /// Dense Cholesky factor storage.
    pub(crate) backend: AutoBackend,
    /// A copy of M(q) that callers may modify (locked joints in the simulator), n × n.
    pub(crate) mass: Mat,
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
            aba: AbaWorkspace::new(robot),
            backend: AutoBackend::with_capacity(n, 1),
            mass: Mat::zeros(n, n),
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

    /// The inverse-dynamics workspace inside (for energies, RNEA round trips).
    pub fn dynamics(&mut self) -> &mut DynamicsWorkspace {
        &mut self.dynamics
    }

    pub(crate) fn check(&self, robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64]) -> Result<(), SimError> {
        if self.n != robot.dof() {
            return Err(SimError::WorkspaceMismatch { workspace: self.n, robot: robot.dof() });
        }
        robot.check_vector("q", q)?;
        robot.check_vector("qd", qd)?;
        robot.check_vector("tau", tau)?;
        Ok(())
    }
}

/// A mass-matrix algorithm of rnea-dynamics (CRBA or RNEA columns), unchecked form.
pub(crate) type MassMatrixFn = for<'w> fn(&Robot, &'w mut DynamicsWorkspace, &[f64], Motors) -> linalg::MatRef<'w>;

/// The dense forward-dynamics body shared by [`fd_crba`](crate::fd_crba) and
/// [`fd_rnea_columns`](crate::fd_rnea_columns): τ′ by one RNEA pass with q̈ = 0 into
/// `ws.bias`, M by `mass`, then `q̈ = M⁻¹(τ − τ′)` by a Cholesky solve into `ws.qdd`.
pub(crate) fn dense_forward_dynamics(
    robot: &Robot,
    ws: &mut FdWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
    mass: MassMatrixFn,
) -> Result<(), SimError> {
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
