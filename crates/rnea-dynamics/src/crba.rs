//! Composite-rigid-body algorithm for the joint-space inertia matrix (Featherstone,
//! *Rigid Body Dynamics Algorithms*, 2008, ch. 6, Table 6.2), in local DH link frames.

use dh_model::Robot;
use linalg::{DMat3, DVec3, MatRef};

use crate::spatial::{Body, Step, SymBody};
use crate::workspace::JointData;
use crate::{DynamicsError, DynamicsWorkspace, Motors};

/// Joint-space inertia matrix M(q) (n × n, symmetric) by the composite-rigid-body algorithm
/// (Featherstone 2008, ch. 6): composite inertias of the subtrees tip → base, then column i
/// is the wrench that a unit acceleration of joint i needs from the composite of subtree i,
/// carried towards the base and projected on each ancestor's joint axis. O(n²), no trig
/// beyond one sin/cos per joint.
///
/// Short chains carry each column's wrench joint frame by joint frame (22 multiplies per
/// entry); from [`BASE_FRAME_FROM`] joints on, each column's wrench is moved once to the
/// base frame and every entry is the dot product of the ancestor's joint axis as a Plücker
/// line (z, p × z) with it (6 multiplies per entry, an O(n) pass of base-frame poses extra).
///
/// `motors = Motors::Model` adds the rotors as the robot's rotor model says: rotor masses on
/// link i−1, the reflected inertia G²·Jm on the diagonal and, in the full rotor model, the
/// rotor's spin inertia Jm·z_mi·z_miᵀ on link i−1 and the coupling `G_i·Jm_i·(z_mi·z_j)` with
/// every revolute joint j < i. Equal to [`mass_matrix_rnea`](crate::mass_matrix_rnea) to
/// rounding. `q`: length n. The result lands in [`DynamicsWorkspace::mass_matrix`].
///
/// # Errors
/// [`DynamicsError::Input`] for a bad `q` or a workspace built for another robot size.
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

/// [`crba`] without the input checks, for hot loops whose inputs are known to be valid: a
/// short `q` panics, NaN propagates. `ws` must have been built from `robot` (checked in debug
/// builds only).
pub fn crba_unchecked<'w>(robot: &Robot, ws: &'w mut DynamicsWorkspace, q: &[f64], motors: Motors) -> MatRef<'w> {
    debug_assert_eq!(ws.n, robot.dof(), "workspace built for another robot");
    ws.update_steps(q);
    match (ws.modified, ws.n >= BASE_FRAME_FROM) {
        (true, false) => crba_conv::<true>(ws, motors),
        (false, false) => crba_conv::<false>(ws, motors),
        (true, true) => crba_base_frame::<true>(ws, motors),
        (false, true) => crba_base_frame::<false>(ws, motors),
    }
    ws.mass_matrix()
}

/// Chains with at least this many joints project the off-diagonal entries of the CRBA in the
/// base frame (see [`crba`]).
pub const BASE_FRAME_FROM: usize = 10;

/// Wrench (force, moment about the origin) a body needs for a unit acceleration of a joint
/// along/about the z axis through its origin, at rest.
#[inline(always)]
fn unit_motion_wrench(c: &SymBody, revolute: bool) -> (DVec3, DVec3) {
    // e_z × h and h × e_z written out: no multiplies by the zeros of e_z
    let h = c.h;
    if revolute {
        (DVec3::new(-h.y, h.x, 0.0), c.i_z())
    } else {
        (DVec3::new(0.0, 0.0, c.m), DVec3::new(h.y, -h.x, 0.0))
    }
}

#[inline(always)]
fn project(f: DVec3, n: DVec3, revolute: bool) -> f64 {
    if revolute { n.z } else { f.z }
}

/// Composites tip → base, shared by both variants: the diagonal of M and each column's
/// wrench in its joint's frame (`wf[i]`, `wm[i]`). The composite inertias are [`SymBody`]s
/// (mass, first moment, six inertia entries), moved joint to joint by the DH step (two plane
/// rotations, one where α = 0, and the parallel-axis shift). `before(i, mass, wf, wm)` runs
/// at the start of step i, while `wf`, `wm` hold the columns i + 1.. of the subtree.
#[inline(always)]
fn composites<const MODIFIED: bool>(
    joints: &[JointData],
    bodies: &[Body],
    steps: &[Step],
    mass: &mut [f64],
    wf: &mut [DVec3],
    wm: &mut [DVec3],
    model: bool,
    spin: bool,
    mut before: impl FnMut(usize, &mut [f64], &mut [DVec3], &mut [DVec3]),
) {
    let n = joints.len();
    // composite of subtree i + 1 in frame {i} about its origin
    let mut child = SymBody::ZERO;
    for i in (0..n).rev() {
        before(i, mass, wf, wm);
        let j = &joints[i];
        let sub = SymBody::sum(&bodies[i], &child); // subtree i, frame {i}
        // the composite in joint i's frame: {i−1} (standard) or {i} (modified)
        let comp = if MODIFIED { sub } else { sub.moved_to_parent::<false>(&steps[i]) };
        if i > 0 {
            child = if MODIFIED { sub.moved_to_parent::<true>(&steps[i]) } else { comp };
        }
        let (f, mut m) = unit_motion_wrench(&comp, j.revolute);
        mass[i * n + i] = project(f, m, j.revolute) + if model { j.reflected } else { 0.0 };
        if spin && !MODIFIED && j.rotor_coupled {
            // rotor i on link i − 1, whose frame is joint i's frame here
            m += j.rotor_axis * (j.gear * j.jm);
        }
        (wf[i], wm[i]) = (f, m);
    }
}

/// Columns i + 1.. carried from joint i + 1's frame into joint i's (`step`), projected on
/// joint i's axis (i > 0).
#[inline(always)]
fn carry<const MODIFIED: bool, const PLANAR: bool>(
    i: usize,
    step: &Step,
    joints: &[JointData],
    mass: &mut [f64],
    wf: &mut [DVec3],
    wm: &mut [DVec3],
    spin: bool,
) {
    let n = joints.len();
    let revolute = joints[i].revolute;
    for c in i + 1..n {
        let (f, mut m) = if PLANAR {
            step.wrench_to_parent_planar::<MODIFIED>(wf[c], wm[c])
        } else {
            step.wrench_to_parent::<MODIFIED>(wf[c], wm[c])
        };
        if MODIFIED && spin && c == i + 1 && joints[c].rotor_coupled {
            // rotor c spins up on link c − 1 = i: its reaction G·Jm·z_m in frame {i}
            m += joints[c].rotor_axis * (joints[c].gear * joints[c].jm);
        }
        let v = project(f, m, revolute);
        mass[c * n + i] = v;
        mass[i * n + c] = v;
        (wf[c], wm[c]) = (f, m);
    }
}

#[inline(never)]
fn crba_conv<const MODIFIED: bool>(ws: &mut DynamicsWorkspace, motors: Motors) {
    let n = ws.n;
    let model = motors == Motors::Model;
    let spin = model && ws.any_rotor_coupled;
    let DynamicsWorkspace { joints, rigid, with_rotors, steps, mass, column_force, column_moment, .. } = ws;
    let bodies = if model { &with_rotors[..n] } else { &rigid[..n] };
    let (joints, steps, mass) = (&joints[..n], &steps[..n], &mut mass[..n * n]);
    // wf[c], wm[c]: the wrench of column c (subtree c accelerated by a unit q̈_c), carried
    // towards the base one joint frame per step; all columns move together, so the
    // transforms of one step are independent of each other
    let (wf, wm) = (&mut column_force[..n], &mut column_moment[..n]);
    composites::<MODIFIED>(joints, bodies, steps, mass, wf, wm, model, spin, |i, mass, wf, wm| {
        // carry the columns of the subtree into joint i's frame and project on its axis
        let step = if MODIFIED { steps.get(i + 1) } else { Some(&steps[i]) };
        let Some(step) = step else { return };
        let j = &joints[i];
        if i == 0 {
            // the last step: only the projection on joint 1's axis is needed
            for c in 1..n {
                let mut v = step.projected_to_parent::<MODIFIED>(wf[c], wm[c], j.revolute);
                if MODIFIED && spin && c == 1 && j.revolute && joints[1].rotor_coupled {
                    v += joints[1].rotor_axis.z * (joints[1].gear * joints[1].jm);
                }
                mass[c * n] = v;
                mass[c] = v;
            }
        } else {
            // α = 0 (sin α = 0 exactly, so cos α = 1): Rx(α) is the identity, skipped
            if step.sa == 0.0 {
                carry::<MODIFIED, true>(i, step, joints, mass, wf, wm, spin);
            } else {
                carry::<MODIFIED, false>(i, step, joints, mass, wf, wm, spin);
            }
        }
    });
}

/// CRBA for long chains: composites and diagonal as in [`crba_conv`], then every column's
/// wrench in the base frame once, and `M_ic = zᵢ·n_c + (pᵢ × zᵢ)·f_c` (revolute i) or
/// `zᵢ·f_c` (prismatic i), with zᵢ, pᵢ joint i's axis and origin in the base frame.
fn crba_base_frame<const MODIFIED: bool>(ws: &mut DynamicsWorkspace, motors: Motors) {
    let n = ws.n;
    let model = motors == Motors::Model;
    let spin = model && ws.any_rotor_coupled;
    let DynamicsWorkspace { joints, rigid, with_rotors, steps, mass, column_force, column_moment, axis_lines, .. } = ws;
    let bodies = if model { &with_rotors[..n] } else { &rigid[..n] };
    let (joints, steps, mass) = (&joints[..n], &steps[..n], &mut mass[..n * n]);
    let (wf, wm) = (&mut column_force[..n], &mut column_moment[..n]);
    // joint i's axis as a Plücker line (angular, linear part) against which a base-frame
    // wrench (n, f) is projected: (z, p × z) revolute, (0, z) prismatic; one slice per
    // coordinate, so that the projections of a column vectorise
    let (ax, rest) = axis_lines[..6 * n].split_at_mut(n);
    let (ay, rest) = rest.split_at_mut(n);
    let (az, rest) = rest.split_at_mut(n);
    let (lx, rest) = rest.split_at_mut(n);
    let (ly, lz) = rest.split_at_mut(n);
    // composites tip → base: the diagonal and each column's wrench in its joint's frame
    composites::<MODIFIED>(joints, bodies, steps, mass, wf, wm, model, spin, |_, _, _, _| {});
    // base → tip: poses of the frames in the base frame, columns and axes there
    let (mut rot, mut org) = (DMat3::IDENTITY, DVec3::ZERO); // frame {i−1}
    for i in 0..n {
        let (s, j) = (&steps[i], &joints[i]);
        let (rot_prev, org_prev) = (rot, org);
        (rot, org) = s.pose::<MODIFIED>(&rot_prev, org_prev);
        // joint i's frame: {i−1} (standard) or {i} (modified)
        let (jr, jo) = if MODIFIED { (rot, org) } else { (rot_prev, org_prev) };
        let (ang, lin) = if j.revolute { (jr.z_axis, jo.cross(jr.z_axis)) } else { (DVec3::ZERO, jr.z_axis) };
        (ax[i], ay[i], az[i], lx[i], ly[i], lz[i]) = (ang.x, ang.y, ang.z, lin.x, lin.y, lin.z);
        // a revolute joint's unit-motion force has no z component
        let f = if j.revolute { jr.x_axis * wf[i].x + jr.y_axis * wf[i].y } else { jr * wf[i] };
        let mut m = jr * wm[i] + jo.cross(f);
        if spin && MODIFIED && j.rotor_coupled {
            // rotor i on link i − 1: its reaction G·Jm·z_m, z_m given in frame {i−1}
            m += rot_prev * (j.rotor_axis * (j.gear * j.jm));
        }
        (wf[i], wm[i]) = (f, m);
    }
    // column c, rows 0..c: `a·n + l·f` as `DVec3::dot`s, one contiguous slice per coordinate
    for c in 1..n {
        let (f, m) = (wf[c], wm[c]);
        let col = &mut mass[c * n..c * n + c];
        let (ax, ay, az, lx, ly, lz) = (&ax[..c], &ay[..c], &az[..c], &lx[..c], &ly[..c], &lz[..c]);
        for i in 0..c {
            col[i] = (ax[i] * m.x + ay[i] * m.y + az[i] * m.z) + (lx[i] * f.x + ly[i] * f.y + lz[i] * f.z);
        }
    }
    // the lower triangle mirrored from the upper: column i, rows i + 1.. from row i of the
    // columns i + 1..
    for i in 0..n {
        let (left, right) = mass.split_at_mut((i + 1) * n);
        for (v, col) in left[i * n + i + 1..].iter_mut().zip(right.chunks_exact(n)) {
            *v = col[i];
        }
    }
}
