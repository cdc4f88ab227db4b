//! Buffers of the dynamics derivatives ([`rnea_derivatives`](crate::rnea_derivatives),
//! [`forward_dynamics_derivatives`](crate::forward_dynamics_derivatives),
//! [`linearize`](crate::linearize)).

use dh_model::Robot;
use linalg::{M3, MatRef, V3};

use crate::rnea_derivatives::{Composite, Force};
use crate::spatial::generic::SymBody;
use crate::spd_inverse::SpdInverse;
use crate::{DynamicsError, DynamicsWorkspace};

/// Reusable buffers of the derivative algorithms for one robot, built once by
/// [`DerivativesWorkspace::new`]; no derivative algorithm allocates afterwards.
///
/// It holds a [`DynamicsWorkspace`] (the per-link data of the robot, the DH steps, and the
/// mass matrix and bias torques that forward dynamics needs), the inverse of M, and every per-joint buffer of the derivative recursion. Use it with
/// the robot it was built from.
#[derive(Debug)]
pub struct DerivativesWorkspace {
    pub(crate) dynamics: DynamicsWorkspace,
    // ---- per body, local frame {i} about its origin (forward pass → backward pass)
    /// Spatial momentum I_i·v_i.
    pub(crate) momentum: Vec<Force>,
    /// Net spatial force I_i·a_i + v_i ×* I_i·v_i (plus the full-model rotor couple).
    pub(crate) body_force: Vec<Force>,
    /// Rate of the body's spatial inertia, v ×* I − I·v× (a "massless inertia": ḣ, İ_O).
    pub(crate) inertia_rate: Vec<SymBody<f64>>,
    /// Full rotor model: the vector e of the skew term `[e]×` that the carried rotor's
    /// gyroscopic couple adds to the body's velocity-derivative operator.
    pub(crate) rotor_skew: Vec<V3<f64>>,
    // ---- per joint, in joint i's frame (the frame whose z axis is joint i's axis)
    /// Link i − 1's angular velocity ω, the velocity ν of its point at the frame's origin,
    /// its angular acceleration ω̇ and spatial linear acceleration α = p̈ − ω × ν (α of the
    /// base: −g).
    pub(crate) parent_motion: Vec<[V3<f64>; 4]>,
    /// Composites of subtree i (inertia, inertia rate, momentum, force, rotor skew).
    pub(crate) composite: Vec<Composite>,
    /// Pose of joint i's frame in the base frame.
    pub(crate) joint_rot: Vec<M3<f64>>,
    pub(crate) joint_org: Vec<V3<f64>>,
    // ---- per joint, base frame: the vectors whose dot products are the entries (motion
    // vectors `[wx, wy, wz, vx, vy, vz]`, force vectors `[nx, ny, nz, fx, fy, fz]`, linear
    // part and moment at the base origin)
    /// S_i.
    pub(crate) axis_b: Vec<[f64; 6]>,
    /// Rows of the lower triangles: `[u_i, w_i]`, u_i = 2·B_iᶜᵀ·S_i, w_i = I_iᶜ·S_i (rotor
    /// terms included).
    pub(crate) rows: Vec<[f64; 12]>,
    /// Columns of the lower triangles: `[Ψ̇_j, Ψ̈_j]` (∂τ/∂q) and `[S_j, 2·Ψ̇_j]` (∂τ/∂q̇).
    pub(crate) col_lower: Vec<[[f64; 12]; 2]>,
    /// Columns of the strict upper triangles of ∂τ/∂q and ∂τ/∂q̇ (force vectors).
    pub(crate) col_q: Vec<[f64; 6]>,
    pub(crate) col_qd: Vec<[f64; 6]>,
    // ---- results
    /// ∂τ/∂q, ∂τ/∂q̇ (n × n, column-major).
    pub(crate) dtau_dq: Vec<f64>,
    pub(crate) dtau_dqd: Vec<f64>,
    /// τ at the point of the last derivative call.
    pub(crate) tau: Vec<f64>,
    /// Per joint: q̇_i = 0 with a nonzero Coulomb level at the last call (friction on).
    pub(crate) coulomb_kink: Vec<bool>,
    /// Forward dynamics: q̈, M⁻¹, ∂q̈/∂q, ∂q̈/∂q̇ (n × n column-major).
    pub(crate) qdd: Vec<f64>,
    pub(crate) minv: Vec<f64>,
    /// The sweep that gives M⁻¹ and q̈, and −M⁻¹ padded for the products with it.
    pub(crate) inverse: SpdInverse,
    pub(crate) dqdd_dq: Vec<f64>,
    pub(crate) dqdd_dqd: Vec<f64>,
    /// Linearisation: A (2n × 2n) and B (2n × n), column-major.
    pub(crate) lin_a: Vec<f64>,
    pub(crate) lin_b: Vec<f64>,
}

impl DerivativesWorkspace {
    /// Buffers for `robot`.
    #[must_use]
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        Self {
            dynamics: DynamicsWorkspace::new(robot),
            momentum: vec![Force::ZERO; n],
            body_force: vec![Force::ZERO; n],
            inertia_rate: vec![SymBody::ZERO; n],
            rotor_skew: vec![V3::ZERO; n],
            parent_motion: vec![[V3::ZERO; 4]; n],
            composite: vec![Composite::ZERO; n],
            joint_rot: vec![M3::IDENTITY; n],
            joint_org: vec![V3::ZERO; n],
            axis_b: vec![[0.0; 6]; n],
            col_lower: vec![[[0.0; 12]; 2]; n],
            rows: vec![[0.0; 12]; n],
            col_q: vec![[0.0; 6]; n],
            col_qd: vec![[0.0; 6]; n],
            dtau_dq: vec![0.0; n * n],
            dtau_dqd: vec![0.0; n * n],
            tau: vec![0.0; n],
            coulomb_kink: vec![false; n],
            qdd: vec![0.0; n],
            minv: vec![0.0; n * n],
            inverse: SpdInverse::new(n),
            dqdd_dq: vec![0.0; n * n],
            dqdd_dqd: vec![0.0; n * n],
            lin_a: vec![0.0; 4 * n * n],
            lin_b: vec![0.0; 2 * n * n],
        }
    }

    /// Number of joints the workspace was built for.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.dynamics.n
    }

    /// ∂τ/∂q of the last [`rnea_derivatives`](crate::rnea_derivatives) call, or of the
    /// inverse dynamics at q̈ = q̈_fd after [`forward_dynamics_derivatives`](crate::forward_dynamics_derivatives)
    /// (n × n, row i = τ_i, column j = q_j).
    #[must_use]
    pub fn dtau_dq(&self) -> MatRef<'_> {
        let n = self.dof();
        MatRef::from_column_major_slice(&self.dtau_dq, n, n)
    }

    /// ∂τ/∂q̇ of the last derivative call (as [`dtau_dq`](Self::dtau_dq)).
    #[must_use]
    pub fn dtau_dqd(&self) -> MatRef<'_> {
        let n = self.dof();
        MatRef::from_column_major_slice(&self.dtau_dqd, n, n)
    }

    /// Per joint: `true` if the last derivative call had friction on, q̇_i = 0 exactly and a
    /// nonzero Coulomb level at joint i, so that τ_i jumps there and ∂τ_i/∂q̇_i is the
    /// one-sided value (see [`rnea_derivatives`](crate::rnea_derivatives)).
    #[must_use]
    pub fn coulomb_kinks(&self) -> &[bool] {
        &self.coulomb_kink
    }

    /// The dynamics workspace inside (its mass matrix is M(q) after
    /// [`forward_dynamics_derivatives`](crate::forward_dynamics_derivatives)).
    #[must_use]
    pub fn dynamics(&self) -> &DynamicsWorkspace {
        &self.dynamics
    }

    #[inline]
    pub(crate) fn check(&self, robot: &Robot, vectors: [(&'static str, &[f64]); 3]) -> Result<(), DynamicsError> {
        self.dynamics.check(robot, vectors)
    }
}
