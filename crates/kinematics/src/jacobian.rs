//! The geometric Jacobian, column by column (Siciliano et al. 2009, §3.1.3).

use dh_model::Robot;
use linalg::{DVec3, MatRef};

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
    jacobian_unchecked(robot, ws, q);
    Ok(ws.jacobian.as_ref())
}

/// [`jacobian`] without the input checks.
pub fn jacobian_unchecked(robot: &Robot, ws: &mut KinematicsWorkspace, q: &[f64]) {
    forward_kinematics_unchecked(robot, ws, q);
    let pe = ws.ee.translation;
    for (i, joint) in robot.joints().iter().enumerate() {
        let z = ws.axis[i];
        let (v, w) = if joint.is_revolute() { (z.cross(pe - ws.axis_point[i]), z) } else { (z, DVec3::ZERO) };
        let col = ws.jacobian.col_as_slice_mut(i);
        col.copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    }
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
    for i in 0..robot.dof() {
        let c = ws.jacobian.col_as_slice(i);
        let v = rt * DVec3::new(c[0], c[1], c[2]);
        let w = rt * DVec3::new(c[3], c[4], c[5]);
        ws.jacobian_ee.col_as_slice_mut(i).copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    }
    Ok(ws.jacobian_ee.as_ref())
}
