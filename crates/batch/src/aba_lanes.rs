//! The SIMD kernel of the articulated-body algorithm across configurations: the forward
//! dynamics of `rnea_dynamics::aba` (Featherstone 2008, §7.3, Table 7.1, specialised to DH
//! chains: every body in its joint frame B_i, steps of the modified-DH form
//! `Tx(ā)·Rx(ᾱ)·Rz(θ)·Tz(d)`) one lane per configuration, in the scalar kernel's operation
//! order: both conventions, prismatic joints, gravity, link-side friction, reflected rotor
//! inertia and rotor masses. It covers what the scalar ABA covers
//! (`rnea_dynamics::aba_supports`); Siciliano's full rotor model with coupled rotors runs the
//! scalar CRBA + Cholesky per row instead (`forward.rs`).

use dh_model::{Convention, Robot};
use linalg::{DMat3, DVec3};
use pulp::{Simd, WithSimd};
use rnea_dynamics::{DynamicsError, Motors, RneaOptions};

use crate::BatchError;
use crate::drive::CHUNK_ROWS;
use crate::lanes::{
    Lanes, M3, Twist, V, V3, check_states, dh_soa, dispatch, from_soa, lane_count, padded, sin_cos_soa, to_soa,
};
use crate::spatial_lanes::{Body, Consts, Step, Sym, SymBody, link_bodies, m_mul_skew, m_sub, m_sub_outer, m_t, skew};

/// What the kernel needs of one joint and its link, computed once (the scalar `AbaJoint`).
#[derive(Debug, Clone, Copy)]
struct Joint {
    revolute: bool,
    /// ā_i, sin ᾱ_i, cos ᾱ_i of the constant part Tx(ā)·Rx(ᾱ) of the step into B_i.
    a: f64,
    sa: f64,
    ca: f64,
    form: Twist,
    /// Link i in B_i about its origin (with the next rotor's mass for [`Motors::Model`]).
    body: Body,
    /// The armature G²·Jm added to D_i for [`Motors::Model`].
    reflected: Option<f64>,
}

/// Link i's body (frame {i}, about its origin) moved into B_i = {i}·(Tx(a_i)·Rx(α_i))⁻¹ of
/// standard DH: the scalar kernel's `SymBody::moved_to_parent` at θ = 0, d = 0, evaluated by
/// the one-lane instantiation of the same code.
fn standard_body_in_joint_frame(b: &Body, a: f64, sa: f64, ca: f64) -> Body {
    let s = pulp::Scalar::new();
    let zero = V::splat(s, 0.0);
    let step = Step::new(s, zero, V::splat(s, 1.0), sa, ca, Twist::of(sa, ca), V3::new(V::splat(s, a), zero, zero));
    let moved = SymBody::sum(s, b, &SymBody::zero(s)).moved_to_parent::<false>(&Consts::new(s), &step);
    let mut buf = vec![0.0; 10 * CHUNK_ROWS];
    let Sym { xx, yy, zz, xy, xz, yz } = moved.i;
    for (k, v) in [moved.m, moved.h.x, moved.h.y, moved.h.z, xx, yy, zz, xy, xz, yz].into_iter().enumerate() {
        v.store(&mut buf, k, 0);
    }
    let e = |k: usize| buf[k * CHUNK_ROWS];
    let i_o =
        DMat3::from_cols(DVec3::new(e(4), e(7), e(8)), DVec3::new(e(7), e(5), e(9)), DVec3::new(e(8), e(9), e(6)));
    Body { m: e(0), h: DVec3::new(e(1), e(2), e(3)), i_o }
}

/// Per-chunk buffers of the ABA kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct AbaLanes {
    n: usize,
    opts: RneaOptions,
    joints: Vec<Joint>,
    /// θ_i, sin θ_i, cos θ_i, d_i, q̇_i and τ_i minus friction of the chunk's rows,
    /// n × CHUNK_ROWS each.
    theta: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    d: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    /// Velocity-product accelerations c_i (angular, linear) and rigid bias forces p_i
    /// (moment, force) of pass 1, 6n × CHUNK_ROWS each.
    c: Vec<f64>,
    p: Vec<f64>,
    /// U_i = I^A_i·S_i (angular, linear), 6n × CHUNK_ROWS; D_i and u_i, n × CHUNK_ROWS.
    u6: Vec<f64>,
    dd: Vec<f64>,
    u: Vec<f64>,
    /// q̈, n × CHUNK_ROWS.
    qdd: Vec<f64>,
}

impl AbaLanes {
    /// Buffers for `robot` with `opts` (which the ABA must support:
    /// `rnea_dynamics::aba_supports`).
    pub(crate) fn new(robot: &Robot, opts: RneaOptions) -> Self {
        let n = robot.dof();
        let joints = robot.joints();
        let modified = robot.convention() == Convention::Modified;
        let motors = opts.motors == Motors::Model;
        let rigid = link_bodies(robot, false);
        let pre = |i: usize| match (modified, i) {
            (true, _) => (joints[i].a(), joints[i].sin_alpha(), joints[i].cos_alpha()),
            (false, 0) => (0.0, 0.0, 1.0),
            (false, _) => (joints[i - 1].a(), joints[i - 1].sin_alpha(), joints[i - 1].cos_alpha()),
        };
        let consts = (0..n)
            .map(|i| {
                let (a, sa, ca) = pre(i);
                let j = &joints[i];
                let rigid = if modified {
                    rigid[i]
                } else {
                    standard_body_in_joint_frame(&rigid[i], j.a(), j.sin_alpha(), j.cos_alpha())
                };
                // rotor i+1's mass sits on this link at (ā_{i+1}, 0, 0) of B_i
                let body = if motors && i + 1 < n {
                    rigid.add(&Body::point(joints[i + 1].drive().motor_mass, DVec3::new(pre(i + 1).0, 0.0, 0.0)))
                } else {
                    rigid
                };
                Joint {
                    revolute: j.is_revolute(),
                    a,
                    sa,
                    ca,
                    form: Twist::of(sa, ca),
                    body,
                    reflected: motors.then(|| j.reflected_inertia()),
                }
            })
            .collect();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        Self {
            n,
            opts,
            joints: consts,
            theta: z(n),
            sin: z(n),
            cos: z(n),
            d: z(n),
            qd: z(n),
            tau: z(n),
            c: z(6 * n),
            p: z(6 * n),
            u6: z(6 * n),
            dd: z(n),
            u: z(n),
            qdd: z(n),
        }
    }

    /// q̈ (rows × n into `qdd`) of the chunk's `q`, `qd`, `tau` (rows × n, rows ≤
    /// CHUNK_ROWS), `first_row` its first row in the call.
    ///
    /// # Errors
    /// The lowest row's NaN/∞ (q before q̇ before τ within a row), else the lowest row where a
    /// joint has no articulated inertia (D_i ≤ 0 or not finite, the joint nearest the tip, as
    /// the scalar kernel reports it).
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        first_row: usize,
        qdd: &mut [f64],
    ) -> Result<(), BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        check_states(q, qd, tau, n, first_row)?;
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        let modified = robot.convention() == Convention::Modified;
        let gravity =
            if self.opts.gravity { -(robot.base().matrix3.transpose() * robot.gravity()) } else { DVec3::ZERO };
        let op = AbaOp { robot, ws: self, q, qd, tau, rows, pad, groups: pad / lane_count, modified, gravity };
        if !dispatch(lanes, op) {
            for r in 0..rows {
                let bad =
                    (0..n).rev().map(|i| (i, self.dd[i * CHUNK_ROWS + r])).find(|(_, d)| !d.is_finite() || *d <= 0.0);
                if let Some((joint, pivot)) = bad {
                    return Err(BatchError::dynamics(first_row + r, DynamicsError::Singular { joint, pivot }));
                }
            }
        }
        from_soa(&self.qdd, n, rows, qdd);
        Ok(())
    }

    /// The chunk's inputs in SoA: θ, d, q̇ and τ minus friction (`Joint::friction`).
    #[inline(always)]
    fn prepare(&mut self, robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64], rows: usize, pad: usize) {
        let n = self.n;
        dh_soa(robot, q, rows, pad, &mut self.theta, &mut self.d);
        to_soa(qd, n, rows, pad, 0.0, &mut self.qd);
        to_soa(tau, n, rows, pad, 0.0, &mut self.tau);
        if self.opts.friction {
            for (i, j) in robot.joints().iter().enumerate() {
                let (viscous, coulomb) = (j.viscous_link_side(), j.coulomb_link_side());
                let col = i * CHUNK_ROWS..i * CHUNK_ROWS + pad;
                for (t, &v) in self.tau[col.clone()].iter_mut().zip(&self.qd[col]) {
                    // `Joint::friction` branch-free (random signs would defeat the branch
                    // predictor): the same value, up to the sign of a zero Coulomb term
                    let c = f64::from(u8::from(v > 0.0)) * coulomb[0] + f64::from(u8::from(v < 0.0)) * coulomb[1];
                    *t -= viscous * v + c;
                }
            }
        }
    }
}

struct AbaOp<'a> {
    robot: &'a Robot,
    ws: &'a mut AbaLanes,
    q: &'a [f64],
    qd: &'a [f64],
    tau: &'a [f64],
    rows: usize,
    pad: usize,
    groups: usize,
    modified: bool,
    /// The base's acceleration −g in frame {0}.
    gravity: DVec3,
}

impl WithSimd for AbaOp<'_> {
    /// Whether every row's D_i is positive and finite.
    type Output = bool;
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) -> bool {
        let Self { robot, ws, q, qd, tau, rows, pad, groups, modified, gravity } = self;
        // inside the dispatched target features: these loops vectorise at this width
        ws.prepare(robot, q, qd, tau, rows, pad);
        // linalg's unfused fdlibm kernel, the scalar kernels' sines and cosines bit for bit
        // (stanford's rigid q̈ amplifies their rounding: see `to_child`)
        sin_cos_soa::<S>(ws.n, pad, false, &ws.theta, &mut ws.sin, &mut ws.cos);
        for g in 0..groups {
            if modified {
                group::<S, true>(s, ws, g, gravity);
            } else {
                group::<S, false>(s, ws, g, gravity);
            }
        }
        // 0 < D ≤ f64::MAX (false for NaN), without a branch per value
        let dd = &ws.dd;
        (0..ws.n).all(|i| dd[i * CHUNK_ROWS..][..rows].iter().fold(true, |ok, &d| ok & (d > 0.0) & (d <= f64::MAX)))
    }
}

/// Joint i's step into B_i in lane group g: `Tx(ā)·Rx(ᾱ)·Rz(θ)·Tz(d)`, origin
/// `r = (ā, −sin ᾱ·d, cos ᾱ·d)`.
#[inline(always)]
fn step<S: Simd>(s: S, ws: &AbaLanes, i: usize, g: usize) -> Step<S> {
    let j = &ws.joints[i];
    let (st, ct, d) = (V::load(s, &ws.sin, i, g), V::load(s, &ws.cos, i, g), V::load(s, &ws.d, i, g));
    let r = V3::new(V::splat(s, j.a), V::splat(s, -j.sa) * d, V::splat(s, j.ca) * d);
    Step::new(s, st, ct, j.sa, j.ca, j.form, r)
}

/// Parent coordinates → B_i: `Rz(−θ)·Rx(−ᾱ)·x`, `Rx` skipped where ᾱ = 0. Neither fused nor
/// with ±π/2 taken as exact ([`Twist`]), in the scalar kernel's rounding (as
/// [`dot_unfused`]): passes 1 and 3 carry the base's acceleration (gravity) to the tip, and a
/// rounding difference there reaches q̈ of a light end link multiplied by 1/D (stanford's
/// rigid model, 2000 random states: 3·10⁻¹⁴ relative with these fused, 2.3·10⁻¹⁴ with ±π/2
/// exact, against 10⁻¹⁴ allowed; pass 2 fused and with ±π/2 exact leaves it as it was).
#[inline(always)]
fn to_child<S: Simd>(st: &Step<S>, v: V3<S>) -> V3<S> {
    let (y, z) = match st.form {
        Twist::Zero => (v.y, v.z),
        _ => {
            let (sa, ca) = (st.sa, st.ca);
            (ca * v.y + sa * v.z, -sa * v.y + ca * v.z)
        }
    };
    let (st, ct) = (st.st, st.ct);
    V3::new(ct * v.x + st * y, -st * v.x + ct * y, z)
}

/// What joint i passes to its parent's articulated inertia `[[A, B], [Bᵀ, C]]` and bias force
/// (moment, force), in the parent's frame about its origin.
#[derive(Clone, Copy)]
struct ToParent<S: Simd> {
    a: Sym<S>,
    b: M3<S>,
    c: Sym<S>,
    pn: V3<S>,
    pf: V3<S>,
}

/// One lane group: the scalar `aba_unchecked`'s three passes.
#[inline(always)]
fn group<S: Simd, const MODIFIED: bool>(s: S, ws: &mut AbaLanes, g: usize, gravity: DVec3) {
    let n = ws.n;
    let k = Consts::new(s);
    let zero = k.zero;
    let z3 = V3::new(zero, zero, zero);

    // Pass 1, base to tip: velocities, velocity-product accelerations, rigid bias forces.
    let (mut w_par, mut v_par) = (z3, z3);
    for i in 0..n {
        let j = ws.joints[i];
        let st = step(s, ws, i, g);
        let mut w = to_child(&st, w_par);
        let mut v = to_child(&st, v_par + cross_unfused(w_par, st.r));
        let qdi = V::load(s, &ws.qd, i, g);
        let (c_ang, c_lin) = if j.revolute {
            w = V3::new(w.x, w.y, w.z + qdi);
            (V3::new(w.y * qdi, -w.x * qdi, zero), V3::new(v.y * qdi, -v.x * qdi, zero))
        } else {
            v = V3::new(v.x, v.y, v.z + qdi);
            (z3, V3::new(w.y * qdi, -w.x * qdi, zero))
        };
        let (m, h, io) = (V::splat(s, j.body.m), V3::splat(s, j.body.h), M3::splat(s, &j.body.i_o));
        // not fused, as the scalar: the bias forces carry pass 1's rounding into q̈ as
        // `to_child`'s (a random 10-joint arm: 1.4·10⁻¹⁴ relative fused, 1.0·10⁻¹⁴ not;
        // stanford's rigid model, 2000 random states: 2.4·10⁻¹³ with the cross products and
        // I·ω fused, 1.8·10⁻¹⁶ not)
        let n_lin = mat_vec_unfused(&io, w) + cross_unfused(h, v);
        let f_lin = v.scale(m) - cross_unfused(h, w);
        let pa_n = cross_unfused(w, n_lin) + cross_unfused(v, f_lin);
        let pa_f = cross_unfused(w, f_lin);
        c_ang.store_scratch(&mut ws.c, 6 * i);
        c_lin.store_scratch(&mut ws.c, 6 * i + 3);
        pa_n.store_scratch(&mut ws.p, 6 * i);
        pa_f.store_scratch(&mut ws.p, 6 * i + 3);
        w_par = w;
        v_par = v;
    }

    // Pass 2, tip to base: articulated inertias `[[A, B], [Bᵀ, C]]` and bias forces; what
    // joint i + 1 passes to its parent is added to link i's own, as the scalar `+=`.
    let one = V::splat(s, 1.0);
    let mut from_child: Option<ToParent<S>> = None;
    for i in (0..n).rev() {
        let j = ws.joints[i];
        let (m, h, io) = (V::splat(s, j.body.m), V3::splat(s, j.body.h), Sym::splat(s, &j.body.i_o));
        let (mut pa_n, mut pa_f) = (V3::load_scratch(s, &ws.p, 6 * i), V3::load_scratch(s, &ws.p, 6 * i + 3));
        // link i's own inertia `[[I, [h]×], [[h]×ᵀ, m·1]]`, plus what joint i + 1 passes
        let (a, b, c) = if let Some(ToParent { a: a_par, b: b_par, c: c_par, pn: pn_par, pf: pf_par }) = from_child {
            pa_n += pn_par;
            pa_f += pf_par;
            (io.add(&a_par), add_skew(&b_par, h), c_par.add_diag(m))
        } else {
            let c = Sym { xx: m, yy: m, zz: m, xy: zero, xz: zero, yz: zero };
            (io, skew(zero, h), c)
        };
        let tau_i = V::load(s, &ws.tau, i, g);
        let (ut, ub, mut di, ui) = if j.revolute {
            (a.z(), V3::new(b.x.z, b.y.z, b.z.z), a.zz, tau_i - pa_n.z)
        } else {
            (b.z, c.z(), c.zz, tau_i - pa_f.z)
        };
        if let Some(reflected) = j.reflected {
            di += V::splat(s, reflected);
        }
        ut.store_scratch(&mut ws.u6, 6 * i);
        ub.store_scratch(&mut ws.u6, 6 * i + 3);
        di.store(&mut ws.dd, i, g);
        ui.store_scratch(&mut ws.u, i);
        if i == 0 {
            break;
        }
        let dinv = one / di;
        let ut_s = ut.scale(dinv);
        let ub_s = ub.scale(dinv);
        let a = a.sub_outer(ut, ut_s);
        let b = m_sub_outer(&b, ut, ub_s);
        let c = c.sub_outer(ub, ub_s);
        // p^a = p^A + I^a·c + U·u/D
        let (ca, cl) = (V3::load_scratch(s, &ws.c, 6 * i), V3::load_scratch(s, &ws.c, 6 * i + 3));
        let pn = ut_s.scale_add(ui, pa_n + a.mul(ca) + b.mul(cl));
        let pf = ub_s.scale_add(ui, pa_f + m_t(&b).mul(ca) + c.mul(cl));
        // to the parent's axes: R·X·Rᵀ with R = Rx(ᾱ)·Rz(θ), as plane rotations
        let st = step(s, ws, i, g);
        let (a, b, c, pn, pf) = (
            st.sym_rot_x(&a.rot_z(st.ct, st.st)),
            st.conj_x(&st.conj_z(&b)),
            st.sym_rot_x(&c.rot_z(st.ct, st.st)),
            st.rot::<true>(pn),
            st.rot::<true>(pf),
        );
        // then move the origin from r to the parent's origin
        let pos = st.r;
        let bpx = m_mul_skew(&b, pos);
        let cpx = m_mul_skew(&c.to_m3(), pos);
        let a_par = a.shifted(&bpx, &cpx, pos);
        let b_par = m_sub(&b, &m_t(&cpx));
        let pn_par = pn + pos.cross(pf);
        from_child = Some(ToParent { a: a_par, b: b_par, c, pn: pn_par, pf });
    }

    // Pass 3, base to tip: accelerations, the base at −g.
    let mut a_ang = z3;
    let mut a_lin = V3::splat(s, gravity);
    for i in 0..n {
        let j = ws.joints[i];
        let st = step(s, ws, i, g);
        let mut w = to_child(&st, a_ang) + V3::load_scratch(s, &ws.c, 6 * i);
        let mut l = to_child(&st, a_lin + cross_unfused(a_ang, st.r)) + V3::load_scratch(s, &ws.c, 6 * i + 3);
        let (ut, ub) = (V3::load_scratch(s, &ws.u6, 6 * i), V3::load_scratch(s, &ws.u6, 6 * i + 3));
        let num = V::load_scratch(s, &ws.u, i) - dot_unfused(ut, w) - dot_unfused(ub, l);
        let qdd_i = num / V::load(s, &ws.dd, i, g);
        if j.revolute {
            w = V3::new(w.x, w.y, w.z + qdd_i);
        } else {
            l = V3::new(l.x, l.y, l.z + qdd_i);
        }
        qdd_i.store(&mut ws.qdd, i, g);
        a_ang = w;
        a_lin = l;
    }
}

/// `b + [h]×` (the diagonal of `[h]×` left out: zero).
#[inline(always)]
fn add_skew<S: Simd>(b: &M3<S>, h: V3<S>) -> M3<S> {
    M3 {
        x: V3::new(b.x.x, b.x.y + h.z, b.x.z - h.y),
        y: V3::new(b.y.x - h.z, b.y.y, b.y.z + h.x),
        z: V3::new(b.z.x + h.y, b.z.y - h.x, b.z.z),
    }
}

/// glam's `DVec3::dot` not fused, in the scalar kernel's rounding (see [`to_child`]).
#[inline(always)]
fn dot_unfused<S: Simd>(a: V3<S>, b: V3<S>) -> V<S> {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// glam's `DVec3::cross` not fused, in the scalar kernel's rounding (see [`to_child`]).
#[inline(always)]
fn cross_unfused<S: Simd>(a: V3<S>, b: V3<S>) -> V3<S> {
    V3::new(a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y)
}

/// glam's `DMat3 * DVec3` not fused: `x·v.x + y·v.y + z·v.z` (see [`to_child`]).
#[inline(always)]
fn mat_vec_unfused<S: Simd>(m: &M3<S>, v: V3<S>) -> V3<S> {
    m.x.scale(v.x) + m.y.scale(v.y) + m.z.scale(v.z)
}
