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

/// The link-side friction law `viscous·q̇ + Tc(q̇)` of one joint, `coulomb` = [Tc⁺, Tc⁻]: Tc⁺
/// for q̇ > 0, Tc⁻ for q̇ < 0, 0 at rest. Branch-free (random signs would defeat the branch
/// predictor in the loops over many states); the value of `Joint::friction`, up to the sign
/// of a zero Coulomb term.
#[inline(always)]
pub(crate) fn link_side_friction(viscous: f64, coulomb: [f64; 2], v: f64) -> f64 {
    let c = f64::from(u8::from(v > 0.0)) * coulomb[0] + f64::from(u8::from(v < 0.0)) * coulomb[1];
    viscous * v + c
}
