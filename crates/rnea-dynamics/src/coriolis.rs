//! The Coriolis matrix C(q, q̇) of the Christoffel symbols.

use dh_model::Robot;
use linalg::MatRef;

use crate::rnea::pass;
use crate::{DynamicsError, DynamicsWorkspace, Motors, RneaOptions};

/// Coriolis/centrifugal matrix C(q,q̇) (n × n) of the Christoffel symbols of the first kind,
/// `C_ij = Σ_k c_ijk·q̇_k`, `c_ijk = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)` (Siciliano et
/// al. 2009, §7.1.3): `C·q̇` is the Coriolis vector of [`coriolis_torques`](crate::coriolis_torques)
/// and `Ṁ − 2C` is skew-symmetric.
///
/// Computed without derivatives of M: h(v) = RNEA(q, v, 0) without gravity and friction is
/// the quadratic form `Σ_jk c_ijk·v_j·v_k`, and c_ijk is symmetric in j, k, so column j of C
/// is the polarisation `C·e_j = (h(q̇ + s·e_j) − h(q̇ − s·e_j)) / (4s)`, exact up to rounding
/// (s = max(1, max|q̇|) keeps both terms of the same size). 2n velocity-only RNEA passes:
/// O(n²). `motors` as in [`crba`](crate::crba) (the full rotor model's gyroscopic terms are
/// Christoffel terms too). Result in [`DynamicsWorkspace::coriolis`].
///
/// # Errors
/// [`DynamicsError::Input`] for a bad `q` or `qd` or a workspace built for another robot size.
pub fn coriolis_matrix<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    motors: Motors,
) -> Result<MatRef<'w>, DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd)])?;
    let n = ws.n;
    ws.update_steps(q);
    let opts = RneaOptions { gravity: false, friction: false, motors };
    let s = qd.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let zeros = std::mem::take(&mut ws.zeros);
    let mut v = std::mem::take(&mut ws.scratch_a);
    let mut plus = std::mem::take(&mut ws.scratch_b);
    v.copy_from_slice(qd);
    for j in 0..n {
        v[j] = qd[j] + s;
        pass(robot, ws, &v, &zeros, opts, None);
        plus.copy_from_slice(&ws.tau);
        v[j] = qd[j] - s;
        pass(robot, ws, &v, &zeros, opts, None);
        v[j] = qd[j];
        let scale = 0.25 / s;
        for ((c, p), m) in ws.coriolis[j * n..(j + 1) * n].iter_mut().zip(&plus).zip(&ws.tau) {
            *c = (p - m) * scale;
        }
    }
    ws.zeros = zeros;
    ws.scratch_a = v;
    ws.scratch_b = plus;
    Ok(ws.coriolis())
}
