//! The articulated-body algorithm (ABA): forward dynamics in O(n) (Featherstone, *Rigid Body
//! Dynamics Algorithms*, 2008, §7.3, Table 7.1), specialised to DH chains.
//!
//! # Frames
//! Every body i (0-based) is described in a *joint frame* B_i whose z axis is joint i's axis and
//! whose origin lies on it, so that the motion subspace is the constant `S = [e_z; 0]`
//! (revolute) or `[0; e_z]` (prismatic) and `U = I·S`, `D = Sᵀ·I·S` are a column and an entry
//! of the articulated inertia. The parent-to-child transform is always of the modified-DH form
//! `Tx(ā_i)·Rx(ᾱ_i)·Rz(θ_i)·Tz(d_i)`, held as a `Step` of the shared spatial layer:
//! * modified DH (Craig): B_i = {i}, ā_i = a_{i−1}, ᾱ_i = α_{i−1} as stored on joint i, and
//!   the step is the workspace's DH step;
//! * standard DH: B_i = {i−1}·Rz(θ_i)·Tz(d_i), so ā_i, ᾱ_i are the a, α of joint i−1 (0 for the
//!   first joint) and link i's inertia is moved once from {i} = B_i·Tx(a_i)·Rx(α_i) into B_i.
//!
//! θ_i's sine and cosine are those of `DynamicsWorkspace::update_dh`, shared with RNEA and
//! CRBA. The three passes are written once over the number type ([`Real`]): `f64` for one
//! state ([`aba`]), a SIMD pack of states for many ([`aba_kernel`], which the `batch` crate
//! calls).
//!
//! Spatial vectors are Featherstone's, in body coordinates at the body origin: motion
//! `(ω, v_O)`, force `(n_O, f)`; a spatial inertia is held as three 3 × 3 blocks
//! `[[A, B], [Bᵀ, C]]` (rigid body: `A = Ī_O`, `B = (m·c)×`, `C = m·1`).
//!
//! # Model features
//! Rigid links; with [`Motors::Model`] the reflected rotor inertia G²·Jm on the diagonal
//! (Pinocchio's *armature*) and every rotor mass as a point mass on link i−1 at the rotor's
//! centre (ROTORS paragraph of the reference data; the first rotor sits on the fixed base).
//! Siciliano's full rotor model couples a rotor's spin with the rotation of link i−1, which a
//! tree recursion over the links cannot express: [`aba`] returns
//! [`DynamicsError::Unsupported`] for it instead of ignoring it ([`aba_supports`]).

use dh_model::{Convention, Robot, RotorModel};
use linalg::{DMat3, DVec3, M3, Real, Twist, V3, m_mul_skew, m_sub, m_sub_outer, m_t, skew, soa_index};

use crate::spatial::generic::{Consts, JointTwist, Step, Sym, SymBody};
use crate::spatial::{Body, link_bodies};
use crate::{DynamicsError, DynamicsWorkspace, Motors, RneaOptions};

/// What the articulated-body algorithm needs of one joint and its link, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AbaJoint {
    revolute: bool,
    /// ā_i and ᾱ_i of the constant part Tx(ā)·Rx(ᾱ) of the step into B_i (its sine and
    /// cosine as computed: see `to_child`).
    a: f64,
    twist: JointTwist,
    /// Rigid link in B_i, about B_i's origin.
    rigid: Body,
    /// The same with the rotor mass of the next joint (carried by this link).
    with_rotor: Body,
    /// The armature G²·Jm added to D_i for [`Motors::Model`].
    reflected: f64,
    /// Link-side viscous coefficient and Coulomb levels.
    viscous: f64,
    coulomb: [f64; 2],
}

/// Link i's body (frame {i}, about its origin) moved into B_i = {i}·(Tx(a_i)·Rx(α_i))⁻¹ of
/// standard DH: joint i's standard DH step at θ = 0, d = 0.
fn standard_body_in_joint_frame(b: &Body, a: f64, sa: f64, ca: f64) -> Body {
    let step = Step::<f64>::new((), 0.0, 1.0, &JointTwist::of(sa, ca), V3::new(a, 0.0, 0.0));
    let moved = SymBody::sum((), b, &SymBody::zero(())).moved_to_parent::<false>(&Consts::new(()), &step);
    let Sym { xx, yy, zz, xy, xz, yz } = moved.i;
    let i_o = DMat3::from_cols(DVec3::new(xx, xy, xz), DVec3::new(xy, yy, yz), DVec3::new(xz, yz, zz));
    Body { m: moved.m, h: moved.h.to_dvec3(), i_o }
}

/// What the articulated-body algorithm needs of a robot, derived once (the derived model
/// data beside [`Robot`]): each joint's step constants into its joint frame B_i and its link
/// body there, without and with the rotor mass it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct AbaModel {
    modified: bool,
    joints: Vec<AbaJoint>,
}

impl AbaModel {
    /// The derived data of `robot`.
    #[must_use]
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        let joints = robot.joints();
        let modified = robot.convention() == Convention::Modified;
        let rigid = link_bodies(robot, false);
        // ā_i, sin ᾱ_i, cos ᾱ_i of the step into B_i
        let pre = |i: usize| match (modified, i) {
            (true, _) => (joints[i].a(), joints[i].sin_alpha(), joints[i].cos_alpha()),
            (false, 0) => (0.0, 0.0, 1.0),
            (false, _) => (joints[i - 1].a(), joints[i - 1].sin_alpha(), joints[i - 1].cos_alpha()),
        };
        let joints = (0..n)
            .map(|i| {
                let (a, sa, ca) = pre(i);
                let j = &joints[i];
                let rigid = if modified {
                    rigid[i]
                } else {
                    standard_body_in_joint_frame(&rigid[i], j.a(), j.sin_alpha(), j.cos_alpha())
                };
                // rotor i+1's mass sits on this link at (ā_{i+1}, 0, 0) of B_i
                let with_rotor = if i + 1 < n {
                    rigid.add(&Body::point(joints[i + 1].drive().motor_mass, DVec3::new(pre(i + 1).0, 0.0, 0.0)))
                } else {
                    rigid
                };
                AbaJoint {
                    revolute: j.is_revolute(),
                    a,
                    twist: JointTwist::of(sa, ca),
                    rigid,
                    with_rotor,
                    reflected: j.reflected_inertia(),
                    viscous: j.viscous_link_side(),
                    coulomb: j.coulomb_link_side(),
                }
            })
            .collect();
        Self { modified, joints }
    }

    /// Joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}

/// τ minus the joints' link-side friction at q̇, in place (joint i's `pad` states at
/// `i·stride ..`, q̇ in the same layout): what the articulated-body algorithm accelerates
/// with.
#[inline(always)]
pub fn subtract_friction(model: &AbaModel, qd: &[f64], stride: usize, pad: usize, tau: &mut [f64]) {
    for (i, j) in model.joints.iter().enumerate() {
        let col = i * stride..i * stride + pad;
        for (t, &v) in tau[col.clone()].iter_mut().zip(&qd[col]) {
            *t -= crate::friction::link_side_friction(j.viscous, j.coulomb, v);
        }
    }
}

/// The buffers of one [`aba_kernel`] call. `sin`, `cos`, `d`, `qd`, `tau` (less friction:
/// [`subtract_friction`]) and the results `dd` (D_i), `qdd`: joint i at
/// `i·stride + g·LANES`; the others scratch of one lane group, quantity k at `k·LANES`: `c`
/// and `p` 6n (velocity-product accelerations, rigid bias forces), `u6` 6n (U_i = I^A_i·S_i),
/// `u` n.
#[derive(Debug)]
pub struct AbaData<'a> {
    // the DH variables as fields of their own, not a `DhVariables`: the lane kernel
    // compiles to slower code with them nested (see the commit that made this choice)
    /// sin θ_i.
    pub sin: &'a [f64],
    /// cos θ_i.
    pub cos: &'a [f64],
    /// d_i.
    pub d: &'a [f64],
    /// q̇_i.
    pub qd: &'a [f64],
    /// τ_i less friction.
    pub tau: &'a [f64],
    /// States per quantity.
    pub stride: usize,
    /// Scratch.
    pub c: &'a mut [f64],
    /// Scratch.
    pub p: &'a mut [f64],
    /// Scratch.
    pub u6: &'a mut [f64],
    /// Scratch.
    pub u: &'a mut [f64],
    /// The articulated inertias D_i (armature included).
    pub dd: &'a mut [f64],
    /// The result q̈.
    pub qdd: &'a mut [f64],
}

/// The articulated-body algorithm's part of the [`DynamicsWorkspace`]: its derived model data
/// and every buffer of the three passes, sized once.
#[derive(Debug, Clone)]
pub(crate) struct AbaBuffers {
    model: AbaModel,
    tau: Vec<f64>,
    c: Vec<f64>,
    p: Vec<f64>,
    u6: Vec<f64>,
    u: Vec<f64>,
    /// D_i = S_iᵀ·I^A_i·S_i (+ armature).
    d: Vec<f64>,
    /// Joint accelerations, length n (rad/s² or m/s²).
    pub(crate) qdd: Vec<f64>,
}

impl AbaBuffers {
    /// The derived data and buffers of `robot`.
    pub(crate) fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * n];
        Self { model: AbaModel::new(robot), tau: z(1), c: z(6), p: z(6), u6: z(6), u: z(1), d: z(1), qdd: z(1) }
    }
}

impl DynamicsWorkspace {
    /// The check [`aba`] makes after its recursion, for callers of [`aba_unchecked`] whose
    /// inputs are known to be valid but whose model may be degenerate (a simulator that checks
    /// its state once per run).
    ///
    /// # Errors
    /// [`DynamicsError::Singular`] naming the joint whose articulated inertia D_i (armature
    /// included) of the last ABA call is not positive or not finite; the one nearest the tip,
    /// where the tip-to-base recursion met it first (the joints below inherit its NaN).
    pub fn check_articulated_inertias(&self) -> Result<(), DynamicsError> {
        let d = &self.aba.d;
        match d.iter().rposition(|d| !d.is_finite() || *d <= 0.0) {
            Some(joint) => Err(DynamicsError::Singular { joint, pivot: d[joint] }),
            None => Ok(()),
        }
    }
}

/// Whether [`aba`] supports this robot with these options: everything except Siciliano's full
/// rotor model with a rotor inertia on a moving link (joint 2 onwards).
#[must_use]
pub fn aba_supports(robot: &Robot, opts: RneaOptions) -> bool {
    opts.motors == Motors::None
        || robot.rotor_model() != RotorModel::Full
        || robot.joints().iter().skip(1).all(|j| j.drive().motor_inertia == 0.0)
}

/// Forward dynamics by the articulated-body algorithm: the joint accelerations q̈ that solve
/// `τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) + friction(q̇)` (Featherstone 2008, Table 7.1), in O(n).
///
/// `q`, `qd`, `tau`: joint coordinates (rad or m), velocities (rad/s or m/s) and link-side joint
/// torques/forces (N·m or N), each of length `robot.dof()`. `opts` selects gravity, friction
/// (subtracted from τ, evaluated at `qd`) and the rotor model ([`Motors::Model`]: reflected
/// inertia and rotor masses, see the module doc). The result, q̈ of length n, lands in
/// [`DynamicsWorkspace::qdd`] and is returned as a borrow of it.
///
/// # Errors
/// [`DynamicsError::Input`] for a vector of the wrong length or with NaN/∞ or a workspace
/// built for another robot size, [`DynamicsError::Unsupported`] for the full rotor model (see
/// [`aba_supports`]), [`DynamicsError::Singular`] when a joint has no inertia at all (D_i ≤ 0,
/// e.g. a massless tip link without rotor inertia).
pub fn aba<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd), ("tau", tau)])?;
    if !aba_supports(robot, opts) {
        return Err(DynamicsError::Unsupported { algorithm: "aba", feature: "the full rotor model (rotor coupling)" });
    }
    aba_unchecked(robot, ws, q, qd, tau, opts);
    ws.check_articulated_inertias()?;
    Ok(&ws.aba.qdd)
}

/// [`aba`] without the input checks (lengths, finiteness, workspace size, rotor model,
/// D_i > 0), for hot loops whose inputs are known to be valid: wrong lengths panic, NaN
/// propagates, a joint without inertia gives ∞/NaN, the full rotor model is treated as the
/// reflected one. `ws` must have been built from `robot`.
pub fn aba_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    debug_assert_eq!(ws.n, robot.dof(), "workspace built for another robot");
    ws.update_dh(q);
    let n = ws.n;
    let DynamicsWorkspace { sin_theta, cos_theta, d, aba, .. } = ws;
    let AbaBuffers { model, tau: tau_f, c, p, u6, u, d: dd, qdd } = aba;
    tau_f.copy_from_slice(&tau[..n]);
    if opts.friction {
        subtract_friction(model, &qd[..n], 1, 1, tau_f);
    }
    let mut data = AbaData { sin: sin_theta, cos: cos_theta, d, qd, tau: tau_f, stride: 1, c, p, u6, u, dd, qdd };
    let gravity = if opts.gravity { -(robot.base().matrix3.transpose() * robot.gravity()) } else { DVec3::ZERO };
    if model.modified {
        aba_kernel::<f64, true>((), model, opts.motors, &mut data, 0, gravity);
    } else {
        aba_kernel::<f64, false>((), model, opts.motors, &mut data, 0, gravity);
    }
    &ws.aba.qdd
}

/// Joint i's step into B_i in lane group g: `Tx(ā)·Rx(ᾱ)·Rz(θ)·Tz(d)`, origin
/// `r = (ā, −sin ᾱ·d, cos ᾱ·d)`.
#[inline(always)]
fn step<T: Real>(s: T::Simd, model: &AbaModel, data: &AbaData<'_>, i: usize, g: usize) -> Step<T> {
    let j = &model.joints[i];
    let k = soa_index::<T>(i, g, data.stride);
    let (st, ct, d) = (T::load(s, data.sin, k), T::load(s, data.cos, k), T::load(s, data.d, k));
    let r = V3::new(T::splat(s, j.a), T::splat(s, -j.twist.sa) * d, T::splat(s, j.twist.ca) * d);
    Step::new(s, st, ct, &j.twist, r)
}

/// Parent coordinates → B_i: `Rz(−θ)·Rx(−ᾱ)·x`, `Rx` skipped where ᾱ = 0. Neither fused nor
/// with ±π/2 taken as exact ([`Twist`]), in the scalar kernel's rounding (as
/// [`dot_unfused`]): passes 1 and 3 carry the base's acceleration (gravity) to the tip, and a
/// rounding difference there reaches q̈ of a light end link multiplied by 1/D (stanford's
/// rigid model, 2000 random states: 3·10⁻¹⁴ relative with these fused, 2.3·10⁻¹⁴ with ±π/2
/// exact, against 10⁻¹⁴ allowed; pass 2 fused and with ±π/2 exact leaves it as it was).
#[inline(always)]
fn to_child<T: Real>(st: &Step<T>, v: V3<T>) -> V3<T> {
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
struct ToParent<T: Real> {
    a: Sym<T>,
    b: M3<T>,
    c: Sym<T>,
    pn: V3<T>,
    pf: V3<T>,
}

/// q̈ of lane group `g` by the three passes of the articulated-body algorithm: into
/// `data.qdd`, each joint's articulated inertia D_i into `data.dd` (the caller checks them:
/// D_i ≤ 0 or not finite is a joint without inertia). `gravity`: the base's acceleration
/// −g in frame {0}; `motors`: the rotors' masses and reflected inertia.
#[inline(always)]
pub fn aba_kernel<T: Real, const MODIFIED: bool>(
    s: T::Simd,
    model: &AbaModel,
    motors: Motors,
    data: &mut AbaData<'_>,
    g: usize,
    gravity: DVec3,
) {
    let n = model.joints.len();
    let rotors = motors == Motors::Model;
    let zero = T::splat(s, 0.0);
    let z3 = V3::new(zero, zero, zero);

    // Pass 1, base to tip: velocities, velocity-product accelerations, rigid bias forces.
    let (mut w_par, mut v_par) = (z3, z3);
    for i in 0..n {
        let j = &model.joints[i];
        let st = step(s, model, data, i, g);
        let mut w = to_child(&st, w_par);
        let mut v = to_child(&st, v_par + cross_unfused(w_par, st.r));
        let qdi = T::load(s, data.qd, soa_index::<T>(i, g, data.stride));
        let (c_ang, c_lin) = if j.revolute {
            w = V3::new(w.x, w.y, w.z + qdi);
            (V3::new(w.y * qdi, -w.x * qdi, zero), V3::new(v.y * qdi, -v.x * qdi, zero))
        } else {
            v = V3::new(v.x, v.y, v.z + qdi);
            (z3, V3::new(w.y * qdi, -w.x * qdi, zero))
        };
        let b = if rotors { &j.with_rotor } else { &j.rigid };
        let (m, h, io) = (T::splat(s, b.m), V3::splat(s, b.h), M3::splat(s, &b.i_o));
        // not fused, as the scalar: the bias forces carry pass 1's rounding into q̈ as
        // `to_child`'s (a random 10-joint arm: 1.4·10⁻¹⁴ relative fused, 1.0·10⁻¹⁴ not;
        // stanford's rigid model, 2000 random states: 2.4·10⁻¹³ with the cross products and
        // I·ω fused, 1.8·10⁻¹⁶ not)
        let n_lin = mat_vec_unfused(&io, w) + cross_unfused(h, v);
        let f_lin = v.scale(m) - cross_unfused(h, w);
        let pa_n = cross_unfused(w, n_lin) + cross_unfused(v, f_lin);
        let pa_f = cross_unfused(w, f_lin);
        c_ang.store_packed(data.c, 6 * i);
        c_lin.store_packed(data.c, 6 * i + 3);
        pa_n.store_packed(data.p, 6 * i);
        pa_f.store_packed(data.p, 6 * i + 3);
        w_par = w;
        v_par = v;
    }

    // Pass 2, tip to base: articulated inertias `[[A, B], [Bᵀ, C]]` and bias forces; what
    // joint i + 1 passes to its parent is added to link i's own, as the scalar `+=`.
    let one = T::splat(s, 1.0);
    let mut from_child: Option<ToParent<T>> = None;
    for i in (0..n).rev() {
        let j = &model.joints[i];
        let b = if rotors { &j.with_rotor } else { &j.rigid };
        let (m, h, io) = (T::splat(s, b.m), V3::splat(s, b.h), Sym::splat(s, &b.i_o));
        let (mut pa_n, mut pa_f) = (V3::load_packed(s, data.p, 6 * i), V3::load_packed(s, data.p, 6 * i + 3));
        // link i's own inertia `[[I, [h]×], [[h]×ᵀ, m·1]]`, plus what joint i + 1 passes
        let (a, b, c) = if let Some(ToParent { a: a_par, b: b_par, c: c_par, pn: pn_par, pf: pf_par }) = from_child {
            pa_n += pn_par;
            pa_f += pf_par;
            (io.add(&a_par), add_skew(&b_par, h), c_par.add_diag(m))
        } else {
            let c = Sym { xx: m, yy: m, zz: m, xy: zero, xz: zero, yz: zero };
            (io, skew(zero, h), c)
        };
        let tau_i = T::load(s, data.tau, soa_index::<T>(i, g, data.stride));
        let (ut, ub, mut di, ui) = if j.revolute {
            (a.z(), V3::new(b.x.z, b.y.z, b.z.z), a.zz, tau_i - pa_n.z)
        } else {
            (b.z, c.z(), c.zz, tau_i - pa_f.z)
        };
        if rotors {
            di += T::splat(s, j.reflected);
        }
        ut.store_packed(data.u6, 6 * i);
        ub.store_packed(data.u6, 6 * i + 3);
        di.store(data.dd, soa_index::<T>(i, g, data.stride));
        ui.store(data.u, i * T::LANES);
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
        let (ca, cl) = (V3::load_packed(s, data.c, 6 * i), V3::load_packed(s, data.c, 6 * i + 3));
        let pn = ut_s.scale_add(ui, pa_n + a.mul(ca) + b.mul(cl));
        let pf = ub_s.scale_add(ui, pa_f + m_t(&b).mul(ca) + c.mul(cl));
        // to the parent's axes: R·X·Rᵀ with R = Rx(ᾱ)·Rz(θ), as plane rotations
        let st = step(s, model, data, i, g);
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
        let j = &model.joints[i];
        let st = step(s, model, data, i, g);
        let mut w = to_child(&st, a_ang) + V3::load_packed(s, data.c, 6 * i);
        let mut l = to_child(&st, a_lin + cross_unfused(a_ang, st.r)) + V3::load_packed(s, data.c, 6 * i + 3);
        let (ut, ub) = (V3::load_packed(s, data.u6, 6 * i), V3::load_packed(s, data.u6, 6 * i + 3));
        let num = T::load(s, data.u, i * T::LANES) - dot_unfused(ut, w) - dot_unfused(ub, l);
        let qdd_i = num / T::load(s, data.dd, soa_index::<T>(i, g, data.stride));
        if j.revolute {
            w = V3::new(w.x, w.y, w.z + qdd_i);
        } else {
            l = V3::new(l.x, l.y, l.z + qdd_i);
        }
        qdd_i.store(data.qdd, soa_index::<T>(i, g, data.stride));
        a_ang = w;
        a_lin = l;
    }
}

/// `b + [h]×` (the diagonal of `[h]×` left out: zero).
#[inline(always)]
fn add_skew<T: Real>(b: &M3<T>, h: V3<T>) -> M3<T> {
    M3 {
        x: V3::new(b.x.x, b.x.y + h.z, b.x.z - h.y),
        y: V3::new(b.y.x - h.z, b.y.y, b.y.z + h.x),
        z: V3::new(b.z.x + h.y, b.z.y - h.x, b.z.z),
    }
}

/// glam's `DVec3::dot` not fused, in the scalar kernel's rounding (see [`to_child`]).
#[inline(always)]
fn dot_unfused<T: Real>(a: V3<T>, b: V3<T>) -> T {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// glam's `DVec3::cross` not fused, in the scalar kernel's rounding (see [`to_child`]).
#[inline(always)]
fn cross_unfused<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    V3::new(a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y)
}

/// glam's `DMat3 * DVec3` not fused: `x·v.x + y·v.y + z·v.z` (see [`to_child`]).
#[inline(always)]
fn mat_vec_unfused<T: Real>(m: &M3<T>, v: V3<T>) -> V3<T> {
    m.x.scale(v.x) + m.y.scale(v.y) + m.z.scale(v.z)
}
