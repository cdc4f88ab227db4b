//! Kinetic and potential energy of links and rotors.

use dh_model::Robot;
use linalg::{M3, V3, dot};

use crate::{DynamicsError, DynamicsWorkspace, Motors};

/// Kinetic energy T = ½·q̇ᵀ·M(q)·q̇ (J), summed body by body from a velocity pass in local
/// link frames: `½·m·|v|² + v·(ω × h) + ½·ωᵀ·I_O·ω` per link (v the velocity of the link
/// frame's origin, h = m·c), plus with `Motors::Model` the rotors: masses on link i−1 and
/// spin `½·Jm_i·s_i²` with `s_i = G_i·q̇_i` (reflected) or `z_mi·ω_{i−1} + G_i·q̇_i` (full).
/// `q`, `qd`: length n.
///
/// # Errors
/// [`DynamicsError::Input`] for a bad `q` or `qd` or a workspace built for another robot size.
pub fn kinetic_energy(
    robot: &Robot,
    ws: &mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    motors: Motors,
) -> Result<f64, DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd)])?;
    ws.update_steps(q);
    Ok(if ws.modified { kinetic::<true>(ws, qd, motors) } else { kinetic::<false>(ws, qd, motors) })
}

fn kinetic<const MODIFIED: bool>(ws: &DynamicsWorkspace, qd: &[f64], motors: Motors) -> f64 {
    let n = ws.n;
    let model = motors == Motors::Model;
    let bodies = ws.bodies(motors);
    let (mut w, mut v) = (V3::ZERO, V3::ZERO);
    let mut t = 0.0;
    for i in 0..n {
        let (s, j, b, qdi) = (&ws.steps[i], &ws.joints[i], &bodies[i], qd[i]);
        if model {
            // rotor i on link i − 1 (whose angular velocity is still in `w`, frame {i−1});
            // ½·Jm·(z·ω)² of a coupled rotor is part of link i − 1's inertia already
            t += 0.5 * j.reflected * qdi * qdi;
            if j.rotor_coupled {
                t += j.gear * j.jm * qdi * dot(j.rotor_axis, w);
            }
        }
        if MODIFIED {
            let vp = v + w.cross(s.r);
            w = s.rot_t::<true>(w);
            v = s.rot_t::<true>(vp);
            if j.revolute {
                w.z += qdi;
            } else {
                v.z += qdi;
            }
        } else if j.revolute {
            w = s.rot_t::<false>(V3::new(w.x, w.y, w.z + qdi));
            v = s.rot_t::<false>(v) + w.cross(s.r);
        } else {
            w = s.rot_t::<false>(w);
            v = s.rot_t::<false>(V3::new(v.x, v.y, v.z + qdi)) + w.cross(s.r);
        }
        let (bh, bi) = (V3::from_dvec3(b.h), M3::from_dmat3(&b.i_o));
        t += 0.5 * b.m * dot(v, v) + dot(v, w.cross(bh)) + 0.5 * dot(w, bi.mul(w));
    }
    t
}

/// Potential energy in the gravity field V = −Σ m·gᵀ·p_com (J) of the links and, with
/// `Motors::Model`, the rotor masses on moving links (rotor 1 sits on the fixed base and is
/// left out: a constant). Positions in the world frame (base transform included), g the
/// robot's gravity; V = 0 where every centre of mass is at the world origin. `q`: length n.
///
/// # Errors
/// [`DynamicsError::Input`] for a bad `q` or a workspace built for another robot size.
pub fn potential_energy(
    robot: &Robot,
    ws: &mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> Result<f64, DynamicsError> {
    ws.check(robot, [("q", q)])?;
    ws.update_steps(q);
    Ok(if ws.modified { potential::<true>(robot, ws, motors) } else { potential::<false>(robot, ws, motors) })
}

/// Σ m·p_com = Σ (m·p_O + R·h) over the frames composed from the workspace's DH steps.
fn potential<const MODIFIED: bool>(robot: &Robot, ws: &DynamicsWorkspace, motors: Motors) -> f64 {
    let base = robot.base();
    let (mut rot, mut org) = (M3::from_dmat3(&base.matrix3), V3::from_dvec3(base.translation));
    let mut first_moment = V3::ZERO;
    for (s, b) in ws.steps[..ws.n].iter().zip(ws.bodies(motors)) {
        (rot, org) = s.pose::<MODIFIED>((), &rot, org);
        first_moment += org * b.m + rot.mul(V3::from_dvec3(b.h));
    }
    -dot(V3::from_dvec3(robot.gravity()), first_moment)
}
