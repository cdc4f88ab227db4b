//! Joint friction on its own.

use dh_model::Robot;

use crate::DynamicsError;

/// Link-side friction torques (N·m or N) at joint velocities `qd` (length n) into `out`
/// (length n): `(G²·B + B_link)·q̇ + Tc(q̇)` per joint, the Coulomb level `|G|·Tc⁺ + Tc⁺_link`
/// for q̇ > 0, `|G|·Tc⁻ + Tc⁻_link` for q̇ < 0 and 0 at q̇ = 0 (no stiction; the reference
/// data's law with motor-side B, Tc referred through the gear ratio G). Friction opposes
/// motion and is *added* to the torque the joint must provide.
///
/// # Errors
/// [`DynamicsError::Input`] if `qd` or `out` has the wrong length or `qd` a NaN/∞.
pub fn friction_torques(robot: &Robot, qd: &[f64], out: &mut [f64]) -> Result<(), DynamicsError> {
    robot.check_vector("qd", qd)?;
    linalg::check_len("out", out, robot.dof())?;
    for ((o, j), &v) in out.iter_mut().zip(robot.joints()).zip(qd) {
        *o = j.friction(v);
    }
    Ok(())
}
