//! Recursive Newton–Euler inverse dynamics in local DH link frames (Siciliano, Sciavicco,
//! Villani, Oriolo, *Robotics: Modelling, Planning and Control*, 2009, §7.5, with the
//! rotors of §7.5 and the ROTORS paragraph of the reference data).

use dh_model::{Convention, Robot};
use linalg::{DMat3, DVec3, K, KV3, M3, Real, Twist, V3, dot};

use crate::spatial::{Body, link_bodies, rotor_axis, rotor_coupled};
use crate::{DhVariables, DynamicsError, DynamicsWorkspace, Motors, RneaOptions};

/// An external wrench at the end effector: what the end effector exerts **on the
/// environment** (Siciliano's f_{n+1}, μ_{n+1}), in the world frame, the moment about the
/// tool-frame origin. It adds `Jᵀ·[force; moment]` to the joint torques, J the geometric
/// Jacobian of the tool-frame origin in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EndEffectorWrench {
    /// Force (N), world frame.
    pub force: DVec3,
    /// Moment (N·m) about the tool-frame origin, world frame.
    pub moment: DVec3,
}

/// Inverse dynamics τ = M(q)·q̈ + C(q,q̇)·q̇ + g(q) + τ_f(q̇) by the recursive Newton–Euler
/// algorithm (Siciliano et al. 2009, §7.5): a forward pass base → tip of link angular
/// velocities, angular accelerations and origin accelerations with ω₀ = ω̇₀ = 0 and
/// p̈₀ = −g (the robot's gravity, world frame, when `opts.gravity`), then a backward pass
/// tip → base of the forces and moments across the joints with zero end-effector wrench.
///
/// All quantities live in the local link frames; sin/cos of θ are taken once per joint.
/// Rotors (`opts.motors = Motors::Model`): the reflected inertia adds G²·Jm·q̈_i; rotor masses
/// are point masses on the carrying link i−1; in the full rotor model rotor i spins at
/// `s_i = z_mi·ω_{i−1} + G_i·q̇_i` and adds `Jm_i·(ṡ_i·z_mi + s_i·ω_{i−1} × z_mi)` to the
/// moment balance of link i−1 and `G_i·Jm_i·ṡ_i` to τ_i. Friction (`opts.friction`): the
/// joints' link-side law `(G²·B + B_link)·q̇ + Tc(q̇)`, added to τ.
///
/// `q` (rad or m), `qd` (rad/s or m/s), `qdd` (rad/s² or m/s²): length `robot.dof()`. The
/// result (N·m or N, length n) lands in the workspace ([`DynamicsWorkspace::tau`]); the
/// joint reactions of the backward pass are in [`DynamicsWorkspace::joint_forces`] and
/// [`DynamicsWorkspace::joint_moments`].
///
/// # Errors
/// [`DynamicsError::Input`] if a vector has the wrong length or a NaN/∞, or if `ws` was built
/// for another robot size.
pub fn rnea<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd), ("qdd", qdd)])?;
    Ok(rnea_unchecked(robot, ws, q, qd, qdd, opts))
}

/// [`rnea`] without the input checks, for hot loops whose inputs are known to be valid.
/// Wrong lengths panic (index out of bounds); NaN propagates.
pub fn rnea_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    ws.update_dh(q);
    pass(robot, ws, qd, qdd, opts, None);
    &ws.tau
}

/// [`rnea`] with an external wrench at the end effector ([`EndEffectorWrench`]):
/// `τ = rnea(q, q̇, q̈) + Jᵀ·[force; moment]`.
///
/// # Errors
/// As [`rnea`]; [`DynamicsError::Input`] (`what = "wrench"`, index 0–5 in the order force,
/// moment) if the wrench has a NaN/∞.
pub fn rnea_with_wrench<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
    wrench: &EndEffectorWrench,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd), ("qdd", qdd)])?;
    let (fw, mw) = (wrench.force, wrench.moment);
    linalg::check_finite("wrench", &[fw.x, fw.y, fw.z, mw.x, mw.y, mw.z])?;
    ws.update_steps(q);
    // orientation of frame {n} in the world (composed from the workspace's DH steps) and the
    // tool origin in {n}
    let (rot, _) = frame_pose(robot, ws, ws.n);
    let rt = rot.transpose();
    let f = rt * wrench.force;
    let n = rt * wrench.moment + robot.tool().translation.cross(f);
    pass(robot, ws, qd, qdd, opts, Some((f, n)));
    Ok(&ws.tau)
}

/// Bias torques τ′ = C(q,q̇)·q̇ + g(q) (+ friction, per `opts`): [`rnea`] with q̈ = 0.
///
/// # Errors
/// As [`rnea`].
pub fn bias_torques<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd)])?;
    Ok(bias_torques_unchecked(robot, ws, q, qd, opts))
}

/// [`bias_torques`] without the input checks.
pub fn bias_torques_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    ws.update_dh(q);
    let zeros = std::mem::take(&mut ws.zeros);
    pass(robot, ws, qd, &zeros, opts, None);
    ws.zeros = zeros;
    &ws.tau
}

/// Gravity torques g(q) = τ(q, 0, 0) without friction (N·m or N, length n): what holds the
/// arm static, from the link masses and (`motors = Motors::Model`) the rotor masses.
///
/// # Errors
/// As [`rnea`].
pub fn gravity_torques<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, [("q", q)])?;
    ws.update_dh(q);
    let zeros = std::mem::take(&mut ws.zeros);
    pass(robot, ws, &zeros, &zeros, RneaOptions { gravity: true, friction: false, motors }, None);
    ws.zeros = zeros;
    Ok(&ws.tau)
}

/// Coriolis and centrifugal torques C(q,q̇)·q̇ = τ(q, q̇, 0) without gravity and friction
/// (length n); with `Motors::Model` the rotor masses and, in the full rotor model, the rotor
/// gyroscopic terms are included.
///
/// # Errors
/// As [`rnea`].
pub fn coriolis_torques<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    motors: Motors,
) -> Result<&'w [f64], DynamicsError> {
    bias_torques(robot, ws, q, qd, RneaOptions { gravity: false, friction: false, motors })
}

/// Frame {k} in the world frame (rotation, origin) from the DH steps already in `ws.steps`,
/// base transform included (k = 0: the base).
fn frame_pose(robot: &Robot, ws: &DynamicsWorkspace, k: usize) -> (DMat3, DVec3) {
    let base = robot.base();
    let start = (M3::from_dmat3(&base.matrix3), V3::from_dvec3(base.translation));
    let steps = &ws.steps[..k];
    let (rot, org) = if ws.modified {
        steps.iter().fold(start, |(rot, org), s| s.pose::<true>((), &rot, org))
    } else {
        steps.iter().fold(start, |(rot, org), s| s.pose::<false>((), &rot, org))
    };
    (rot.to_dmat3(), org.to_dvec3())
}

/// The recursion at the sines and cosines already in the workspace
/// (`DynamicsWorkspace::update_dh`); result in `ws.tau`, the joint reactions in
/// `ws.joint_force`, `ws.joint_moment`.
pub(crate) fn pass(
    robot: &Robot,
    ws: &mut DynamicsWorkspace,
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
    ext: Option<(DVec3, DVec3)>,
) {
    let n = ws.n;
    let DynamicsWorkspace { rnea, sin_theta, cos_theta, d, links, tau, joint_force, joint_moment, .. } = ws;
    let (qd, qdd) = (&qd[..n], &qdd[..n]);
    joint_local_torques(rnea, opts, qd, qdd, 1, 1, tau);
    let inp = RneaInputs { dh: DhVariables { sin: sin_theta, cos: cos_theta, d, stride: 1 }, qd, qdd };
    let mut sink = Reactions { force: joint_force, moment: joint_moment };
    if rnea.modified {
        rnea_kernel::<f64, true, _>((), robot, rnea, opts.motors, opts.gravity, &inp, 0, ext, links, tau, &mut sink);
    } else {
        rnea_kernel::<f64, false, _>((), robot, rnea, opts.motors, opts.gravity, &inp, 0, ext, links, tau, &mut sink);
    }
}

/// The scalar workspace's joint reactions.
struct Reactions<'a> {
    force: &'a mut [DVec3],
    moment: &'a mut [DVec3],
}

impl RneaSink<f64> for Reactions<'_> {
    #[inline(always)]
    fn joint_reaction(&mut self, i: usize, force: V3<f64>, moment: V3<f64>) {
        self.force[i] = force.to_dvec3();
        self.moment[i] = moment.to_dvec3();
    }
}

/// Rotor i + 1 of Siciliano's full rotor model on link i: its axis in frame {i} and G·Jm.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spin {
    axis: DVec3,
    gj: f64,
}

/// A joint's DH constants as the recursion applies them: the twist with its structural
/// zeros ([`Twist`]), sin α and cos α (exact where the twist is special), a, and for a
/// revolute joint the constant origin offset r of its frame (modified: (a, −d·sin α,
/// d·cos α), standard: (a, d·sin α, d·cos α)).
#[derive(Debug, Clone, Copy, PartialEq)]
struct JointConsts {
    revolute: bool,
    twist: Twist,
    sa: f64,
    ca: f64,
    a: f64,
    r: DVec3,
    /// Reflected rotor inertia G²·Jm, link-side viscous coefficient, Coulomb levels.
    reflected: f64,
    viscous: f64,
    coulomb: [f64; 2],
}

/// What the recursive Newton–Euler algorithm needs of a robot, derived once (the derived
/// model data beside [`Robot`]): each joint's constants, the link bodies without and with
/// their rotors, and the spin terms of coupled full-model rotors.
#[derive(Debug, Clone, PartialEq)]
pub struct RneaModel {
    modified: bool,
    joints: Vec<JointConsts>,
    rigid: Vec<Body>,
    with_rotors: Vec<Body>,
    /// `spins[i]`: the spin of rotor i + 1 on link i.
    spins: Vec<Option<Spin>>,
}

impl RneaModel {
    /// The derived data of `robot`.
    #[must_use]
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        let modified = robot.convention() == Convention::Modified;
        let joints = robot
            .joints()
            .iter()
            .map(|j| {
                let (twist, sa, ca) = Twist::classify(j.sin_alpha(), j.cos_alpha());
                let d = j.d();
                let r = if modified { DVec3::new(j.a(), -(d * sa), d * ca) } else { DVec3::new(j.a(), d * sa, d * ca) };
                JointConsts {
                    revolute: j.is_revolute(),
                    twist,
                    sa,
                    ca,
                    a: j.a(),
                    r,
                    reflected: j.reflected_inertia(),
                    viscous: j.viscous_link_side(),
                    coulomb: j.coulomb_link_side(),
                }
            })
            .collect();
        let spins = (0..n)
            .map(|i| {
                let next = i + 1;
                (next < n && rotor_coupled(robot, next)).then(|| {
                    let d = robot.joints()[next].drive();
                    Spin { axis: rotor_axis(robot, next), gj: d.gear_ratio * d.motor_inertia }
                })
            })
            .collect();
        Self { modified, joints, rigid: link_bodies(robot, false), with_rotors: link_bodies(robot, true), spins }
    }

    /// Joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The link bodies, rigid or with their rotors.
    pub(crate) fn bodies(&self, motors: Motors) -> &[Body] {
        if motors == Motors::Model { &self.with_rotors } else { &self.rigid }
    }
}

/// The joint-local torques of `opts` (reflected rotor inertia G²·Jm·q̈, link-side friction
/// `(G²·B + B_link)·q̇ + Tc(q̇)`) into `tau`, before the recursion adds the rest: joint i's
/// `pad` states at `tau[i·stride ..]`, q̇ and q̈ in the same layout.
#[inline(always)]
pub fn joint_local_torques(
    model: &RneaModel,
    opts: RneaOptions,
    qd: &[f64],
    qdd: &[f64],
    stride: usize,
    pad: usize,
    tau: &mut [f64],
) {
    let rotors = opts.motors == Motors::Model;
    for (i, j) in model.joints.iter().enumerate() {
        let col = i * stride..i * stride + pad;
        let t = &mut tau[col.clone()];
        match (rotors, opts.friction) {
            (false, false) => t.fill(0.0),
            (true, false) => t.iter_mut().zip(&qdd[col]).for_each(|(t, a)| *t = j.reflected * a),
            (m, true) => {
                for ((t, &v), &a) in t.iter_mut().zip(&qd[col.clone()]).zip(&qdd[col]) {
                    let rr = if m { j.reflected * a } else { 0.0 };
                    *t = rr + crate::friction::link_side_friction(j.viscous, j.coulomb, v);
                }
            }
        }
    }
}

/// What [`rnea_kernel`] reports of its backward pass.
pub trait RneaSink<T: Real> {
    /// The force and moment link i − 1 exerts on link i through joint i, in joint i's frame
    /// (see [`DynamicsWorkspace`]'s frames).
    fn joint_reaction(&mut self, i: usize, force: V3<T>, moment: V3<T>);
}

/// No joint reactions wanted.
impl<T: Real> RneaSink<T> for () {
    #[inline(always)]
    fn joint_reaction(&mut self, _: usize, _: V3<T>, _: V3<T>) {}
}

/// `R_iᵀ·v`, `Rx(α)` by its twist.
#[inline(always)]
fn rot_t<T: Real, const MODIFIED: bool>(tw: Twist, st: T, ct: T, sa: T, ca: T, v: V3<T>) -> V3<T> {
    if MODIFIED {
        let (y, z) = tw.rx_t(sa, ca, v.y, v.z);
        V3::new(ct.mul_add(v.x, st * y), ct.mul_sub(y, st * v.x), z)
    } else {
        let (x, y) = (ct.mul_add(v.x, st * v.y), ct.mul_sub(v.y, st * v.x));
        let (y, z) = tw.rx_t(sa, ca, y, v.z);
        V3::new(x, y, z)
    }
}

/// `R_i·v`, `Rx(α)` by its twist.
#[inline(always)]
fn rot<T: Real, const MODIFIED: bool>(tw: Twist, st: T, ct: T, sa: T, ca: T, v: V3<T>) -> V3<T> {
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
fn offset<T: Real, const MODIFIED: bool>(s: T::Simd, jc: &JointConsts, d: T) -> KV3<T> {
    if jc.revolute {
        return KV3 { x: K::splat(s, jc.r.x), y: K::splat(s, jc.r.y), z: K::splat(s, jc.r.z) };
    }
    let (sa, ca) = (T::splat(s, jc.sa), T::splat(s, jc.ca));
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

/// The inputs of one [`rnea_kernel`] call: the DH variables and q̇_i, q̈_i in their layout.
#[derive(Debug, Clone, Copy)]
pub struct RneaInputs<'a> {
    /// sin θ_i, cos θ_i, d_i.
    pub dh: DhVariables<'a>,
    /// q̇_i.
    pub qd: &'a [f64],
    /// q̈_i.
    pub qdd: &'a [f64],
}

/// The recursion of [`rnea`] for one group of [`Real::LANES`] states `g`: the forward pass
/// base → tip, then the backward pass tip → base, adding to `tau` (which holds the
/// joint-local torques of [`joint_local_torques`], same layout as the inputs). `links`:
/// scratch of 6n values per lane; `gravity`: whether the base accelerates at −g; `ext`: the
/// wrench the end effector exerts, in frame {n}, the moment about its origin.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn rnea_kernel<T: Real, const MODIFIED: bool, O: RneaSink<T>>(
    s: T::Simd,
    robot: &Robot,
    model: &RneaModel,
    motors: Motors,
    gravity: bool,
    inp: &RneaInputs<'_>,
    g: usize,
    ext: Option<(DVec3, DVec3)>,
    links: &mut [f64],
    tau: &mut [f64],
    sink: &mut O,
) {
    let n = model.joints.len();
    let rotors = motors == Motors::Model;
    let bodies = model.bodies(motors);
    let zero = T::splat(s, 0.0);
    let two = T::splat(s, 2.0);
    let z3 = V3::new(zero, zero, zero);
    let mut w = z3;
    let mut dw = z3;
    let mut acc = if gravity { V3::splat(s, -(robot.base().matrix3.transpose() * robot.gravity())) } else { z3 };
    for i in 0..n {
        let k = inp.dh.index::<T>(i, g);
        let (jc, b) = (&model.joints[i], &bodies[i]);
        let (st, ct, d) = inp.dh.load::<T>(s, i, g);
        let (tw, sa, ca) = (jc.twist, T::splat(s, jc.sa), T::splat(s, jc.ca));
        let r = offset::<T, MODIFIED>(s, jc, d);
        let (v, a) = (T::load(s, inp.qd, k), T::load(s, inp.qdd, k));
        if MODIFIED {
            let ap = acc + r.rcross(dw, zero) + w.cross(r.rcross(w, zero));
            let wr = rot_t::<T, true>(tw, st, ct, sa, ca, w);
            dw = rot_t::<T, true>(tw, st, ct, sa, ca, dw);
            acc = rot_t::<T, true>(tw, st, ct, sa, ca, ap);
            if jc.revolute {
                w = V3::new(wr.x, wr.y, wr.z + v);
                dw = V3::new(wr.y.mul_add(v, dw.x), dw.y - wr.x * v, dw.z + a);
            } else {
                w = wr;
                let v2 = two * v;
                acc = V3::new(w.y.mul_add(v2, acc.x), acc.y - w.x * v2, acc.z + a);
            }
        } else if jc.revolute {
            let wp = V3::new(w.x, w.y, w.z + v);
            let dwp = V3::new(w.y.mul_add(v, dw.x), dw.y - w.x * v, dw.z + a);
            w = rot_t::<T, false>(tw, st, ct, sa, ca, wp);
            dw = rot_t::<T, false>(tw, st, ct, sa, ca, dwp);
            acc = rot_t::<T, false>(tw, st, ct, sa, ca, acc) + r.rcross(dw, zero) + w.cross(r.rcross(w, zero));
        } else {
            w = rot_t::<T, false>(tw, st, ct, sa, ca, w);
            dw = rot_t::<T, false>(tw, st, ct, sa, ca, dw);
            let zi = V3::new(zero, sa, ca);
            acc = rot_t::<T, false>(tw, st, ct, sa, ca, V3::new(acc.x, acc.y, acc.z + a))
                + r.rcross(dw, zero)
                + w.cross(r.rcross(w, zero))
                + w.cross(zi).scale(two * v);
        }
        // Newton–Euler of body i about the origin of {i}
        let (m, h, i_o) = (T::splat(s, b.m), V3::splat(s, b.h), M3::splat(s, &b.i_o));
        let wh = w.cross(h);
        let mut nm = i_o.mul(dw) + w.cross(i_o.mul(w)) + h.cross(acc);
        let f = acc.scale_add(m, dw.cross(h)) + w.cross(wh);
        if rotors && let Some(sp) = model.spins[i] {
            // rotor i+1 on link i: spin terms beyond its rigid inertia Jm·z·zᵀ (in body i)
            let (z, gj) = (V3::splat(s, sp.axis), T::splat(s, sp.gj));
            let kn = inp.dh.index::<T>(i + 1, g);
            let (vn, an) = (T::load(s, inp.qd, kn), T::load(s, inp.qdd, kn));
            nm += (z.scale(an) + w.cross(z).scale(vn)).scale(gj);
            (T::load(s, tau, kn) + gj * dot(z, dw)).store(tau, kn);
        }
        f.store_packed(links, 6 * i);
        nm.store_packed(links, 6 * i + 3);
    }
    // backward pass: the wrench of subtree i across joint i
    let (mut fc, mut nc) = match ext {
        Some((f, m)) => (V3::splat(s, f), V3::splat(s, m)),
        None => (z3, z3),
    };
    for i in (0..n).rev() {
        let k = inp.dh.index::<T>(i, g);
        let jc = &model.joints[i];
        let (st, ct, d) = inp.dh.load::<T>(s, i, g);
        let (tw, sa, ca) = (jc.twist, T::splat(s, jc.sa), T::splat(s, jc.ca));
        let r = offset::<T, MODIFIED>(s, jc, d);
        let f = V3::load_packed(s, links, 6 * i) + fc;
        let m = V3::load_packed(s, links, 6 * i + 3) + nc;
        let mut t = T::load(s, tau, k);
        if MODIFIED {
            t += if jc.revolute { m.z } else { f.z };
            sink.joint_reaction(i, f, m);
            let fr = rot::<T, true>(tw, st, ct, sa, ca, f);
            (fc, nc) = (fr, rot::<T, true>(tw, st, ct, sa, ca, m) + r.cross(fr, zero));
        } else {
            let mr = m + r.cross(f, zero);
            (fc, nc) = (rot::<T, false>(tw, st, ct, sa, ca, f), rot::<T, false>(tw, st, ct, sa, ca, mr));
            t += if jc.revolute { nc.z } else { fc.z };
            sink.joint_reaction(i, fc, nc);
        }
        t.store(tau, k);
    }
}
