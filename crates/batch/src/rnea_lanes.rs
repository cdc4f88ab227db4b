//! The SIMD kernel of the recursive Newton–Euler algorithm across configurations: the
//! recursion of `rnea_dynamics::rnea` (local DH link frames, Siciliano et al. 2009 §7.5) one
//! lane per configuration, for both conventions, prismatic joints, gravity, link-side
//! friction, reflected rotor inertia, rotor masses and the spin terms of Siciliano's full
//! rotor model: every robot and every option of the scalar kernel.

use dh_model::{Convention, Robot};
use linalg::DVec3;
use pulp::{Simd, WithSimd};
use rnea_dynamics::{Motors, RneaOptions};

use crate::drive::CHUNK_ROWS;
use crate::lanes::{
    K, KV3, Lanes, M3, Twist, V, V3, check_rows, dh_soa, dispatch, first_bad_row, lane_count, padded, to_soa,
};
use crate::spatial_lanes::{Body, dot, link_bodies, rotor_axis, rotor_coupled};

/// Rotor i + 1 of Siciliano's full rotor model on link i ([`rotor_coupled`]): its axis in
/// frame {i} and G·Jm.
#[derive(Debug, Clone, Copy)]
struct Spin {
    axis: DVec3,
    gj: f64,
}

/// A joint's DH constants as the kernel applies them: the twist with its structural zeros
/// ([`Twist`]), sin α and cos α (exact where the twist is special), and for a revolute joint
/// the constant origin offset r of its frame (modified: (a, −d·sin α, d·cos α), standard:
/// (a, d·sin α, d·cos α)).
#[derive(Debug, Clone, Copy)]
struct JointConsts {
    twist: Twist,
    sa: f64,
    ca: f64,
    a: f64,
    r: DVec3,
}

/// Per-chunk buffers of the RNEA kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct RneaLanes {
    n: usize,
    opts: RneaOptions,
    joints: Vec<JointConsts>,
    bodies: Vec<Body>,
    /// `spins[i]`: the spin of rotor i + 1 on link i.
    spins: Vec<Option<Spin>>,
    /// θ_i, sin θ_i, cos θ_i, d_i, q̇_i, q̈_i and the joint-local torque (reflected inertia,
    /// friction) of the chunk's rows, n × CHUNK_ROWS each.
    theta: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    d: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    /// Link forces and moments of the forward pass, 6n × CHUNK_ROWS.
    links: Vec<f64>,
}

impl RneaLanes {
    /// Buffers for `robot` with `opts`.
    pub(crate) fn new(robot: &Robot, opts: RneaOptions) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        let modified = robot.convention() == Convention::Modified;
        let joints = robot
            .joints()
            .iter()
            .map(|j| {
                let (twist, sa, ca) = Twist::of_joint(j);
                let d = j.d();
                let r = if modified { DVec3::new(j.a(), -(d * sa), d * ca) } else { DVec3::new(j.a(), d * sa, d * ca) };
                JointConsts { twist, sa, ca, a: j.a(), r }
            })
            .collect();
        Self {
            n,
            opts,
            joints,
            bodies: link_bodies(robot, opts.motors == Motors::Model),
            spins: (0..n)
                .map(|i| {
                    let next = i + 1;
                    (opts.motors == Motors::Model && next < n && rotor_coupled(robot, next)).then(|| {
                        let d = robot.joints()[next].drive();
                        Spin { axis: rotor_axis(robot, next), gj: d.gear_ratio * d.motor_inertia }
                    })
                })
                .collect(),
            theta: z(n),
            sin: z(n),
            cos: z(n),
            d: z(n),
            qd: z(n),
            qdd: z(n),
            tau: z(n),
            links: z(6 * n),
        }
    }

    /// τ (rows × n into `tau`) of the chunk's `q`, `qd`, `qdd` (rows × n; `None`: zero),
    /// `first_row` its first row in the call.
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        qd: Option<&[f64]>,
        qdd: Option<&[f64]>,
        first_row: usize,
        tau: &mut [f64],
    ) -> Result<(), crate::BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        // a NaN/∞ in the inputs: the first bad value's row (θ or d overflowing on finite
        // inputs computes on, as the scalar kernel would)
        let check = |what, v: Option<&[f64]>| v.map_or(Ok(()), |v| check_rows(what, v, n, first_row));
        first_bad_row([check("q", Some(q)), check("qd", qd), check("qdd", qdd)])?;
        dispatch(lanes, RneaOp { robot, ws: self, q, qd, qdd, rows, pad, lane_count });
        crate::lanes::from_soa(&self.tau, n, rows, tau);
        Ok(())
    }

    /// The chunk's inputs in SoA, and the joint-local torque (reflected inertia, friction),
    /// in the scalar kernel's order.
    #[inline(always)]
    fn prepare(&mut self, robot: &Robot, q: &[f64], qd: Option<&[f64]>, qdd: Option<&[f64]>, rows: usize, pad: usize) {
        let n = self.n;
        dh_soa(robot, q, rows, pad, &mut self.theta, &mut self.d);
        for (src, dst) in [(qd, &mut self.qd), (qdd, &mut self.qdd)] {
            match src {
                Some(v) => to_soa(v, n, rows, pad, 0.0, dst),
                None => (0..n).for_each(|i| dst[i * CHUNK_ROWS..i * CHUNK_ROWS + pad].fill(0.0)),
            }
        }
        let (model, friction) = (self.opts.motors == Motors::Model, self.opts.friction);
        for (i, j) in robot.joints().iter().enumerate() {
            let (reflected, viscous, coulomb) = (j.reflected_inertia(), j.viscous_link_side(), j.coulomb_link_side());
            let col = i * CHUNK_ROWS..i * CHUNK_ROWS + pad;
            let (t, v, a) = (&mut self.tau[col.clone()], &self.qd[col.clone()], &self.qdd[col]);
            match (model, friction) {
                (false, false) => t.fill(0.0),
                (true, false) => t.iter_mut().zip(a).for_each(|(t, a)| *t = reflected * a),
                (m, true) => {
                    for ((t, &v), &a) in t.iter_mut().zip(v).zip(a) {
                        let rr = if m { reflected * a } else { 0.0 };
                        let c = f64::from(u8::from(v > 0.0)) * coulomb[0] + f64::from(u8::from(v < 0.0)) * coulomb[1];
                        *t = rr + (viscous * v + c);
                    }
                }
            }
        }
    }
}

struct RneaOp<'a> {
    robot: &'a Robot,
    ws: &'a mut RneaLanes,
    q: &'a [f64],
    qd: Option<&'a [f64]>,
    qdd: Option<&'a [f64]>,
    rows: usize,
    pad: usize,
    lane_count: usize,
}

impl WithSimd for RneaOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { robot, ws, q, qd, qdd, rows, pad, lane_count } = self;
        // inside the dispatched target features: these loops vectorise at this width
        ws.prepare(robot, q, qd, qdd, rows, pad);
        let groups = pad / lane_count;
        crate::lanes::sin_cos_soa::<S>(ws.n, pad, true, &ws.theta, &mut ws.sin, &mut ws.cos);
        let modified = robot.convention() == Convention::Modified;
        for g in 0..groups {
            if modified {
                group::<S, true>(s, robot, ws, g);
            } else {
                group::<S, false>(s, robot, ws, g);
            }
        }
    }
}

/// `R_iᵀ·v` (the scalar `Step::rot_t`), `Rx(α)` by its twist.
#[inline(always)]
fn rot_t<S: Simd, const MODIFIED: bool>(tw: Twist, st: V<S>, ct: V<S>, sa: V<S>, ca: V<S>, v: V3<S>) -> V3<S> {
    if MODIFIED {
        let (y, z) = tw.rx_t(sa, ca, v.y, v.z);
        V3::new(ct.mul_add(v.x, st * y), ct.mul_sub(y, st * v.x), z)
    } else {
        let (x, y) = (ct.mul_add(v.x, st * v.y), ct.mul_sub(v.y, st * v.x));
        let (y, z) = tw.rx_t(sa, ca, y, v.z);
        V3::new(x, y, z)
    }
}

/// `R_i·v` (the scalar `Step::rot`), `Rx(α)` by its twist.
#[inline(always)]
fn rot<S: Simd, const MODIFIED: bool>(tw: Twist, st: V<S>, ct: V<S>, sa: V<S>, ca: V<S>, v: V3<S>) -> V3<S> {
    if MODIFIED {
        let (x, y) = (ct.mul_sub(v.x, st * v.y), st.mul_add(v.x, ct * v.y));
        let (y, z) = tw.rx(sa, ca, y, v.z);
        V3::new(x, y, z)
    } else {
        let (y, z) = tw.rx(sa, ca, v.y, v.z);
        V3::new(ct.mul_sub(v.x, st * y), st.mul_add(v.x, ct * y), z)
    }
}

/// Joint i's origin offset r with its structural zeros: the constant of a revolute joint,
/// or from the lanes' d of a prismatic one.
#[inline(always)]
fn offset<S: Simd, const MODIFIED: bool>(s: S, jc: &JointConsts, revolute: bool, d: V<S>) -> KV3<S> {
    if revolute {
        return KV3 { x: K::splat(s, jc.r.x), y: K::splat(s, jc.r.y), z: K::splat(s, jc.r.z) };
    }
    let (sa, ca) = (V::splat(s, jc.sa), V::splat(s, jc.ca));
    // modified: r.y = −d·sin α, standard: r.y = d·sin α; r.z = d·cos α
    let (y, z) = match jc.twist {
        Twist::Zero => (K::Zero, K::Val { v: d, neg: -d }),
        Twist::Pi => (K::Zero, K::Val { v: -d, neg: d }),
        Twist::Plus | Twist::Minus => {
            let up = (jc.twist == Twist::Plus) != MODIFIED;
            (if up { K::Val { v: d, neg: -d } } else { K::Val { v: -d, neg: d } }, K::Zero)
        }
        Twist::General => (K::lanes(if MODIFIED { -(d * sa) } else { d * sa }), K::lanes(d * ca)),
    };
    KV3 { x: K::splat(s, jc.a), y, z }
}

/// One lane group: the forward pass base → tip, then the backward pass tip → base.
#[inline(always)]
fn group<S: Simd, const MODIFIED: bool>(s: S, robot: &Robot, ws: &mut RneaLanes, g: usize) {
    let n = ws.n;
    let zero = V::splat(s, 0.0);
    let two = V::splat(s, 2.0);
    let z3 = V3::new(zero, zero, zero);
    let mut w = z3;
    let mut dw = z3;
    let mut acc =
        if ws.opts.gravity { V3::splat(s, -(robot.base().matrix3.transpose() * robot.gravity())) } else { z3 };
    let joints = robot.joints();
    for i in 0..n {
        let (j, jc) = (&joints[i], ws.joints[i]);
        let b = &ws.bodies[i];
        let (st, ct) = (V::load(s, &ws.sin, i, g), V::load(s, &ws.cos, i, g));
        let (tw, sa, ca) = (jc.twist, V::splat(s, jc.sa), V::splat(s, jc.ca));
        let r = offset::<S, MODIFIED>(s, &jc, j.is_revolute(), V::load(s, &ws.d, i, g));
        let (v, a) = (V::load(s, &ws.qd, i, g), V::load(s, &ws.qdd, i, g));
        if MODIFIED {
            let ap = acc + r.rcross(dw, zero) + w.cross(r.rcross(w, zero));
            let wr = rot_t::<S, true>(tw, st, ct, sa, ca, w);
            dw = rot_t::<S, true>(tw, st, ct, sa, ca, dw);
            acc = rot_t::<S, true>(tw, st, ct, sa, ca, ap);
            if j.is_revolute() {
                w = V3::new(wr.x, wr.y, wr.z + v);
                dw = V3::new(wr.y.mul_add(v, dw.x), dw.y - wr.x * v, dw.z + a);
            } else {
                w = wr;
                let v2 = two * v;
                acc = V3::new(w.y.mul_add(v2, acc.x), acc.y - w.x * v2, acc.z + a);
            }
        } else if j.is_revolute() {
            let wp = V3::new(w.x, w.y, w.z + v);
            let dwp = V3::new(w.y.mul_add(v, dw.x), dw.y - w.x * v, dw.z + a);
            w = rot_t::<S, false>(tw, st, ct, sa, ca, wp);
            dw = rot_t::<S, false>(tw, st, ct, sa, ca, dwp);
            acc = rot_t::<S, false>(tw, st, ct, sa, ca, acc) + r.rcross(dw, zero) + w.cross(r.rcross(w, zero));
        } else {
            w = rot_t::<S, false>(tw, st, ct, sa, ca, w);
            dw = rot_t::<S, false>(tw, st, ct, sa, ca, dw);
            let zi = V3::new(zero, sa, ca);
            acc = rot_t::<S, false>(tw, st, ct, sa, ca, V3::new(acc.x, acc.y, acc.z + a))
                + r.rcross(dw, zero)
                + w.cross(r.rcross(w, zero))
                + w.cross(zi).scale(two * v);
        }
        // Newton–Euler of body i about the origin of {i}
        let (m, h, i_o) = (V::splat(s, b.m), V3::splat(s, b.h), M3::splat(s, &b.i_o));
        let wh = w.cross(h);
        let mut nm = i_o.mul(dw) + w.cross(i_o.mul(w)) + h.cross(acc);
        let f = acc.scale_add(m, dw.cross(h)) + w.cross(wh);
        if let Some(sp) = ws.spins[i] {
            // rotor i+1 on link i: spin terms beyond its rigid inertia Jm·z·zᵀ (in body i)
            let (z, gj) = (V3::splat(s, sp.axis), V::splat(s, sp.gj));
            let (vn, an) = (V::load(s, &ws.qd, i + 1, g), V::load(s, &ws.qdd, i + 1, g));
            nm += (z.scale(an) + w.cross(z).scale(vn)).scale(gj);
            (V::load(s, &ws.tau, i + 1, g) + gj * dot(z, dw)).store(&mut ws.tau, i + 1, g);
        }
        f.store_scratch(&mut ws.links, 6 * i);
        nm.store_scratch(&mut ws.links, 6 * i + 3);
    }
    // backward pass: the wrench of subtree i across joint i
    let (mut fc, mut nc) = (z3, z3);
    for i in (0..n).rev() {
        let (j, jc) = (&joints[i], ws.joints[i]);
        let (st, ct) = (V::load(s, &ws.sin, i, g), V::load(s, &ws.cos, i, g));
        let (tw, sa, ca) = (jc.twist, V::splat(s, jc.sa), V::splat(s, jc.ca));
        let r = offset::<S, MODIFIED>(s, &jc, j.is_revolute(), V::load(s, &ws.d, i, g));
        let f = V3::load_scratch(s, &ws.links, 6 * i) + fc;
        let m = V3::load_scratch(s, &ws.links, 6 * i + 3) + nc;
        let mut t = V::load(s, &ws.tau, i, g);
        if MODIFIED {
            t += if j.is_revolute() { m.z } else { f.z };
            let fr = rot::<S, true>(tw, st, ct, sa, ca, f);
            (fc, nc) = (fr, rot::<S, true>(tw, st, ct, sa, ca, m) + r.cross(fr, zero));
        } else {
            let mr = m + r.cross(f, zero);
            (fc, nc) = (rot::<S, false>(tw, st, ct, sa, ca, f), rot::<S, false>(tw, st, ct, sa, ca, mr));
            t += if j.is_revolute() { nc.z } else { fc.z };
        }
        t.store(&mut ws.tau, i, g);
    }
}
