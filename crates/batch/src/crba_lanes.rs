//! The SIMD kernel of the composite-rigid-body algorithm across configurations: the joint-space
//! inertia matrix of `rnea_dynamics::crba` (Featherstone 2008, ch. 6, in local DH link frames)
//! one lane per configuration, for both conventions, prismatic joints, the rigid links
//! ([`Motors::None`]) and the full model ([`Motors::Model`]: rotor masses, reflected inertia
//! and Siciliano's full rotor model with its spin inertia and coupling terms).
//!
//! It follows the scalar kernel's variant for short chains (each column's wrench carried joint
//! frame by joint frame towards the base, in its operation order). Not covered (the scalar
//! kernel per row instead): chains of [`BASE_FRAME_FROM`] joints or more, where the scalar
//! kernel projects in the base frame with a different rounding.

use dh_model::{Convention, Robot};
use linalg::DVec3;
use pulp::{Simd, WithSimd};
use rnea_dynamics::{BASE_FRAME_FROM, Motors};

use crate::drive::CHUNK_ROWS;
use crate::lanes::{Lanes, Twist, V, V3, check_rows, dh_soa, dispatch, lane_count, padded, sin_cos_soa};
use crate::spatial_lanes::{Body, Consts, Step, SymBody, link_bodies, rotor_axis, rotor_coupled};

/// Whether the SIMD kernel covers `robot`: chains shorter than [`BASE_FRAME_FROM`].
pub(crate) fn crba_lanes_cover(robot: &Robot) -> bool {
    robot.dof() < BASE_FRAME_FROM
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
    /// Each column's wrench (force, moment) on its way to the base, 6n × CHUNK_ROWS.
    wrench: Vec<f64>,
    /// M, row-major n² × CHUNK_ROWS (both triangles, each pair from one value).
    mass: Vec<f64>,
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
        Self { n, joints, theta: z(n), sin: z(n), cos: z(n), d: z(n), wrench: z(6 * n), mass: z(n * n) }
    }

    /// M(q) (rows × n², row-major) of the chunk's `q` (rows × n, rows ≤ CHUNK_ROWS) into
    /// `mass`, `first_row` its first row in the call.
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        first_row: usize,
        mass: &mut [f64],
    ) -> Result<(), crate::BatchError> {
        let n = self.n;
        let m = self.run_soa(robot, lanes, q, first_row)?;
        to_rows(m, n * n, q.len() / n, mass);
        Ok(())
    }

    /// M(q) of the chunk's `q` left in SoA form: entry (r, c) at quantity r·n + c (both
    /// triangles), n² × CHUNK_ROWS, every lane up to the lane padding computed (padded lanes
    /// at q = 0, a valid M). For the CRBA + Cholesky kernel.
    pub(crate) fn run_soa(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        first_row: usize,
    ) -> Result<&[f64], crate::BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        let modified = robot.convention() == Convention::Modified;
        // a NaN/∞ in q: the first bad value's row
        check_rows("q", q, n, first_row)?;
        dispatch(lanes, CrbaOp { robot, ws: self, q, rows, pad, groups: pad / lane_count, modified });
        Ok(&self.mass)
    }
}

/// The SoA mass matrices (entry (i, c) at quantity i·n + c, both triangles stored by the
/// kernel from the same value: M is symmetric by construction) into `rows` row-major n × n
/// matrices, row by row (each matrix written in order).
fn to_rows(buf: &[f64], nn: usize, rows: usize, out: &mut [f64]) {
    for (r, m) in out.chunks_exact_mut(nn).take(rows).enumerate() {
        for (x, col) in m.iter_mut().zip(buf.chunks_exact(CHUNK_ROWS)) {
            *x = col[r];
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
}

impl WithSimd for CrbaOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { robot, ws, q, rows, pad, groups, modified } = self;
        // inside the dispatched target features: these loops vectorise at this width
        dh_soa(robot, q, rows, pad, &mut ws.theta, &mut ws.d);
        sin_cos_soa(ws.n, pad, &ws.theta, &mut ws.sin, &mut ws.cos);
        for g in 0..groups {
            if modified {
                group::<S, true>(s, ws, g);
            } else {
                group::<S, false>(s, ws, g);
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

/// One lane group: composites tip → base, the diagonal, each column's wrench carried into
/// every ancestor's joint frame and projected on its axis (the scalar `crba_conv`).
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
                    v.store(&mut ws.mass, c, g);
                    v.store(&mut ws.mass, c * n, g);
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
                    v.store(&mut ws.mass, i * n + c, g);
                    v.store(&mut ws.mass, c * n + i, g);
                    f.store_scratch(&mut ws.wrench, 6 * c);
                    m.store_scratch(&mut ws.wrench, 6 * c + 3);
                }
            }
        }
        let sub = SymBody::sum(s, &j.body, &child); // subtree i, frame {i}
        // the composite in joint i's frame: {i−1} (standard) or {i} (modified)
        let comp = if MODIFIED {
            sub
        } else {
            let st = step::<S, false>(s, ws, i, g);
            sub.moved_to_parent::<false>(&k, &st)
        };
        if i > 0 {
            child = if MODIFIED {
                let st = step::<S, true>(s, ws, i, g);
                sub.moved_to_parent::<true>(&k, &st)
            } else {
                comp
            };
        }
        let (f, mut m) = unit_motion_wrench(k.zero, &comp, j.revolute);
        let diag = if j.revolute { m.z } else { f.z };
        (diag + V::splat(s, j.reflected)).store(&mut ws.mass, i * n + i, g);
        if !MODIFIED && let Some(spin) = j.spin {
            // rotor i on link i − 1, whose frame is joint i's frame here
            m += V3::splat(s, spin);
        }
        f.store_scratch(&mut ws.wrench, 6 * i);
        m.store_scratch(&mut ws.wrench, 6 * i + 3);
    }
}
