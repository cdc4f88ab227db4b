//! The articulated-body algorithm (ABA): forward dynamics in O(n) (Featherstone, *Rigid Body
//! Dynamics Algorithms*, 2008, §7.3, Table 7.1), specialised to DH chains.
//!
//! # Frames
//! Every body i (0-based) is described in a *joint frame* B_i whose z axis is joint i's axis and
//! whose origin lies on it, so that the motion subspace is the constant `S = [e_z; 0]`
//! (revolute) or `[0; e_z]` (prismatic) and `U = I·S`, `D = Sᵀ·I·S` are a column and an entry
//! of the articulated inertia. The parent-to-child transform is always of the modified-DH form
//! `Tx(ā_i)·Rx(ᾱ_i)·Rz(θ_i)·Tz(d_i)`, held as a [`Step`] of the shared spatial layer:
//! * modified DH (Craig): B_i = {i}, ā_i = a_{i−1}, ᾱ_i = α_{i−1} as stored on joint i, and
//!   the step is the workspace's DH step;
//! * standard DH: B_i = {i−1}·Rz(θ_i)·Tz(d_i), so ā_i, ᾱ_i are the a, α of joint i−1 (0 for the
//!   first joint) and link i's inertia is moved once from {i} = B_i·Tx(a_i)·Rx(α_i) into B_i.
//!
//! θ_i's sine and cosine are those of [`DynamicsWorkspace::update_steps`], shared with RNEA and
//! CRBA.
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
use linalg::{DMat3, DVec3};

use crate::spatial::{Body, Step, SymBody, outer};
use crate::{DynamicsError, DynamicsWorkspace, Motors, RneaOptions};

/// What the articulated-body algorithm needs of one joint and its link, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AbaJoint {
    /// ā_i, sin ᾱ_i, cos ᾱ_i of the constant part Tx(ā)·Rx(ᾱ) of the step into B_i.
    a: f64,
    sa: f64,
    ca: f64,
    /// Rigid link in B_i, about B_i's origin.
    rigid: Body,
    /// The same with the rotor mass of the next joint (carried by this link).
    with_rotor: Body,
}

/// The articulated-body algorithm's part of the [`DynamicsWorkspace`]: per-joint constants and
/// every buffer of the three passes, sized once.
#[derive(Debug, Clone)]
pub(crate) struct AbaBuffers {
    joints: Vec<AbaJoint>,
    /// Step from the parent's frame into B_i at the last configuration (modified-DH form).
    steps: Vec<Step>,
    /// Velocity-product acceleration c_i = v_i × S·q̇_i (angular, linear), B_i coordinates.
    c_ang: Vec<DVec3>,
    c_lin: Vec<DVec3>,
    /// Articulated-body inertia blocks `[[A, B], [Bᵀ, C]]`.
    ia_a: Vec<DMat3>,
    ia_b: Vec<DMat3>,
    ia_c: Vec<DMat3>,
    /// Articulated bias force (moment, force).
    pa_n: Vec<DVec3>,
    pa_f: Vec<DVec3>,
    /// U_i = I^A_i·S_i (angular, linear rows).
    u_top: Vec<DVec3>,
    u_bot: Vec<DVec3>,
    /// D_i = S_iᵀ·I^A_i·S_i (+ armature), and u_i = τ_i − S_iᵀ·p^A_i.
    d: Vec<f64>,
    u: Vec<f64>,
    /// Joint accelerations, length n (rad/s² or m/s²).
    pub(crate) qdd: Vec<f64>,
}

impl AbaBuffers {
    /// Joint frames and bodies of `robot`; `rigid[i]` is link i in frame {i} about its origin.
    pub(crate) fn new(robot: &Robot, rigid: &[Body]) -> Self {
        let n = robot.dof();
        let joints = robot.joints();
        let modified = robot.convention() == Convention::Modified;
        // ā_i, sin ᾱ_i, cos ᾱ_i of the step into B_i
        let pre = |i: usize| match (modified, i) {
            (true, _) => (joints[i].a(), joints[i].sin_alpha(), joints[i].cos_alpha()),
            (false, 0) => (0.0, 0.0, 1.0),
            (false, _) => (joints[i - 1].a(), joints[i - 1].sin_alpha(), joints[i - 1].cos_alpha()),
        };
        let consts = (0..n)
            .map(|i| {
                let (a, sa, ca) = pre(i);
                let rigid = if modified {
                    rigid[i]
                } else {
                    // {i} = B_i·Tx(a_i)·Rx(α_i): joint i's standard DH step at θ = 0, d = 0
                    let j = &joints[i];
                    let step =
                        Step { st: 0.0, ct: 1.0, sa: j.sin_alpha(), ca: j.cos_alpha(), r: DVec3::new(j.a(), 0.0, 0.0) };
                    SymBody::sum(&rigid[i], &SymBody::ZERO).moved_to_parent::<false>(&step).to_body()
                };
                // rotor i+1's mass sits on this link at (ā_{i+1}, 0, 0) of B_i
                let with_rotor = if i + 1 < n {
                    let p = DVec3::new(pre(i + 1).0, 0.0, 0.0);
                    rigid.add(&Body::point(joints[i + 1].drive().motor_mass, p))
                } else {
                    rigid
                };
                AbaJoint { a, sa, ca, rigid, with_rotor }
            })
            .collect();
        Self {
            joints: consts,
            steps: vec![Step::IDENTITY; n],
            c_ang: vec![DVec3::ZERO; n],
            c_lin: vec![DVec3::ZERO; n],
            ia_a: vec![DMat3::ZERO; n],
            ia_b: vec![DMat3::ZERO; n],
            ia_c: vec![DMat3::ZERO; n],
            pa_n: vec![DVec3::ZERO; n],
            pa_f: vec![DVec3::ZERO; n],
            u_top: vec![DVec3::ZERO; n],
            u_bot: vec![DVec3::ZERO; n],
            d: vec![0.0; n],
            u: vec![0.0; n],
            qdd: vec![0.0; n],
        }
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
    ws.check_robot(robot)?;
    robot.check_vector("q", q)?;
    robot.check_vector("qd", qd)?;
    robot.check_vector("tau", tau)?;
    if !aba_supports(robot, opts) {
        return Err(DynamicsError::Unsupported { algorithm: "aba", feature: "the full rotor model (rotor coupling)" });
    }
    aba_unchecked(robot, ws, q, qd, tau, opts);
    ws.check_articulated_inertias()?;
    Ok(&ws.aba.qdd)
}

#[inline(always)]
fn skew(p: DVec3) -> DMat3 {
    DMat3::from_cols(DVec3::new(0.0, p.z, -p.y), DVec3::new(-p.z, 0.0, p.x), DVec3::new(p.y, -p.x, 0.0))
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
    ws.update_steps(q);
    let n = ws.n;
    let motors = opts.motors == Motors::Model;
    let DynamicsWorkspace { joints, steps: dh_steps, aba, .. } = ws;
    let AbaBuffers { joints: consts, steps, c_ang, c_lin, ia_a, ia_b, ia_c, pa_n, pa_f, u_top, u_bot, d, u, qdd } = aba;
    let (joints, consts, dh_steps, steps) = (&joints[..n], &consts[..n], &dh_steps[..n], &mut steps[..n]);
    let (q, qd, tau) = (&q[..n], &qd[..n], &tau[..n]);

    // Pass 1, base to tip: joint steps, velocities, velocity-product accelerations, rigid
    // inertias and bias forces.
    let mut w_par = DVec3::ZERO;
    let mut v_par = DVec3::ZERO;
    for i in 0..n {
        let (j, k) = (&joints[i], &consts[i]);
        let dh = &dh_steps[i];
        let d_i = if j.revolute { j.fixed } else { q[i] + j.offset };
        // B_i = parent · Tx(ā)·Rx(ᾱ)·Rz(θ)·Tz(d): origin r = (ā, −sᾱ·d, cᾱ·d)
        let s = Step { st: dh.st, ct: dh.ct, sa: k.sa, ca: k.ca, r: DVec3::new(k.a, -k.sa * d_i, k.ca * d_i) };
        steps[i] = s;
        // coordinates in B_i: Rz(−θ)·Rx(−ᾱ)·x (α = 0: Rx skipped)
        let to_child = |x: DVec3| if s.sa == 0.0 { s.rot_z_t(x) } else { s.rot_t::<true>(x) };
        let mut w = to_child(w_par);
        let mut v = to_child(v_par + w_par.cross(s.r));
        let qdi = qd[i];
        if j.revolute {
            w.z += qdi;
            // c = v × (e_z·q̇) for the motion (ω, v): (ω × e_z q̇, v × e_z q̇)
            c_ang[i] = DVec3::new(w.y * qdi, -w.x * qdi, 0.0);
            c_lin[i] = DVec3::new(v.y * qdi, -v.x * qdi, 0.0);
        } else {
            v.z += qdi;
            c_ang[i] = DVec3::ZERO;
            c_lin[i] = DVec3::new(w.y * qdi, -w.x * qdi, 0.0);
        }
        let b = if motors { &k.with_rotor } else { &k.rigid };
        let (m, h, io) = (b.m, b.h, b.i_o);
        ia_a[i] = io;
        ia_b[i] = skew(h);
        ia_c[i] = DMat3::from_diagonal(DVec3::splat(m));
        // p = v ×* (I·v): I·v = (Ī ω + h × v, m v − h × ω)
        let n_lin = io * w + h.cross(v);
        let f_lin = v * m - h.cross(w);
        pa_n[i] = w.cross(n_lin) + v.cross(f_lin);
        pa_f[i] = w.cross(f_lin);
        w_par = w;
        v_par = v;
    }

    // Pass 2, tip to base: articulated inertias and bias forces.
    for i in (0..n).rev() {
        let j = &joints[i];
        let mut tau_i = tau[i];
        if opts.friction {
            tau_i -= robot.joints()[i].friction(qd[i]);
        }
        let (a, b, c) = (ia_a[i], ia_b[i], ia_c[i]);
        let (ut, ub, mut di, ui) = if j.revolute {
            (a.z_axis, b.row(2), a.z_axis.z, tau_i - pa_n[i].z)
        } else {
            (b.z_axis, c.z_axis, c.z_axis.z, tau_i - pa_f[i].z)
        };
        if motors {
            di += j.reflected;
        }
        u_top[i] = ut;
        u_bot[i] = ub;
        d[i] = di;
        u[i] = ui;
        if i == 0 {
            break;
        }
        let dinv = 1.0 / di;
        let ut_s = ut * dinv;
        let ub_s = ub * dinv;
        let a = a - outer(ut, ut_s);
        let b = b - outer(ut, ub_s);
        let c = c - outer(ub, ub_s);
        // p^a = p^A + I^a·c + U·u/D
        let (ca, cl) = (c_ang[i], c_lin[i]);
        let pn = pa_n[i] + a * ca + b * cl + ut_s * ui;
        let pf = pa_f[i] + b.transpose() * ca + c * cl + ub_s * ui;
        // to the parent's axes: R·X·Rᵀ with R = Rx(ᾱ)·Rz(θ), as plane rotations (α = 0: Rz only)
        let s = &steps[i];
        let (a, b, c, pn, pf) = if s.sa == 0.0 {
            (s.conj_z_sym(a), s.conj_z(b), s.conj_z_sym(c), s.rot_z(pn), s.rot_z(pf))
        } else {
            (s.conj_zx_sym(a), s.conj_x(s.conj_z(b)), s.conj_zx_sym(c), s.rot::<true>(pn), s.rot::<true>(pf))
        };
        // then move the origin from r to the parent's origin
        let pos = s.r;
        let px = skew(pos);
        let bpx = b * px;
        let cpx = c * px;
        let a_par = a - bpx - bpx.transpose() - px * cpx;
        let b_par = b - cpx.transpose();
        let pn_par = pn + pos.cross(pf);
        ia_a[i - 1] += a_par;
        ia_b[i - 1] += b_par;
        ia_c[i - 1] += c;
        pa_n[i - 1] += pn_par;
        pa_f[i - 1] += pf;
    }

    // Pass 3, base to tip: accelerations. The base accelerates at −g (gravity in frame {0}).
    let mut a_ang = DVec3::ZERO;
    let mut a_lin = if opts.gravity { -(robot.base().matrix3.transpose() * robot.gravity()) } else { DVec3::ZERO };
    for i in 0..n {
        let s = &steps[i];
        let to_child = |x: DVec3| if s.sa == 0.0 { s.rot_z_t(x) } else { s.rot_t::<true>(x) };
        let mut w = to_child(a_ang) + c_ang[i];
        let mut l = to_child(a_lin + a_ang.cross(s.r)) + c_lin[i];
        let qdd_i = (u[i] - u_top[i].dot(w) - u_bot[i].dot(l)) / d[i];
        if joints[i].revolute {
            w.z += qdd_i;
        } else {
            l.z += qdd_i;
        }
        qdd[i] = qdd_i;
        a_ang = w;
        a_lin = l;
    }
    &ws.aba.qdd
}
