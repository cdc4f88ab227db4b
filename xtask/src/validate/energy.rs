//! Kinetic and potential energy summed body by body from forward-kinematics frames: an
//! evaluation independent of every dynamics algorithm of the workspace, used to check
//! ½q̇ᵀMq̇, the rotor model and energy conservation.
//!
//! Bodies follow the reference data's conventions (README, DYNAMICS and ROTORS): link i is
//! rigidly attached to frame {i}; rotor i is a point mass `motor_mass` on joint i's axis at
//! the origin of {i−1} (standard DH) or of {i−1}·Tx(a_i)·Rx(α_i) (modified DH), carried by
//! link i−1, spinning at `G_i·q̇_i` ("reflected") or `z_mi·ω_{i−1} + G_i·q̇_i` ("full").

use dh_model::{Convention, Robot, RotorModel};
use kinematics::{KinematicsError, KinematicsWorkspace, forward_kinematics};
use linalg::DVec3;

/// Velocity of a point rigidly attached to link `last` (0-based; the base for `None`), and
/// the angular velocity of that link, from the joint axes of the last FK call.
fn point_velocity(
    robot: &Robot,
    ws: &KinematicsWorkspace,
    last: Option<usize>,
    p: DVec3,
    qd: &[f64],
) -> (DVec3, DVec3) {
    let (mut v, mut w) = (DVec3::ZERO, DVec3::ZERO);
    let Some(last) = last else { return (v, w) };
    for j in 0..=last {
        let z = ws.joint_axes()[j];
        if robot.joints()[j].is_revolute() {
            v += z.cross(p - ws.joint_points()[j]) * qd[j];
            w += z * qd[j];
        } else {
            v += z * qd[j];
        }
    }
    (v, w)
}

/// World position of rotor i's mass (0-based i) after an FK call.
fn rotor_point(robot: &Robot, ws: &KinematicsWorkspace, i: usize) -> DVec3 {
    let f = ws.frame(i);
    match robot.convention() {
        Convention::Standard => f.translation,
        Convention::Modified => f.translation + f.matrix3.x_axis * robot.joints()[i].a(),
    }
}

/// Kinetic energy (J) of every link and rotor at `(q, q̇)`, each body's
/// `½·m·|v_c|² + ½·ωᵀ·I·ω` (rotors: `½·m_m·|v_m|² + ½·Jm·s²`) from FK velocities.
///
/// `q`, `qd`: length `robot.dof()`.
///
/// # Errors
/// As [`forward_kinematics`].
pub fn kinetic_energy_by_bodies(
    robot: &Robot,
    ws: &mut KinematicsWorkspace,
    q: &[f64],
    qd: &[f64],
) -> Result<f64, KinematicsError> {
    robot.check_vector("qd", qd)?;
    forward_kinematics(robot, ws, q)?;
    let mut energy = 0.0;
    for (i, joint) in robot.joints().iter().enumerate() {
        let link = joint.link();
        let frame = ws.frame(i + 1);
        let pc = frame.transform_point3(link.com);
        let (v, w) = point_velocity(robot, ws, Some(i), pc, qd);
        let r = frame.matrix3;
        let inertia_world = r * link.inertia * r.transpose();
        energy += 0.5 * link.mass * v.length_squared() + 0.5 * w.dot(inertia_world * w);

        let drive = joint.drive();
        let carrier = i.checked_sub(1);
        let pm = rotor_point(robot, ws, i);
        let (vm, w_carrier) = point_velocity(robot, ws, carrier, pm, qd);
        let spin = match robot.rotor_model() {
            RotorModel::Reflected => drive.gear_ratio * qd[i],
            RotorModel::Full => ws.joint_axes()[i].dot(w_carrier) + drive.gear_ratio * qd[i],
        };
        energy += 0.5 * drive.motor_mass * vm.length_squared() + 0.5 * drive.motor_inertia * spin * spin;
    }
    Ok(energy)
}

/// Potential energy (J) of the link and rotor masses in the robot's gravity field,
/// `−Σ m·g·p` over every link centre of mass and rotor mass (zero at the base origin).
///
/// # Errors
/// As [`forward_kinematics`].
pub fn potential_energy(robot: &Robot, ws: &mut KinematicsWorkspace, q: &[f64]) -> Result<f64, KinematicsError> {
    forward_kinematics(robot, ws, q)?;
    let g = robot.gravity();
    let mut energy = 0.0;
    for (i, joint) in robot.joints().iter().enumerate() {
        let link = joint.link();
        let pc = ws.frame(i + 1).transform_point3(link.com);
        energy -= link.mass * g.dot(pc);
        energy -= joint.drive().motor_mass * g.dot(rotor_point(robot, ws, i));
    }
    Ok(energy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dh_model::load_reference;

    fn reference(name: &str) -> dh_model::ReferenceFile {
        load_reference(crate::workspace_root().join("tests/data/reference").join(name)).unwrap()
    }

    /// The rotor files carry the kinetic energy of links and rotors (pinocchio, cross-checked
    /// with Lagrange's equations): the body-by-body sum must reproduce it.
    #[test]
    fn kinetic_energy_matches_the_rotor_reference_files() {
        for name in ["pendulum1_rotor.json", "pendulum3_rotor.json", "puma560_rotor.json"] {
            let r = reference(name);
            let mut ws = KinematicsWorkspace::new(&r.robot);
            let mut compared = 0;
            for case in &r.cases {
                let Some(expected) = case.scalar("kinetic_energy") else { continue };
                let e = kinetic_energy_by_bodies(&r.robot, &mut ws, &case.q, &case.qd).unwrap();
                assert!((e - expected).abs() <= 1e-10 * (1.0 + expected.abs()), "{name}: {e} vs {expected}");
                compared += 1;
            }
            assert!(compared >= 19, "{name}: {compared} cases");
        }
    }

    /// g(q) = ∂V/∂q: central differences of the potential energy reproduce the reference
    /// gravity torques (links and rotor masses).
    #[test]
    fn potential_energy_gradient_is_the_gravity_torque() {
        for name in ["puma560.json", "panda.json", "pendulum3_rotor.json", "stanford.json"] {
            let r = reference(name);
            let mut ws = KinematicsWorkspace::new(&r.robot);
            for case in r.cases.iter().take(6) {
                let g = case.vector("gravity_torque").unwrap();
                let h = 1e-6;
                for i in 0..r.robot.dof() {
                    let (mut qp, mut qm) = (case.q.clone(), case.q.clone());
                    qp[i] += h;
                    qm[i] -= h;
                    let d = (potential_energy(&r.robot, &mut ws, &qp).unwrap()
                        - potential_energy(&r.robot, &mut ws, &qm).unwrap())
                        / (2.0 * h);
                    assert!((d - g[i]).abs() <= 1e-6 * (1.0 + g[i].abs()), "{name} joint {i}: {d} vs {}", g[i]);
                }
            }
        }
    }
}
