//! Derivatives of the forward dynamics q̈ = M(q)⁻¹·(τ − τ′(q, q̇)) and the linearisation of
//! ẋ = f(x, τ), x = (q, q̇), from the analytic inverse-dynamics derivatives.

use dh_model::Robot;
use linalg::{DenseBackend, MatRef};

use crate::rnea_derivatives::derivatives_at_steps;
use crate::{DerivativesWorkspace, DynamicsError, RneaOptions, crba_unchecked};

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
/// RNEA pass and a Cholesky solve (the workspace's [`linalg::AutoBackend`]); then, since
/// `ID(q, q̇, FD(q, q̇, τ)) = τ`, `∂q̈/∂x = −M⁻¹·∂τ/∂x` at q̈ for x = q, q̇, with the analytic
/// ∂τ/∂x of [`rnea_derivatives`](crate::rnea_derivatives) (Carpentier & Mansard, RSS 2018,
/// §IV), and `∂q̈/∂τ = M⁻¹ = L⁻ᵀ·L⁻¹` from the Cholesky factor L (n³/2 multiply-adds). O(n³)
/// for M⁻¹ and the products with it, O(n²) otherwise. At a Coulomb kink (q̇_i = 0) the q̇ derivatives are the one-sided
/// values, flagged in [`FdDerivatives::coulomb_kink`].
///
/// `q`, `qd`, `tau`: length `robot.dof()`. Afterwards [`DerivativesWorkspace::dtau_dq`] and
/// [`DerivativesWorkspace::dtau_dqd`] hold the inverse-dynamics derivatives at q̈, and the
/// dynamics workspace ([`DerivativesWorkspace::dynamics`]) the mass matrix.
///
/// # Errors
/// [`DynamicsError::Input`] (wrong lengths, NaN/∞, a workspace of another robot size) as
/// [`rnea`](crate::rnea); [`DynamicsError::Linalg`] if M(q) is not positive definite.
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
/// [`DynamicsError::Linalg`] if M(q) is not positive definite.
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
    // M(q) (the CRBA sets the DH steps at q), the bias torques at those steps, q̈
    crba_unchecked(robot, &mut ws.dynamics, q, opts.motors);
    let zeros = std::mem::take(&mut ws.dynamics.zeros);
    crate::rnea::pass(robot, &mut ws.dynamics, qd, &zeros, opts, None);
    ws.dynamics.zeros = zeros;
    let DerivativesWorkspace { dynamics, backend, qdd, minv, chol, chol_inv_diag, .. } = ws;
    backend.cholesky(dynamics.mass_matrix())?;
    for ((a, &t), &b) in qdd[..n].iter_mut().zip(&tau[..n]).zip(&dynamics.tau[..n]) {
        *a = t - b;
    }
    backend.cholesky_solve_in_place(&mut qdd[..n])?;
    spd_inverse(dynamics.mass_matrix(), &mut chol[..n * n], &mut chol_inv_diag[..n], &mut minv[..n * n], n)?;
    // ∂τ/∂q, ∂τ/∂q̇ at q̈ (same steps), then ∂q̈/∂x = −M⁻¹·∂τ/∂x
    let qdd = std::mem::take(&mut ws.qdd);
    derivatives_at_steps(robot, ws, qd, &qdd, opts);
    ws.qdd = qdd;
    let DerivativesWorkspace { minv, dtau_dq, dtau_dqd, dqdd_dq, dqdd_dqd, .. } = ws;
    neg_products(
        &minv[..n * n],
        [&dtau_dq[..n * n], &dtau_dqd[..n * n]],
        [&mut dqdd_dq[..n * n], &mut dqdd_dqd[..n * n]],
        n,
    );
    Ok(())
}

/// M⁻¹ of the symmetric positive definite `m` (n × n) into `inv` (column-major), by
/// M⁻¹ = L⁻ᵀ·L⁻¹: the Cholesky factor L (left-looking, into `l`), W = L⁻¹ column by column
/// (forward substitution of e_j in AXPY form, from row j on: W is lower triangular), then the
/// lower triangle of Wᵀ·W as dot products of W's columns (4 independent sums), mirrored.
/// n³/2 multiply-adds without a dependency chain through the O(n³) loops, where n solves of
/// L·Lᵀ·x = e_j take n³ with a serial sum in each back substitution.
fn spd_inverse(
    m: MatRef<'_>,
    l: &mut [f64],
    inv_diag: &mut [f64],
    inv: &mut [f64],
    n: usize,
) -> Result<(), DynamicsError> {
    // L, lower triangle of the column-major `l`
    for c in 0..n {
        for r in c..n {
            l[c * n + r] = m[(r, c)];
        }
    }
    for c in 0..n {
        let (done, rest) = l.split_at_mut(c * n);
        let col = &mut rest[c..n];
        for p in 0..c {
            let lp = &done[p * n + c..(p + 1) * n];
            let f = lp[0];
            for (x, &y) in col.iter_mut().zip(lp) {
                *x -= f * y;
            }
        }
        let pivot = col[0];
        if !(pivot.is_finite() && pivot > 0.0) {
            return Err(linalg::LinalgError::NotPositiveDefinite { index: c, pivot }.into());
        }
        let d = pivot.sqrt();
        col[0] = d;
        inv_diag[c] = 1.0 / d;
        let inv_d = inv_diag[c];
        for x in &mut col[1..] {
            *x *= inv_d;
        }
    }
    // W = L⁻¹ into `inv` (lower triangle; column j solves L·w = e_j from row j on)
    for j in 0..n {
        let w = &mut inv[j * n..(j + 1) * n];
        w[..j].fill(0.0);
        w[j] = 1.0;
        w[j + 1..].fill(0.0);
        for c in j..n {
            let y = w[c] * inv_diag[c];
            w[c] = y;
            let col = &l[c * n + c + 1..(c + 1) * n];
            for (wi, &li) in w[c + 1..].iter_mut().zip(col) {
                *wi -= li * y;
            }
        }
    }
    // L is no longer needed: W moves there, M⁻¹ = Wᵀ·W lands in `inv`
    l.copy_from_slice(&inv[..n * n]);
    for j in 0..n {
        for i in j..n {
            // (Wᵀ·W)_ij = Σ_{k ≥ i} W_ki·W_kj (W_ki = 0 for k < i)
            let v = dot4(&l[j * n + i..(j + 1) * n], &l[i * n + i..(i + 1) * n]);
            inv[j * n + i] = v;
            inv[i * n + j] = v;
        }
    }
    Ok(())
}

/// `a·b` with four independent partial sums (the loop vectorises; no serial chain).
#[inline(always)]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// `x = −a·b` and `y = −a·c`, all n × n column-major. Blocks of 4 rows of a column of x
/// and y are accumulated in registers over the columns of a (each column of a loaded once for
/// both products), then stored.
fn neg_products(a: &[f64], [b, c]: [&[f64]; 2], [x, y]: [&mut [f64]; 2], n: usize) {
    const R: usize = 4;
    for j in 0..n {
        let (b_j, c_j) = (&b[j * n..(j + 1) * n], &c[j * n..(j + 1) * n]);
        let (x_j, y_j) = (&mut x[j * n..(j + 1) * n], &mut y[j * n..(j + 1) * n]);
        let full = n / R * R;
        for r0 in (0..full).step_by(R) {
            let (mut u, mut v) = ([0.0; R], [0.0; R]);
            for k in 0..n {
                let col: &[f64; R] = a[k * n + r0..k * n + r0 + R].try_into().expect("R rows");
                let (s, t) = (b_j[k], c_j[k]);
                for l in 0..R {
                    u[l] += col[l] * s;
                    v[l] += col[l] * t;
                }
            }
            for l in 0..R {
                x_j[r0 + l] = -u[l];
                y_j[r0 + l] = -v[l];
            }
        }
        for r in full..n {
            let (mut u, mut v) = (0.0, 0.0);
            for k in 0..n {
                let e = a[k * n + r];
                u += e * b_j[k];
                v += e * c_j[k];
            }
            x_j[r] = -u;
            y_j[r] = -v;
        }
    }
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
