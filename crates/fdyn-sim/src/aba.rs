//! The articulated-body algorithm (ABA): forward dynamics in O(n) (Featherstone, *Rigid Body
//! Dynamics Algorithms*, 2008, §7.3, Table 7.1), specialised to DH chains.
//!
//! # Frames
//! Every body i (0-based) is described in a *joint frame* B_i whose z axis is joint i's axis and
//! whose origin lies on it, so that the motion subspace is the constant `S = [e_z; 0]`
//! (revolute) or `[0; e_z]` (prismatic) and `U = I·S`, `D = Sᵀ·I·S` are a column and an entry
//! of the articulated inertia. The parent-to-child transform is always of the modified-DH form
//! `Tx(ā_i)·Rx(ᾱ_i)·Rz(θ_i)·Tz(d_i)`:
//! * modified DH (Craig): B_i = {i}, ā_i = a_{i−1}, ᾱ_i = α_{i−1} as stored on joint i;
//! * standard DH: B_i = {i−1}·Rz(θ_i)·Tz(d_i), so ā_i, ᾱ_i are the a, α of joint i−1 (0 for the
//!   first joint) and link i's inertia is moved once from {i} = B_i·Tx(a_i)·Rx(α_i) into B_i.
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
//! [`SimError::Unsupported`] for it instead of ignoring it ([`Robot::has_rotor_coupling`]
//! through a rotor inertia on a moving link).

use dh_model::{Convention, Robot, RotorModel};
use linalg::{DMat3, DVec3};
use rnea_dynamics::{Motors, RneaOptions};

use crate::SimError;

/// Buffers of the articulated-body algorithm for one robot size (n joints). Built once; [`aba`]
/// never allocates.
#[derive(Debug, Clone)]
pub struct AbaWorkspace {
    /// Per joint, from the robot: the constant part of its transform and its rigid bodies.
    consts: Vec<BodyConsts>,
    /// Rotation of B_i's axes in its parent's coordinates: (sin θ_i, cos θ_i).
    rot: Vec<(f64, f64)>,
    /// Origin of B_i in its parent's coordinates (m).
    pos: Vec<DVec3>,
    /// Spatial velocity of body i, B_i coordinates: angular (rad/s) and linear (m/s) parts.
    v_ang: Vec<DVec3>,
    v_lin: Vec<DVec3>,
    /// Velocity-product acceleration c_i = v_i × S·q̇_i.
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
    qdd: Vec<f64>,
}

/// What the articulated-body algorithm needs of one joint and its link, computed once.
#[derive(Debug, Clone, Copy)]
struct BodyConsts {
    revolute: bool,
    /// ā_i, sin ᾱ_i, cos ᾱ_i of Tx(ā)·Rx(ᾱ); `twist` = sin ᾱ ≠ 0 or cos ᾱ ≠ 1.
    a: f64,
    sa: f64,
    ca: f64,
    twist: bool,
    /// Rigid link in B_i: mass, first moment m·c, inertia about B_i's origin.
    rigid: (f64, DVec3, DMat3),
    /// The same with the rotor mass of the next joint (carried by this link).
    with_rotor: (f64, DVec3, DMat3),
    /// Reflected rotor inertia G²·Jm.
    armature: f64,
}

impl AbaWorkspace {
    /// Buffers for `robot`, with its link inertias moved once into the joint frames. A
    /// workspace belongs to the robot it was built from (as Pinocchio's `Data` to its `Model`);
    /// [`aba`] checks the number of joints only.
    #[must_use]
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        let consts = (0..n)
            .map(|i| {
                let (a, sa, ca) = pre_joint(robot, i);
                let rigid = body_inertia(robot, i);
                let mut with_rotor = rigid;
                if i + 1 < n {
                    // rotor i+1's mass sits on this link at (ā_{i+1}, 0, 0) of B_i
                    let mm = robot.joints()[i + 1].drive().motor_mass;
                    let (a_next, _, _) = pre_joint(robot, i + 1);
                    let p = DVec3::new(a_next, 0.0, 0.0);
                    with_rotor.0 += mm;
                    with_rotor.1 += p * mm;
                    with_rotor.2 += point_inertia(mm, p);
                }
                BodyConsts {
                    revolute: robot.joints()[i].is_revolute(),
                    a,
                    sa,
                    ca,
                    twist: sa != 0.0 || ca != 1.0,
                    rigid,
                    with_rotor,
                    armature: robot.joints()[i].reflected_inertia(),
                }
            })
            .collect();
        Self {
            consts,
            rot: vec![(0.0, 1.0); n],
            pos: vec![DVec3::ZERO; n],
            v_ang: vec![DVec3::ZERO; n],
            v_lin: vec![DVec3::ZERO; n],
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

    /// Number of joints the workspace was built for.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.qdd.len()
    }

    /// The articulated inertias D_i of the last call (+ armature), length n: all > 0 for a
    /// valid model.
    #[must_use]
    pub(crate) fn d_pivots(&self) -> &[f64] {
        &self.d
    }

    /// Joint accelerations of the last [`aba`] call.
    #[must_use]
    pub fn qdd(&self) -> &[f64] {
        &self.qdd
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
/// inertia and rotor masses, see the module doc). The result, q̈ of length n, lands in the
/// workspace and is returned as a borrow of it.
///
/// # Errors
/// [`SimError::Input`] for a vector of the wrong length or with NaN/∞,
/// [`SimError::WorkspaceMismatch`] for a workspace of another size,
/// [`SimError::Unsupported`] for the full rotor model (see [`aba_supports`]),
/// [`SimError::Singular`] when a joint has no inertia at all (D_i ≤ 0, e.g. a massless tip link
/// without rotor inertia).
pub fn aba<'w>(
    robot: &Robot,
    ws: &'w mut AbaWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], SimError> {
    if ws.dof() != robot.dof() {
        return Err(SimError::WorkspaceMismatch { workspace: ws.dof(), robot: robot.dof() });
    }
    robot.check_vector("q", q)?;
    robot.check_vector("qd", qd)?;
    robot.check_vector("tau", tau)?;
    if !aba_supports(robot, opts) {
        return Err(SimError::Unsupported { algorithm: "aba", feature: "the full rotor model (rotor coupling)" });
    }
    aba_unchecked(robot, ws, q, qd, tau, opts);
    if let Some(joint) = ws.d.iter().rposition(|d| !d.is_finite() || *d <= 0.0) {
        return Err(SimError::Singular { joint, pivot: ws.d[joint] });
    }
    Ok(&ws.qdd)
}

#[inline(always)]
fn skew(p: DVec3) -> DMat3 {
    DMat3::from_cols(DVec3::new(0.0, p.z, -p.y), DVec3::new(-p.z, 0.0, p.x), DVec3::new(p.y, -p.x, 0.0))
}

#[inline(always)]
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Rotation about x by (sin, cos) applied to a vector.
#[inline(always)]
fn rot_x(v: DVec3, s: f64, c: f64) -> DVec3 {
    DVec3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z)
}

/// The link's rigid inertia in its joint frame B_i: (mass, first moment m·c, inertia about the
/// origin of B_i).
#[inline(always)]
fn body_inertia(robot: &Robot, i: usize) -> (f64, DVec3, DMat3) {
    let joint = &robot.joints()[i];
    let link = joint.link();
    let (com, ic) = match robot.convention() {
        Convention::Modified => (link.com, link.inertia),
        Convention::Standard => {
            let (s, c) = (joint.sin_alpha(), joint.cos_alpha());
            let r = DMat3::from_cols(DVec3::X, DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c));
            (DVec3::new(joint.a(), 0.0, 0.0) + rot_x(link.com, s, c), r * link.inertia * r.transpose())
        }
    };
    let m = link.mass;
    let io = ic + point_inertia(m, com);
    (m, com * m, io)
}

/// Inertia of a point mass m at p about the origin: m·(|p|²·1 − p·pᵀ).
#[inline(always)]
fn point_inertia(m: f64, p: DVec3) -> DMat3 {
    (DMat3::from_diagonal(DVec3::splat(p.length_squared())) - outer(p, p)) * m
}

/// ā_i, sin ᾱ_i, cos ᾱ_i of the parent-to-body transform Tx(ā)·Rx(ᾱ)·Rz(θ)·Tz(d).
#[inline(always)]
fn pre_joint(robot: &Robot, i: usize) -> (f64, f64, f64) {
    match robot.convention() {
        Convention::Modified => {
            let j = &robot.joints()[i];
            (j.a(), j.sin_alpha(), j.cos_alpha())
        }
        Convention::Standard if i == 0 => (0.0, 0.0, 1.0),
        Convention::Standard => {
            let j = &robot.joints()[i - 1];
            (j.a(), j.sin_alpha(), j.cos_alpha())
        }
    }
}

/// [`aba`] without the input checks (lengths, finiteness, rotor model, D_i > 0), for hot loops
/// whose inputs are known to be valid: wrong lengths panic, NaN propagates, the full rotor
/// model is treated as the reflected one. `ws` must have been built from `robot`. The result
/// is in `ws.qdd()`.
pub fn aba_unchecked(robot: &Robot, ws: &mut AbaWorkspace, q: &[f64], qd: &[f64], tau: &[f64], opts: RneaOptions) {
    let n = ws.consts.len();
    let joints = robot.joints();
    let motors = opts.motors == Motors::Model;

    // Pass 1, base to tip: joint rotations, velocities, velocity-product accelerations, rigid
    // inertias and bias forces.
    let mut w_par = DVec3::ZERO;
    let mut v_par = DVec3::ZERO;
    for i in 0..n {
        let k = &ws.consts[i];
        let (theta, d) = joints[i].dh_variables(q[i]);
        let (st, ct) = theta.sin_cos();
        // B_i = parent · Tx(ā)·Rx(ᾱ)·Rz(θ)·Tz(d): origin p = (ā, −sᾱ·d, cᾱ·d)
        let pos = DVec3::new(k.a, -k.sa * d, k.ca * d);
        ws.rot[i] = (st, ct);
        ws.pos[i] = pos;
        // coordinates in B_i: Rz(−θ)·Rx(−ᾱ)·x
        let to_child = |x: DVec3| {
            let x = if k.twist { rot_x(x, -k.sa, k.ca) } else { x };
            rot_z(x, -st, ct)
        };
        let mut w = to_child(w_par);
        let mut v = to_child(v_par + w_par.cross(pos));
        let qdi = qd[i];
        if k.revolute {
            w.z += qdi;
            // c = v × (e_z·q̇) for the motion (ω, v): (ω × e_z q̇, v × e_z q̇)
            ws.c_ang[i] = DVec3::new(w.y * qdi, -w.x * qdi, 0.0);
            ws.c_lin[i] = DVec3::new(v.y * qdi, -v.x * qdi, 0.0);
        } else {
            v.z += qdi;
            ws.c_ang[i] = DVec3::ZERO;
            ws.c_lin[i] = DVec3::new(w.y * qdi, -w.x * qdi, 0.0);
        }
        ws.v_ang[i] = w;
        ws.v_lin[i] = v;
        let (m, h, io) = if motors { k.with_rotor } else { k.rigid };
        ws.ia_a[i] = io;
        ws.ia_b[i] = skew(h);
        ws.ia_c[i] = DMat3::from_diagonal(DVec3::splat(m));
        // p = v ×* (I·v): I·v = (Ī ω + h × v, m v − h × ω)
        let n_lin = io * w + h.cross(v);
        let f_lin = v * m - h.cross(w);
        ws.pa_n[i] = w.cross(n_lin) + v.cross(f_lin);
        ws.pa_f[i] = w.cross(f_lin);
        w_par = w;
        v_par = v;
    }

    // Pass 2, tip to base: articulated inertias and bias forces.
    for i in (0..n).rev() {
        let k = &ws.consts[i];
        let mut tau_i = tau[i];
        if opts.friction {
            tau_i -= joints[i].friction(qd[i]);
        }
        let (a, b, c) = (ws.ia_a[i], ws.ia_b[i], ws.ia_c[i]);
        let (u_top, u_bot, mut d, u) = if k.revolute {
            (a.z_axis, b.row(2), a.z_axis.z, tau_i - ws.pa_n[i].z)
        } else {
            (b.z_axis, c.z_axis, c.z_axis.z, tau_i - ws.pa_f[i].z)
        };
        if motors {
            d += k.armature;
        }
        ws.u_top[i] = u_top;
        ws.u_bot[i] = u_bot;
        ws.d[i] = d;
        ws.u[i] = u;
        if i == 0 {
            break;
        }
        let dinv = 1.0 / d;
        let ut_s = u_top * dinv;
        let ub_s = u_bot * dinv;
        let a = a - outer(u_top, ut_s);
        let b = b - outer(u_top, ub_s);
        let c = c - outer(u_bot, ub_s);
        // p^a = p^A + I^a·c + U·u/D
        let (ca, cl) = (ws.c_ang[i], ws.c_lin[i]);
        let pn = ws.pa_n[i] + a * ca + b * cl + ut_s * u;
        let pf = ws.pa_f[i] + b.transpose() * ca + c * cl + ub_s * u;
        // to the parent's axes: R·X·Rᵀ with R = Rx(ᾱ)·Rz(θ), as two plane rotations
        let (st, ct) = ws.rot[i];
        let (mut a, mut b, mut c) = (conj_z_sym(a, st, ct), conj_z(b, st, ct), conj_z_sym(c, st, ct));
        let (mut pn, mut pf) = (rot_z(pn, st, ct), rot_z(pf, st, ct));
        if k.twist {
            (a, b, c) = (conj_x_sym(a, k.sa, k.ca), conj_x(b, k.sa, k.ca), conj_x_sym(c, k.sa, k.ca));
            (pn, pf) = (rot_x(pn, k.sa, k.ca), rot_x(pf, k.sa, k.ca));
        }
        // then move the origin from p to the parent's origin
        let pos = ws.pos[i];
        let px = skew(pos);
        let bpx = b * px;
        let cpx = c * px;
        let a_par = a - bpx - bpx.transpose() - px * cpx;
        let b_par = b - cpx.transpose();
        let pn_par = pn + pos.cross(pf);
        ws.ia_a[i - 1] += a_par;
        ws.ia_b[i - 1] += b_par;
        ws.ia_c[i - 1] += c;
        ws.pa_n[i - 1] += pn_par;
        ws.pa_f[i - 1] += pf;
    }

    // Pass 3, base to tip: accelerations. The base accelerates at −g (gravity in frame {0}).
    let mut a_ang = DVec3::ZERO;
    let mut a_lin = if opts.gravity { -(robot.base().matrix3.transpose() * robot.gravity()) } else { DVec3::ZERO };
    for i in 0..n {
        let k = &ws.consts[i];
        let (st, ct) = ws.rot[i];
        let to_child = |x: DVec3| {
            let x = if k.twist { rot_x(x, -k.sa, k.ca) } else { x };
            rot_z(x, -st, ct)
        };
        let mut w = to_child(a_ang) + ws.c_ang[i];
        let mut l = to_child(a_lin + a_ang.cross(ws.pos[i])) + ws.c_lin[i];
        let qdd = (ws.u[i] - ws.u_top[i].dot(w) - ws.u_bot[i].dot(l)) / ws.d[i];
        if k.revolute {
            w.z += qdd;
        } else {
            l.z += qdd;
        }
        ws.qdd[i] = qdd;
        a_ang = w;
        a_lin = l;
    }
}

/// Rotation about z by (sin, cos) applied to a vector.
#[inline(always)]
fn rot_z(v: DVec3, s: f64, c: f64) -> DVec3 {
    DVec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// Rz·M·Rzᵀ for a general 3 × 3 matrix.
#[inline(always)]
fn conj_z(m: DMat3, s: f64, c: f64) -> DMat3 {
    // Rz·M: rotate every column; then ·Rzᵀ: mix columns 0 and 1
    let (c0, c1, c2) = (rot_z(m.x_axis, s, c), rot_z(m.y_axis, s, c), rot_z(m.z_axis, s, c));
    DMat3::from_cols(c0 * c - c1 * s, c0 * s + c1 * c, c2)
}

/// Rx·M·Rxᵀ for a general 3 × 3 matrix.
#[inline(always)]
fn conj_x(m: DMat3, s: f64, c: f64) -> DMat3 {
    let (c0, c1, c2) = (rot_x(m.x_axis, s, c), rot_x(m.y_axis, s, c), rot_x(m.z_axis, s, c));
    DMat3::from_cols(c0, c1 * c - c2 * s, c1 * s + c2 * c)
}

/// Rz·S·Rzᵀ for a symmetric S (the result is symmetric).
#[inline(always)]
fn conj_z_sym(m: DMat3, s: f64, c: f64) -> DMat3 {
    let (s00, s11, s22, s01, s02, s12) = (m.x_axis.x, m.y_axis.y, m.z_axis.z, m.y_axis.x, m.z_axis.x, m.z_axis.y);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let n00 = cc * s00 - 2.0 * cs * s01 + ss * s11;
    let n11 = ss * s00 + 2.0 * cs * s01 + cc * s11;
    let n01 = cs * (s00 - s11) + (cc - ss) * s01;
    let n02 = c * s02 - s * s12;
    let n12 = s * s02 + c * s12;
    DMat3::from_cols(DVec3::new(n00, n01, n02), DVec3::new(n01, n11, n12), DVec3::new(n02, n12, s22))
}

/// Rx·S·Rxᵀ for a symmetric S.
#[inline(always)]
fn conj_x_sym(m: DMat3, s: f64, c: f64) -> DMat3 {
    let (s00, s11, s22, s01, s02, s12) = (m.x_axis.x, m.y_axis.y, m.z_axis.z, m.y_axis.x, m.z_axis.x, m.z_axis.y);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let n11 = cc * s11 - 2.0 * cs * s12 + ss * s22;
    let n22 = ss * s11 + 2.0 * cs * s12 + cc * s22;
    let n12 = cs * (s11 - s22) + (cc - ss) * s12;
    let n01 = c * s01 - s * s02;
    let n02 = s * s01 + c * s02;
    DMat3::from_cols(DVec3::new(s00, n01, n02), DVec3::new(n01, n11, n12), DVec3::new(n02, n12, n22))
}
