//! The SIMD kernel of the composite-rigid-body algorithm across configurations: the joint-space
//! inertia matrix of `rnea_dynamics::crba` (Featherstone 2008, ch. 6, in local DH link frames)
//! one lane per configuration, for both conventions, prismatic joints, the rigid links
//! ([`Motors::None`]) and the full model ([`Motors::Model`]: rotor masses, reflected inertia
//! and Siciliano's full rotor model with its spin inertia and coupling terms).
//!
//! It follows the scalar kernel's two variants in their operation order: for short chains each
//! column's wrench carried joint frame by joint frame towards the base, from
//! [`BASE_FRAME_FROM`] joints on every column's wrench and every joint axis moved once to frame
//! {0} and M_ic their dot product. Not covered (the scalar kernel per row instead): chains of
//! more than [`MAX_LANE_DOF`] joints.

use dh_model::{Convention, Robot};
use linalg::{DMat3, DVec3};
use pulp::{Simd, WithSimd};
use rnea_dynamics::{BASE_FRAME_FROM, Motors};

use crate::drive::CHUNK_ROWS;
use crate::lanes::MAX_LANES;
use crate::lanes::{Lanes, M3, Twist, V, V3, check_rows, dh_soa, dispatch, lane_count, padded, sin_cos_soa};
use crate::spatial_lanes::{Body, Consts, Step, SymBody, dot, link_bodies, rotor_axis, rotor_coupled};

/// The longest chain the SIMD kernel takes: its M buffer (n² values of [`CHUNK_ROWS`] rows) is
/// 256 KiB at 32 joints; longer chains run the scalar kernel per row.
pub(crate) const MAX_LANE_DOF: usize = 32;

/// Whether the SIMD kernel covers `robot`: chains of up to [`MAX_LANE_DOF`] joints.
pub(crate) fn crba_lanes_cover(robot: &Robot) -> bool {
    robot.dof() <= MAX_LANE_DOF
}

/// What the kernel needs of one joint, taken from the robot once.
#[derive(Debug, Clone, Copy)]
struct Joint {
    revolute: bool,
    a: f64,
    sa: f64,
    ca: f64,
    form: Twist,
    /// Link i in frame {i} about its origin, with its rotors for [`Motors::Model`].
    body: Body,
    /// G²·Jm for [`Motors::Model`], else 0.
    reflected: f64,
    /// The full rotor model's reaction `G·Jm·z_m` of coupled rotor i on link i − 1, in that
    /// link's frame (`None`: no coupled rotor or [`Motors::None`]).
    spin: Option<DVec3>,
}

/// Per-chunk buffers of the CRBA kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct CrbaLanes {
    n: usize,
    joints: Vec<Joint>,
    /// θ_i, sin θ_i, cos θ_i, d_i of the chunk's rows, n × CHUNK_ROWS each.
    theta: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    d: Vec<f64>,
    /// Each column's wrench (force, moment) on its way to the base, 6n vectors of the current
    /// lane group.
    wrench: Vec<f64>,
    /// Long chains: each joint axis as a Plücker line (angular, linear part) in frame {0}, 6n
    /// vectors of the current lane group (empty for short chains).
    lines: Vec<f64>,
    /// M of the current lane group, entry (r, c) at quantity r·n + c (both triangles, each
    /// pair from one value): n² vectors, contiguous, so that the group's M stays in L1 (in
    /// SoA form, with its stride of CHUNK_ROWS values, the n² quantities' lines share a
    /// sixteenth of L1's sets: a chain of 20 joints spent as long copying M out as computing it).
    group_mass: Vec<f64>,
}

/// Where [`CrbaLanes::run`] puts each lane group's M.
pub(crate) enum MassOut<'a> {
    /// The chunk's rows, row-major n × n matrices (rows × n²).
    Rows(&'a mut [f64]),
    /// SoA form: entry (r, c) at quantity r·n + c (both triangles), n² × CHUNK_ROWS, every
    /// lane up to the lane padding computed (padded lanes at q = 0, a valid M): for the
    /// CRBA + Cholesky kernel, which factors it in place.
    Soa(&'a mut [f64]),
}

impl CrbaLanes {
    /// Buffers for `robot` (which must be covered: [`crba_lanes_cover`]) with `motors`.
    pub(crate) fn new(robot: &Robot, motors: Motors) -> Self {
        let n = robot.dof();
        let model = motors == Motors::Model;
        let bodies = link_bodies(robot, model);
        let joints = robot
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| Joint {
                revolute: j.is_revolute(),
                a: j.a(),
                sa: j.sin_alpha(),
                ca: j.cos_alpha(),
                form: Twist::of(j.sin_alpha(), j.cos_alpha()),
                body: bodies[i],
                reflected: if model { j.reflected_inertia() } else { 0.0 },
                spin: (model && rotor_coupled(robot, i))
                    .then(|| rotor_axis(robot, i) * (j.drive().gear_ratio * j.drive().motor_inertia)),
            })
            .collect();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        let lines = if n >= BASE_FRAME_FROM { z(6 * n) } else { Vec::new() };
        Self {
            n,
            joints,
            theta: z(n),
            sin: z(n),
            cos: z(n),
            d: z(n),
            wrench: z(6 * n),
            lines,
            group_mass: vec![0.0; n * n * MAX_LANES],
        }
    }

    /// M(q) of the chunk's `q` (rows × n, rows ≤ CHUNK_ROWS; `first_row` its first row in the
    /// call) into `out`, each lane group's M copied out while it is in L1.
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        first_row: usize,
        out: MassOut<'_>,
    ) -> Result<(), crate::BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        let modified = robot.convention() == Convention::Modified;
        // a NaN/∞ in q: the first bad value's row
        check_rows("q", q, n, first_row)?;
        dispatch(lanes, CrbaOp { robot, ws: self, q, rows, pad, groups: pad / lane_count, modified, out });
        Ok(())
    }
}

/// The lane group's M (entry (i, c) at quantity i·n + c of `group`, both triangles stored by
/// the kernel from the same value: M is symmetric by construction) into its `rows` of `out`,
/// row-major n × n matrices, each written in order.
#[inline(always)]
fn to_rows(group: &[f64], lanes: usize, nn: usize, rows: std::ops::Range<usize>, out: &mut [f64]) {
    let first = rows.start;
    for (l, m) in out[first * nn..rows.end * nn].chunks_exact_mut(nn).enumerate() {
        for (x, v) in m.iter_mut().zip(group.chunks_exact(lanes)) {
            *x = v[l];
        }
    }
}

struct CrbaOp<'a> {
    robot: &'a Robot,
    ws: &'a mut CrbaLanes,
    q: &'a [f64],
    rows: usize,
    pad: usize,
    groups: usize,
    modified: bool,
    out: MassOut<'a>,
}

impl WithSimd for CrbaOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { robot, ws, q, rows, pad, groups, modified, mut out } = self;
        // inside the dispatched target features: these loops vectorise at this width
        dh_soa(robot, q, rows, pad, &mut ws.theta, &mut ws.d);
        sin_cos_soa::<S>(ws.n, pad, true, &ws.theta, &mut ws.sin, &mut ws.cos);
        let long = ws.n >= BASE_FRAME_FROM;
        for g in 0..groups {
            match (modified, long) {
                (true, false) => group::<S, true>(s, ws, g),
                (false, false) => group::<S, false>(s, ws, g),
                (true, true) => group_long::<S, true>(s, ws, g),
                (false, true) => group_long::<S, false>(s, ws, g),
            }
            let (nn, lanes) = (ws.n * ws.n, S::F64_LANES);
            match &mut out {
                MassOut::Rows(out) => to_rows(&ws.group_mass, lanes, nn, g * lanes..((g + 1) * lanes).min(rows), out),
                MassOut::Soa(out) => (0..nn).for_each(|k| V::load_scratch(s, &ws.group_mass, k).store(out, k, g)),
            }
        }
    }
}

/// Joint i's DH step in lane group g.
#[inline(always)]
fn step<S: Simd, const MODIFIED: bool>(s: S, ws: &CrbaLanes, i: usize, g: usize) -> Step<S> {
    let j = &ws.joints[i];
    let (st, ct, d) = (V::load(s, &ws.sin, i, g), V::load(s, &ws.cos, i, g), V::load(s, &ws.d, i, g));
    let (sa, ca) = (V::splat(s, j.sa), V::splat(s, j.ca));
    let a = V::splat(s, j.a);
    let r = if MODIFIED { V3::new(a, -(d * sa), d * ca) } else { V3::new(a, d * sa, d * ca) };
    Step::new(s, st, ct, j.sa, j.ca, j.form, r)
}

/// Wrench a composite needs for a unit acceleration of a joint along/about its z axis, at rest.
#[inline(always)]
fn unit_motion_wrench<S: Simd>(zero: V<S>, c: &SymBody<S>, revolute: bool) -> (V3<S>, V3<S>) {
    let h = c.h;
    if revolute { (V3::new(-h.y, h.x, zero), c.i_z()) } else { (V3::new(zero, zero, c.m), V3::new(h.y, -h.x, zero)) }
}

/// One lane group of a short chain: composites tip → base, the diagonal, each column's wrench
/// carried into every ancestor's joint frame and projected on its axis (the scalar
/// `crba_conv`).
#[inline(always)]
fn group<S: Simd, const MODIFIED: bool>(s: S, ws: &mut CrbaLanes, g: usize) {
    let n = ws.n;
    let k = Consts::new(s);
    let mut child = SymBody::zero(s);
    for i in (0..n).rev() {
        let j = ws.joints[i];
        // carry the columns of the subtree into joint i's frame and project on its axis
        let carry = if MODIFIED { i + 1 } else { i };
        if carry < n {
            let st = step::<S, MODIFIED>(s, ws, carry, g);
            if i == 0 {
                // the last step: only the projection on joint 1's axis is needed
                for c in 1..n {
                    let (f, m) = (V3::load_scratch(s, &ws.wrench, 6 * c), V3::load_scratch(s, &ws.wrench, 6 * c + 3));
                    let mut v = st.projected_to_parent::<MODIFIED>(f, m, j.revolute);
                    if MODIFIED
                        && c == 1
                        && j.revolute
                        && let Some(spin) = ws.joints[1].spin
                    {
                        v += V::splat(s, spin.z);
                    }
                    v.store_scratch(&mut ws.group_mass, c);
                    v.store_scratch(&mut ws.group_mass, c * n);
                }
            } else {
                for c in i + 1..n {
                    let (f, m) = (V3::load_scratch(s, &ws.wrench, 6 * c), V3::load_scratch(s, &ws.wrench, 6 * c + 3));
                    let (f, mut m) = st.wrench_to_parent::<MODIFIED>(f, m);
                    if MODIFIED
                        && c == i + 1
                        && let Some(spin) = ws.joints[c].spin
                    {
                        // rotor c spins up on link c − 1 = i: its reaction in frame {i}
                        m += V3::splat(s, spin);
                    }
                    let v = if j.revolute { m.z } else { f.z };
                    v.store_scratch(&mut ws.group_mass, i * n + c);
                    v.store_scratch(&mut ws.group_mass, c * n + i);
                    f.store_scratch(&mut ws.wrench, 6 * c);
                    m.store_scratch(&mut ws.wrench, 6 * c + 3);
                }
            }
        }
        composite::<S, MODIFIED>(s, &k, ws, i, g, &mut child);
    }
}

/// One lane group of a long chain ([`BASE_FRAME_FROM`] joints or more, the scalar
/// `crba_base_frame`): composites and diagonal as in [`group`], then every column's wrench and
/// every joint axis (as a Plücker line) in frame {0} once, and `M_ic` as their dot product.
#[inline(always)]
fn group_long<S: Simd, const MODIFIED: bool>(s: S, ws: &mut CrbaLanes, g: usize) {
    let n = ws.n;
    let k = Consts::new(s);
    let mut child = SymBody::zero(s);
    for i in (0..n).rev() {
        composite::<S, MODIFIED>(s, &k, ws, i, g, &mut child);
    }
    // base → tip: the frames' poses in frame {0}, the columns and the axes there
    let (mut rot, mut org) = (M3::splat(s, &DMat3::IDENTITY), V3::splat(s, DVec3::ZERO)); // frame {i−1}
    for i in 0..n {
        let j = ws.joints[i];
        let st = step::<S, MODIFIED>(s, ws, i, g);
        let (rot_prev, org_prev) = (rot, org);
        (rot, org) = st.pose::<MODIFIED>(s, &rot_prev, org_prev);
        // joint i's frame: {i−1} (standard) or {i} (modified)
        let (jr, jo) = if MODIFIED { (rot, org) } else { (rot_prev, org_prev) };
        let (wf, wm) = (V3::load_scratch(s, &ws.wrench, 6 * i), V3::load_scratch(s, &ws.wrench, 6 * i + 3));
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
        f.store_scratch(&mut ws.wrench, 6 * i);
        m.store_scratch(&mut ws.wrench, 6 * i + 3);
        ang.store_scratch(&mut ws.lines, 6 * i);
        lin.store_scratch(&mut ws.lines, 6 * i + 3);
    }
    // M_ic = a_i·m_c + l_i·f_c, i < c, both triangles from the one value
    for c in 1..n {
        let (f, m) = (V3::load_scratch(s, &ws.wrench, 6 * c), V3::load_scratch(s, &ws.wrench, 6 * c + 3));
        for i in 0..c {
            let (a, l) = (V3::load_scratch(s, &ws.lines, 6 * i), V3::load_scratch(s, &ws.lines, 6 * i + 3));
            let v = dot(a, m) + dot(l, f);
            v.store_scratch(&mut ws.group_mass, i * n + c);
            v.store_scratch(&mut ws.group_mass, c * n + i);
        }
    }
}

/// Step i of the composites tip → base (the scalar `composites`): subtree i's composite from
/// `child` (subtree i + 1 in frame {i}), M_ii, column i's unit-motion wrench in joint i's
/// frame into the wrench scratch, and `child` moved on to subtree i in frame {i−1}.
#[inline(always)]
fn composite<S: Simd, const MODIFIED: bool>(
    s: S,
    k: &Consts<S>,
    ws: &mut CrbaLanes,
    i: usize,
    g: usize,
    child: &mut SymBody<S>,
) {
    let n = ws.n;
    let j = ws.joints[i];
    let sub = SymBody::sum(s, &j.body, child); // subtree i, frame {i}
    // the composite in joint i's frame: {i−1} (standard) or {i} (modified)
    let comp = if MODIFIED {
        sub
    } else {
        let st = step::<S, false>(s, ws, i, g);
        sub.moved_to_parent::<false>(k, &st)
    };
    if i > 0 {
        *child = if MODIFIED {
            let st = step::<S, true>(s, ws, i, g);
            sub.moved_to_parent::<true>(k, &st)
        } else {
            comp
        };
    }
    let (f, mut m) = unit_motion_wrench(k.zero, &comp, j.revolute);
    let diag = if j.revolute { m.z } else { f.z };
    (diag + V::splat(s, j.reflected)).store_scratch(&mut ws.group_mass, i * n + i);
    if !MODIFIED && let Some(spin) = j.spin {
        // rotor i on link i − 1, whose frame is joint i's frame here
        m += V3::splat(s, spin);
    }
    f.store_scratch(&mut ws.wrench, 6 * i);
    m.store_scratch(&mut ws.wrench, 6 * i + 3);
}
