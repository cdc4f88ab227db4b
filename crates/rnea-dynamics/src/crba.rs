//! Composite-rigid-body algorithm for the joint-space inertia matrix (Featherstone,
//! *Rigid Body Dynamics Algorithms*, 2008, ch. 6, Table 6.2), in local DH link frames, written
//! once over the number type ([`Real`]): `f64` for one configuration ([`crba`]), a SIMD pack
//! of configurations for many ([`crba_kernel`], which the `batch` crate calls).

use dh_model::{Convention, Robot};
use linalg::{DMat3, DVec3, M3, MatRef, Real, V3, dot};

use crate::spatial::generic::{Consts, JointTwist, Step, SymBody};
use crate::spatial::{Body, link_bodies, rotor_axis, rotor_coupled};
use crate::{DhVariables, DynamicsError, DynamicsWorkspace, Motors};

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
    ws.check(robot, [("q", q)])?;
    Ok(crba_unchecked(robot, ws, q, motors))
}

/// [`crba`] without the input checks, for hot loops whose inputs are known to be valid: a
/// short `q` panics, NaN propagates. `ws` must have been built from `robot` (checked in debug
/// builds only).
pub fn crba_unchecked<'w>(robot: &Robot, ws: &'w mut DynamicsWorkspace, q: &[f64], motors: Motors) -> MatRef<'w> {
    debug_assert_eq!(ws.n, robot.dof(), "workspace built for another robot");
    ws.update_dh(q);
    crba_at_dh(ws, motors)
}

/// [`crba_unchecked`] at the DH variables the last call put in the workspace (`q` is not
/// read): the mass matrix of the CRBA + Cholesky forward dynamics, whose bias pass has just
/// computed them at the same q.
pub(crate) fn crba_at_last_dh<'w>(_: &Robot, ws: &'w mut DynamicsWorkspace, _: &[f64], motors: Motors) -> MatRef<'w> {
    crba_at_dh(ws, motors)
}

/// [`crba_unchecked`] at the DH variables already in the workspace
/// (`DynamicsWorkspace::update_dh` or `update_steps`).
pub(crate) fn crba_at_dh(ws: &mut DynamicsWorkspace, motors: Motors) -> MatRef<'_> {
    let DynamicsWorkspace { crba_rigid, crba_model, sin_theta, cos_theta, d, links, axis_lines, mass, .. } = ws;
    let model = if motors == Motors::Model { &*crba_model } else { &*crba_rigid };
    let dh = DhVariables { sin: sin_theta, cos: cos_theta, d, stride: 1 };
    let mut data = CrbaData { dh, wrench: links, lines: axis_lines, mass };
    if model.modified {
        crba_kernel::<f64, true>((), model, &mut data, 0);
    } else {
        crba_kernel::<f64, false>((), model, &mut data, 0);
    }
    ws.mass_matrix()
}

/// Chains with at least this many joints project the off-diagonal entries of the CRBA in the
/// base frame (see [`crba`]).
pub const BASE_FRAME_FROM: usize = 10;

/// What the CRBA needs of one joint, taken from the robot once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CrbaJoint {
    revolute: bool,
    a: f64,
    twist: JointTwist,
    /// Link i in frame {i} about its origin, with its rotors for [`Motors::Model`].
    body: Body,
    /// G²·Jm for [`Motors::Model`], else 0.
    reflected: f64,
    /// The full rotor model's reaction `G·Jm·z_m` of coupled rotor i on link i − 1, in that
    /// link's frame (`None`: no coupled rotor or [`Motors::None`]).
    spin: Option<DVec3>,
}

/// What the CRBA needs of a robot with a choice of [`Motors`], derived once (the derived
/// model data beside [`Robot`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CrbaModel {
    modified: bool,
    joints: Vec<CrbaJoint>,
}

impl CrbaModel {
    /// The derived data of `robot` with `motors`.
    #[must_use]
    pub fn new(robot: &Robot, motors: Motors) -> Self {
        let model = motors == Motors::Model;
        let bodies = link_bodies(robot, model);
        let joints = robot
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| CrbaJoint {
                revolute: j.is_revolute(),
                a: j.a(),
                twist: JointTwist::of(j.sin_alpha(), j.cos_alpha()),
                body: bodies[i],
                reflected: if model { j.reflected_inertia() } else { 0.0 },
                spin: (model && rotor_coupled(robot, i))
                    .then(|| rotor_axis(robot, i) * (j.drive().gear_ratio * j.drive().motor_inertia)),
            })
            .collect();
        Self { modified: robot.convention() == Convention::Modified, joints }
    }

    /// Joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}

/// The buffers of one [`crba_kernel`] call: the DH variables, and scratch of one lane group, quantity k at
/// `k·LANES`: `wrench` 6n (each column's wrench on its way to the base), `lines` 6n (long
/// chains: the joint axes as Plücker lines in frame {0}, coordinate k of joint i at
/// `k·n + i`), `mass` n² (M, entry (r, c) at `r·n + c`, both triangles).
#[derive(Debug)]
pub struct CrbaData<'a> {
    /// sin θ_i, cos θ_i, d_i.
    pub dh: DhVariables<'a>,
    /// Scratch: the columns' wrenches.
    pub wrench: &'a mut [f64],
    /// Scratch: the joint axes of long chains.
    pub lines: &'a mut [f64],
    /// The result M.
    pub mass: &'a mut [f64],
}

/// M(q) of lane group `g` into `data.mass` (the short-chain or the long-chain variant, by
/// [`BASE_FRAME_FROM`]).
#[inline(always)]
pub fn crba_kernel<T: Real, const MODIFIED: bool>(s: T::Simd, model: &CrbaModel, data: &mut CrbaData<'_>, g: usize) {
    if model.joints.len() >= BASE_FRAME_FROM {
        group_long::<T, MODIFIED>(s, model, data, g);
    } else {
        group::<T, MODIFIED>(s, model, data, g);
    }
}

/// Joint i's DH step in lane group g.
#[inline(always)]
fn step<T: Real, const MODIFIED: bool>(
    s: T::Simd,
    model: &CrbaModel,
    data: &CrbaData<'_>,
    i: usize,
    g: usize,
) -> Step<T> {
    let j = &model.joints[i];
    let (st, ct, d) = data.dh.load::<T>(s, i, g);
    let (sa, ca) = (T::splat(s, j.twist.sa), T::splat(s, j.twist.ca));
    let a = T::splat(s, j.a);
    let r = if MODIFIED { V3::new(a, -(d * sa), d * ca) } else { V3::new(a, d * sa, d * ca) };
    Step::new(s, st, ct, &j.twist, r)
}

/// Wrench a composite needs for a unit acceleration of a joint along/about its z axis, at rest.
#[inline(always)]
fn unit_motion_wrench<T: Real>(zero: T, c: &SymBody<T>, revolute: bool) -> (V3<T>, V3<T>) {
    let h = c.h;
    if revolute { (V3::new(-h.y, h.x, zero), c.i_z()) } else { (V3::new(zero, zero, c.m), V3::new(h.y, -h.x, zero)) }
}

/// One lane group of a short chain: composites tip → base, the diagonal, each column's wrench
/// carried into every ancestor's joint frame and projected on its axis.
#[inline(always)]
fn group<T: Real, const MODIFIED: bool>(s: T::Simd, model: &CrbaModel, data: &mut CrbaData<'_>, g: usize) {
    let n = model.joints.len();
    let k = Consts::new(s);
    let mut child = SymBody::zero(s);
    for i in (0..n).rev() {
        let j = &model.joints[i];
        // carry the columns of the subtree into joint i's frame and project on its axis
        let carry = if MODIFIED { i + 1 } else { i };
        if carry < n {
            let st = step::<T, MODIFIED>(s, model, data, carry, g);
            if i == 0 {
                // the last step: only the projection on joint 1's axis is needed
                for c in 1..n {
                    let (f, m) = (V3::load_packed(s, data.wrench, 6 * c), V3::load_packed(s, data.wrench, 6 * c + 3));
                    let mut v = st.projected_to_parent::<MODIFIED>(f, m, j.revolute);
                    if MODIFIED
                        && c == 1
                        && j.revolute
                        && let Some(spin) = model.joints[1].spin
                    {
                        v += T::splat(s, spin.z);
                    }
                    v.store(data.mass, c * T::LANES);
                    v.store(data.mass, c * n * T::LANES);
                }
            } else {
                for c in i + 1..n {
                    let (f, m) = (V3::load_packed(s, data.wrench, 6 * c), V3::load_packed(s, data.wrench, 6 * c + 3));
                    let (f, mut m) = st.wrench_to_parent::<MODIFIED>(f, m);
                    if MODIFIED
                        && c == i + 1
                        && let Some(spin) = model.joints[c].spin
                    {
                        // rotor c spins up on link c − 1 = i: its reaction in frame {i}
                        m += V3::splat(s, spin);
                    }
                    let v = if j.revolute { m.z } else { f.z };
                    v.store(data.mass, (i * n + c) * T::LANES);
                    v.store(data.mass, (c * n + i) * T::LANES);
                    f.store_packed(data.wrench, 6 * c);
                    m.store_packed(data.wrench, 6 * c + 3);
                }
            }
        }
        composite::<T, MODIFIED>(s, &k, model, data, i, g, &mut child);
    }
}

/// One lane group of a long chain ([`BASE_FRAME_FROM`] joints or more): composites and
/// diagonal as in [`group`], then every column's wrench and every joint axis (as a Plücker
/// line) in frame {0} once, and `M_ic` as their dot product.
#[inline(always)]
fn group_long<T: Real, const MODIFIED: bool>(s: T::Simd, model: &CrbaModel, data: &mut CrbaData<'_>, g: usize) {
    let n = model.joints.len();
    let k = Consts::new(s);
    let mut child = SymBody::zero(s);
    for i in (0..n).rev() {
        composite::<T, MODIFIED>(s, &k, model, data, i, g, &mut child);
    }
    // base → tip: the frames' poses in frame {0}, the columns and the axes there
    let (mut rot, mut org) = (M3::splat(s, &DMat3::IDENTITY), V3::splat(s, DVec3::ZERO)); // frame {i−1}
    for i in 0..n {
        let j = &model.joints[i];
        let st = step::<T, MODIFIED>(s, model, data, i, g);
        let (rot_prev, org_prev) = (rot, org);
        (rot, org) = st.pose::<MODIFIED>(s, &rot_prev, org_prev);
        // joint i's frame: {i−1} (standard) or {i} (modified)
        let (jr, jo) = if MODIFIED { (rot, org) } else { (rot_prev, org_prev) };
        let (wf, wm) = (V3::load_packed(s, data.wrench, 6 * i), V3::load_packed(s, data.wrench, 6 * i + 3));
        let (ang, lin, f) = if j.revolute {
            // a revolute joint's unit-motion force has no z component
            (jr.z, jo.cross(jr.z), jr.y.scale_add(wf.y, jr.x.scale(wf.x)))
        } else {
            (V3::splat(s, DVec3::ZERO), jr.z, jr.mul(wf))
        };
        let mut m = jr.mul(wm) + jo.cross(f);
        if MODIFIED && let Some(spin) = j.spin {
            // rotor i on link i − 1: its reaction G·Jm·z_m, z_m given in frame {i−1}
            m += rot_prev.mul(V3::splat(s, spin));
        }
        f.store_packed(data.wrench, 6 * i);
        m.store_packed(data.wrench, 6 * i + 3);
        for (c, x) in [ang.x, ang.y, ang.z, lin.x, lin.y, lin.z].into_iter().enumerate() {
            x.store(data.lines, (c * n + i) * T::LANES);
        }
    }
    // M_ic = a_i·m_c + l_i·f_c, i < c: column c's upper part, each coordinate of the lines a
    // contiguous run over i (which the f64 form vectorises), then mirrored
    let l = T::LANES;
    let (lines, mass) = (&data.lines[..6 * n * l], &mut data.mass[..n * n * l]);
    let coord = |k: usize| lines[k * n * l..(k + 1) * n * l].chunks_exact(l);
    for c in 1..n {
        let (f, m) = (V3::load_packed(s, data.wrench, 6 * c), V3::load_packed(s, data.wrench, 6 * c + 3));
        let column = mass[c * n * l..(c * n + c) * l].chunks_exact_mut(l);
        let lines = coord(0).zip(coord(1)).zip(coord(2)).zip(coord(3).zip(coord(4)).zip(coord(5)));
        for (out, (((ax, ay), az), ((lx, ly), lz))) in column.zip(lines) {
            let a = V3::new(T::load(s, ax, 0), T::load(s, ay, 0), T::load(s, az, 0));
            let p = V3::new(T::load(s, lx, 0), T::load(s, ly, 0), T::load(s, lz, 0));
            (dot(a, m) + dot(p, f)).store(out, 0);
        }
    }
    // row i, columns i + 1..: from entry i of the columns i + 1..
    for i in 0..n {
        let (head, tail) = mass.split_at_mut((i + 1) * n * l);
        let row = head[(i * n + i + 1) * l..].chunks_exact_mut(l);
        for (out, column) in row.zip(tail.chunks_exact(n * l)) {
            T::load(s, &column[i * l..], 0).store(out, 0);
        }
    }
}

/// Step i of the composites tip → base: subtree i's composite from `child` (subtree i + 1 in
/// frame {i}), M_ii, column i's unit-motion wrench in joint i's frame into the wrench scratch,
/// and `child` moved on to subtree i in frame {i−1}.
#[inline(always)]
fn composite<T: Real, const MODIFIED: bool>(
    s: T::Simd,
    k: &Consts<T>,
    model: &CrbaModel,
    data: &mut CrbaData<'_>,
    i: usize,
    g: usize,
    child: &mut SymBody<T>,
) {
    let n = model.joints.len();
    let j = &model.joints[i];
    let sub = SymBody::sum(s, &j.body, child); // subtree i, frame {i}
    // the composite in joint i's frame: {i−1} (standard) or {i} (modified)
    let comp = if MODIFIED {
        sub
    } else {
        let st = step::<T, false>(s, model, data, i, g);
        sub.moved_to_parent::<false>(k, &st)
    };
    if i > 0 {
        *child = if MODIFIED {
            let st = step::<T, true>(s, model, data, i, g);
            sub.moved_to_parent::<true>(k, &st)
        } else {
            comp
        };
    }
    let (f, mut m) = unit_motion_wrench(k.zero, &comp, j.revolute);
    let diag = if j.revolute { m.z } else { f.z };
    (diag + T::splat(s, j.reflected)).store(data.mass, (i * n + i) * T::LANES);
    if !MODIFIED && let Some(spin) = j.spin {
        // rotor i on link i − 1, whose frame is joint i's frame here
        m += V3::splat(s, spin);
    }
    f.store_packed(data.wrench, 6 * i);
    m.store_packed(data.wrench, 6 * i + 3);
}
