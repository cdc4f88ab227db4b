//! Composite-rigid-body algorithm for the joint-space inertia matrix (Featherstone,
//! *Rigid Body Dynamics Algorithms*, 2008, ch. 6, Table 6.2), in local DH link frames.

use dh_model::Robot;
use linalg::{DVec3, MatRef};

use crate::spatial::Body;
use crate::{DynamicsError, DynamicsWorkspace, Motors};

/// Joint-space inertia matrix M(q) (n × n, symmetric) by the composite-rigid-body algorithm
/// (Featherstone 2008, ch. 6): composite inertias of the subtrees tip → base, then column i
/// is the wrench that a unit acceleration of joint i needs from the composite of subtree i,
/// carried towards the base and projected on each ancestor's joint axis. O(n²), no trig
/// beyond one sin/cos per joint.
///
/// `motors = Motors::Model` adds the rotors as the robot's rotor model says: rotor masses on
/// link i−1, the reflected inertia G²·Jm on the diagonal and, in the full rotor model, the
/// rotor's spin inertia Jm·z_mi·z_miᵀ on link i−1 and the coupling `G_i·Jm_i·(z_mi·z_j)` with
/// every revolute joint j < i. Equal to [`mass_matrix_rnea`](crate::mass_matrix_rnea) to
/// rounding. `q`: length n. The result lands in [`DynamicsWorkspace::mass_matrix`].
///
/// # Errors
/// [`DynamicsError::Input`] for a bad `q`, [`DynamicsError::WorkspaceMismatch`].
pub fn crba<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> Result<MatRef<'w>, DynamicsError> {
    ws.check_robot(robot)?;
    robot.check_vector("q", q)?;
    Ok(crba_unchecked(robot, ws, q, motors))
}

/// [`crba`] without the input checks.
pub fn crba_unchecked<'w>(_robot: &Robot, ws: &'w mut DynamicsWorkspace, q: &[f64], motors: Motors) -> MatRef<'w> {
    ws.update_steps(q);
    if ws.modified {
        crba_conv::<true>(ws, motors);
    } else {
        crba_conv::<false>(ws, motors);
    }
    ws.mass_matrix()
}

/// Wrench (force, moment about the origin) a body needs for a unit acceleration of a joint
/// along/about the z axis through its origin, at rest.
#[inline(always)]
fn unit_motion_wrench(c: &Body, revolute: bool) -> (DVec3, DVec3) {
    if revolute { (DVec3::Z.cross(c.h), c.i_o.z_axis) } else { (DVec3::Z * c.m, c.h.cross(DVec3::Z)) }
}

#[inline(always)]
fn project(f: DVec3, n: DVec3, revolute: bool) -> f64 {
    if revolute { n.z } else { f.z }
}

fn crba_conv<const MODIFIED: bool>(ws: &mut DynamicsWorkspace, motors: Motors) {
    let n = ws.n;
    let model = motors == Motors::Model;
    let spin = model && ws.any_rotor_coupled;
    let DynamicsWorkspace { joints, rigid, with_rotors, steps, mass, .. } = ws;
    let bodies = if model { &with_rotors[..n] } else { &rigid[..n] };
    let (joints, steps) = (&joints[..n], &steps[..n]);
    // composite of subtree i + 1 in frame {i} about its origin
    let mut child = Body::ZERO;
    for i in (0..n).rev() {
        let j = &joints[i];
        let sub = bodies[i].add(&child); // subtree i, frame {i}
        // the composite in joint i's frame: {i−1} (standard) or {i} (modified)
        let c = if MODIFIED { sub } else { steps[i].body_to_parent::<false>(&sub) };
        if i > 0 {
            child = if MODIFIED { steps[i].body_to_parent::<true>(&sub) } else { c };
        }
        let (mut f, mut m) = unit_motion_wrench(&c, j.revolute);
        let mut mii = project(f, m, j.revolute);
        if model {
            mii += j.reflected;
        }
        let mass = &mut mass[..n * n];
        mass[i * n + i] = mii;
        let rotor = spin && j.rotor_coupled;
        if rotor && !MODIFIED {
            m += j.rotor_axis * (j.gear * j.jm);
        }
        for k in (0..i).rev() {
            // from joint k+1's frame to joint k's frame
            let step = if MODIFIED { &steps[k + 1] } else { &steps[k] };
            (f, m) = step.wrench_to_parent::<MODIFIED>(f, m);
            if MODIFIED && rotor && k + 1 == i {
                m += j.rotor_axis * (j.gear * j.jm);
            }
            let v = project(f, m, joints[k].revolute);
            mass[i * n + k] = v;
            mass[k * n + i] = v;
        }
    }
}
