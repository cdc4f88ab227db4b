//! The geometric Jacobian, column by column (Siciliano et al. 2009, §3.1.3).

use dh_model::Robot;
use linalg::{DVec3, MatRef, V3};

use crate::{KinematicsError, KinematicsWorkspace, forward_kinematics_unchecked};

/// Geometric Jacobian of the end effector (tool-frame origin) in the world frame, 6 × n,
/// rows `[vx, vy, vz, ωx, ωy, ωz]`: `[v; ω] = J·q̇`.
///
/// Column i: revolute `[z × (p_e − p); z]`, prismatic `[z; 0]`, with z the joint's axis and
/// p a point on it (z_{i−1}, p_{i−1} in standard DH; z_i, p_i in modified DH). Runs FK first,
/// so `ws.frames()` and `ws.end_effector()` are up to date as well.
///
/// # Errors
/// As [`forward_kinematics`](crate::forward_kinematics).
pub fn jacobian<'w>(robot: &Robot, ws: &'w mut KinematicsWorkspace, q: &[f64]) -> Result<MatRef<'w>, KinematicsError> {
    ws.check(robot, q)?;
    Ok(jacobian_unchecked(robot, ws, q))
}

/// [`jacobian`] without the input checks (as [`forward_kinematics_unchecked`]).
#[inline]
pub fn jacobian_unchecked<'w>(robot: &Robot, ws: &'w mut KinematicsWorkspace, q: &[f64]) -> MatRef<'w> {
    forward_kinematics_unchecked(robot, ws, q);
    let pe = ws.ee.translation;
    let n = robot.dof();
    let (axes, points) = (&ws.axis[..n], &ws.axis_point[..n]);
    for ((joint, col), (z, p)) in
        robot.joints().iter().zip(ws.jacobian.chunks_exact_mut(6)).zip(axes.iter().zip(points))
    {
        let (v, w) =
            crate::jacobian_column(0.0, joint.is_revolute(), V3::splat((), *z), V3::splat((), *p), V3::splat((), pe));
        col.copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    }
    ws.jacobian()
}

/// Geometric Jacobian expressed in the end-effector frame: `[Rᵀ 0; 0 Rᵀ]·J`, with R the
/// end-effector rotation. Also updates the world-frame Jacobian.
///
/// # Errors
/// As [`forward_kinematics`](crate::forward_kinematics).
pub fn jacobian_ee<'w>(
    robot: &Robot,
    ws: &'w mut KinematicsWorkspace,
    q: &[f64],
) -> Result<MatRef<'w>, KinematicsError> {
    ws.check(robot, q)?;
    jacobian_unchecked(robot, ws, q);
    let rt = ws.ee.matrix3.transpose();
    for (c, out) in ws.jacobian.chunks_exact(6).zip(ws.jacobian_ee.chunks_exact_mut(6)) {
        let v = rt * DVec3::new(c[0], c[1], c[2]);
        let w = rt * DVec3::new(c[3], c[4], c[5]);
        out.copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    }
    Ok(ws.jacobian_ee())
}
