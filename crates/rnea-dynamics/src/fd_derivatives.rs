//! Derivatives of the forward dynamics q̈ = M(q)⁻¹·(τ − τ′(q, q̇)) and the linearisation of
//! ẋ = f(x, τ), x = (q, q̇), from the analytic inverse-dynamics derivatives.

use dh_model::Robot;
use linalg::MatRef;

use crate::matmul::matmul2;
use crate::rnea_derivatives::derivatives_at_steps;
use crate::{DerivativesWorkspace, DynamicsError, RneaOptions};

/// The result of [`forward_dynamics_derivatives`]: borrows into the [`DerivativesWorkspace`].
#[derive(Debug, Clone, Copy)]
pub struct FdDerivatives<'w> {
    /// ∂q̈/∂q (n × n, row i = q̈_i, column j = q_j).
    pub dqdd_dq: MatRef<'w>,
    /// ∂q̈/∂q̇ (n × n).
    pub dqdd_dqd: MatRef<'w>,
    /// ∂q̈/∂τ = M(q)⁻¹ (n × n, symmetric).
    pub dqdd_dtau: MatRef<'w>,
    /// q̈ itself, the forward dynamics at (q, q̇, τ) (length n).
    pub qdd: &'w [f64],
    /// Per joint: at a Coulomb kink (q̇_i = 0, friction on, nonzero level): column i of
    /// ∂q̈/∂q̇ is the one-sided value (see [`rnea_derivatives`](crate::rnea_derivatives)).
    pub coulomb_kink: &'w [bool],
}

/// Partial derivatives of the forward dynamics `q̈ = M(q)⁻¹·(τ − C(q,q̇)·q̇ − g(q) − τ_f(q̇))`
/// with respect to q, q̇ and τ, for the model `opts` selects (as [`rnea`](crate::rnea)).
///
/// q̈ comes from the mass matrix by the CRBA ([`crba`](crate::crba)), the bias torques by one
/// RNEA pass and one sweep of the bordered matrix `[M  τ − τ′]` (Goodnight's sweep operator:
/// `∂q̈/∂τ = M⁻¹` and q̈ together, n³ multiply-adds over whole SIMD columns); then, since
/// `ID(q, q̇, FD(q, q̇, τ)) = τ`, `∂q̈/∂x = −M⁻¹·∂τ/∂x` at q̈ for x = q, q̇, with the analytic
/// ∂τ/∂x of [`rnea_derivatives`](crate::rnea_derivatives) (Carpentier & Mansard, RSS 2018,
/// §IV), the two products by a register-blocked kernel. The dense kernels run at the SIMD
/// width of the CPU (AVX-512 or AVX2 with fused multiply-adds on x86-64, chosen at run time). O(n³) for
/// M⁻¹ and the products with it, O(n²) otherwise. At a Coulomb kink (q̇_i = 0) the q̇
/// derivatives are the one-sided values, flagged in [`FdDerivatives::coulomb_kink`].
///
/// `q`, `qd`, `tau`: length `robot.dof()`. Afterwards [`DerivativesWorkspace::dtau_dq`] and
/// [`DerivativesWorkspace::dtau_dqd`] hold the inverse-dynamics derivatives at q̈, and the
/// dynamics workspace ([`DerivativesWorkspace::dynamics`]) the mass matrix.
///
/// # Errors
/// [`DynamicsError::Input`] (wrong lengths, NaN/∞, a workspace of another robot size) as
/// [`rnea`](crate::rnea); [`DynamicsError::Linalg`] ([`linalg::LinalgError::NotPositiveDefinite`]) if a pivot of
/// M(q) is not positive.
pub fn forward_dynamics_derivatives<'w>(
    robot: &Robot,
    ws: &'w mut DerivativesWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<FdDerivatives<'w>, DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd), ("tau", tau)])?;
    forward_dynamics_derivatives_unchecked(robot, ws, q, qd, tau, opts)
}

/// [`forward_dynamics_derivatives`] without the input checks.
///
/// # Errors
/// [`DynamicsError::Linalg`] ([`linalg::LinalgError::NotPositiveDefinite`]) if a pivot of
/// M(q) is not positive.
pub fn forward_dynamics_derivatives_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DerivativesWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<FdDerivatives<'w>, DynamicsError> {
    compute(robot, ws, q, qd, tau, opts)?;
    let n = ws.dof();
    Ok(FdDerivatives {
        dqdd_dq: MatRef::from_column_major_slice(&ws.dqdd_dq, n, n),
        dqdd_dqd: MatRef::from_column_major_slice(&ws.dqdd_dqd, n, n),
        dqdd_dtau: MatRef::from_column_major_slice(&ws.minv, n, n),
        qdd: &ws.qdd,
        coulomb_kink: &ws.coulomb_kink,
    })
}

fn compute(
    robot: &Robot,
    ws: &mut DerivativesWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<(), DynamicsError> {
    let n = ws.dof();
    // the DH steps at q, M(q) and the bias torques there, q̈
    ws.dynamics.update_steps(q);
    crate::crba::crba_at_dh(&mut ws.dynamics, opts.motors);
    let zeros = std::mem::take(&mut ws.dynamics.zeros);
    crate::rnea::pass(robot, &mut ws.dynamics, qd, &zeros, opts, None);
    ws.dynamics.zeros = zeros;
    let DerivativesWorkspace { dynamics, qdd, minv, inverse, .. } = ws;
    for ((a, &t), &b) in qdd[..n].iter_mut().zip(&tau[..n]).zip(&dynamics.tau[..n]) {
        *a = t - b;
    }
    // M⁻¹ and q̈ = M⁻¹·(τ − τ′) in one sweep
    inverse.sweep(&dynamics.mass[..n * n], &mut minv[..n * n], &mut qdd[..n])?;
    // ∂τ/∂q, ∂τ/∂q̇ at q̈ (same steps), then ∂q̈/∂x = −M⁻¹·∂τ/∂x
    let qdd = std::mem::take(&mut ws.qdd);
    derivatives_at_steps(robot, ws, qd, &qdd, opts);
    ws.qdd = qdd;
    let DerivativesWorkspace { inverse, dtau_dq, dtau_dqd, dqdd_dq, dqdd_dqd, .. } = ws;
    let (neg_minv, ld) = inverse.neg_inverse();
    matmul2(neg_minv, ld, [&dtau_dq[..n * n], &dtau_dqd[..n * n]], [&mut dqdd_dq[..n * n], &mut dqdd_dqd[..n * n]], n);
    Ok(())
}

/// The result of [`linearize`]: borrows into the [`DerivativesWorkspace`].
#[derive(Debug, Clone, Copy)]
pub struct Linearization<'w> {
    /// A = ∂f/∂x (2n × 2n) = `[[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`.
    pub a: MatRef<'w>,
    /// B = ∂f/∂τ (2n × n) = `[[0], [M⁻¹]]`.
    pub b: MatRef<'w>,
    /// q̈ at the point (the lower half of f(x, τ); the upper half is q̇).
    pub qdd: &'w [f64],
    /// Per joint: at a Coulomb kink (see [`FdDerivatives::coulomb_kink`]).
    pub coulomb_kink: &'w [bool],
}

/// Linearisation of the state-space dynamics `ẋ = f(x, τ) = (q̇, q̈(q, q̇, τ))`, x = (q, q̇), at
/// (q, q̇, τ): `δẋ ≈ A·δx + B·δτ` with A (2n × 2n) and B (2n × n) dense, from
/// [`forward_dynamics_derivatives`]. For control design (LQR, MPC) and stability analysis:
/// the eigenvalues of A at an equilibrium (τ = g(q), q̇ = 0) are the local modes.
///
/// # Errors
/// As [`forward_dynamics_derivatives`].
pub fn linearize<'w>(
    robot: &Robot,
    ws: &'w mut DerivativesWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<Linearization<'w>, DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd), ("tau", tau)])?;
    compute(robot, ws, q, qd, tau, opts)?;
    let n = ws.dof();
    let m = 2 * n;
    let DerivativesWorkspace { lin_a, lin_b, dqdd_dq, dqdd_dqd, minv, .. } = ws;
    for c in 0..n {
        let (top, bottom) = lin_a[c * m..(c + 1) * m].split_at_mut(n);
        top.fill(0.0);
        bottom.copy_from_slice(&dqdd_dq[c * n..(c + 1) * n]);
        let (top, bottom) = lin_a[(n + c) * m..(n + c + 1) * m].split_at_mut(n);
        top.fill(0.0);
        top[c] = 1.0;
        bottom.copy_from_slice(&dqdd_dqd[c * n..(c + 1) * n]);
        let (top, bottom) = lin_b[c * m..(c + 1) * m].split_at_mut(n);
        top.fill(0.0);
        bottom.copy_from_slice(&minv[c * n..(c + 1) * n]);
    }
    Ok(Linearization {
        a: MatRef::from_column_major_slice(&ws.lin_a, m, m),
        b: MatRef::from_column_major_slice(&ws.lin_b, m, n),
        qdd: &ws.qdd,
        coulomb_kink: &ws.coulomb_kink,
    })
}
