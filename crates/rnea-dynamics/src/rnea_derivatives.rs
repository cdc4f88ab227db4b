//! Analytic derivatives of the recursive Newton–Euler inverse dynamics, ∂τ/∂q and ∂τ/∂q̇, by
//! one O(n) recursion in the local DH frames and O(n²) dot products in the base frame.
//!
//! # Derivation
//! Spatial vectors (Featherstone 2008, ch. 2): S_i the axis of joint i, v_i, a_i the velocity
//! and acceleration of link i (a_0 = −g), I_i its spatial inertia, f_i = I_i·a_i + v_i ×* I_i·v_i,
//! F_i = Σ_{k≥i} f_k and τ_i = S_iᵀ·F_i. A change of q_j turns the subtree j … n rigidly
//! about S_j, so in the links' own frames only what the subtree receives from link j − 1
//! changes: δv_k = Ψ̇_j, δa_k = Ψ̈_j + Ψ̇_j × v_k (k ≥ j) with
//! Ψ̇_j = v_{j−1} × S_j and Ψ̈_j = a_{j−1} × S_j + v_{j−1} × Ψ̇_j, hence δf_k = I_k·Ψ̈_j + 2·B_k·Ψ̇_j,
//! `2·B_k = v_k ×* I_k − I_k·v_k× + (I_k·v_k)×̄* = İ_k + (I_k·v_k)×̄*` (the body's Coriolis
//! factor: the rate of its inertia plus its momentum's cross operator). Summed over subtrees
//! (Carpentier & Mansard, RSS 2018; Singh, Russell & Wensing, RA-L 2022):
//!
//! ```text
//! ∂τ_i/∂q_j = S_iᵀ·(2·B_iᶜ·Ψ̇_j + I_iᶜ·Ψ̈_j)               j ≤ i
//!           = S_iᵀ·(2·B_jᶜ·Ψ̇_j + I_jᶜ·Ψ̈_j + S_j ×* F_j)    j > i
//! ∂τ_i/∂q̇_j = S_iᵀ·(2·B_iᶜ·S_j + 2·I_iᶜ·Ψ̇_j)              j ≤ i
//!           = S_iᵀ·(2·B_jᶜ·S_j + 2·I_jᶜ·Ψ̇_j)              j > i
//! ```
//!
//! with the composites `Iᶜ` (mass, first moment, inertia: 10 numbers), `İᶜ` (9 numbers), the
//! composite momentum and the subtree force F, carried tip → base through the DH steps as the
//! CRBA carries its composites: a 6 × 6 matrix never forms. The entries j ≤ i are the dot
//! products of the row vectors `u_i = 2·B_iᶜᵀ·S_i`, `w_i = I_iᶜ·S_i` with Ψ̇_j, Ψ̈_j, S_j; the
//! entries j > i those of S_i with one column vector per j. Those vectors are moved to the
//! base frame once each (O(n)); the n² entries are 6- and 12-term dot products.
//!
//! Rotors (Siciliano's full model): rotor i on link i − 1 adds the couple
//! `G_i·Jm_i·(q̈_i·z + q̇_i·ω_{i−1} × z)` to link i − 1 and `G_i·Jm_i·z·ω̇_{i−1}` to τ_i. The first
//! adds the skew operator `[−G_i·Jm_i·q̇_i·z]×` (angular block) to 2·B of link i − 1 and the
//! couple `G_i·Jm_i·ω_{i−1} × z` to column i of ∂τ/∂q̇; the second adds `(G_i·Jm_i·ω_{i−1} × z, 0)`
//! to u_i and `(G_i·Jm_i·z, 0)` to w_i (their contribution to the diagonal vanishes exactly).
//! Rotor masses and the full model's spin inertia are part of the link bodies, reflected
//! inertia and friction do not depend on q.

use dh_model::Robot;
use linalg::{M3, MatRef, V3, dot as dot3};

use crate::spatial::generic::{Consts, Step, Sym, SymBody};
use crate::{DerivativesWorkspace, DynamicsError, Motors, RneaOptions};

/// The result of [`rnea_derivatives`]: borrows into the [`DerivativesWorkspace`].
#[derive(Debug, Clone, Copy)]
pub struct RneaDerivatives<'w> {
    /// ∂τ/∂q (n × n, row i = τ_i, column j = q_j): N·m/rad, N·m/m, N/rad or N/m.
    pub dtau_dq: MatRef<'w>,
    /// ∂τ/∂q̇ (n × n, row i = τ_i, column j = q̇_j).
    pub dtau_dqd: MatRef<'w>,
    /// τ(q, q̇, q̈) itself (length n), as [`rnea`](crate::rnea) with the same options.
    pub tau: &'w [f64],
    /// Per joint: friction on, q̇_i = 0 exactly and a nonzero Coulomb level, so that τ_i
    /// jumps at this q̇ and `dtau_dqd[(i, i)]` holds the one-sided value (viscous part only).
    pub coulomb_kink: &'w [bool],
}

impl RneaDerivatives<'_> {
    /// `true` if some joint is at a Coulomb kink ([`coulomb_kink`](Self::coulomb_kink)).
    #[must_use]
    pub fn has_coulomb_kink(&self) -> bool {
        self.coulomb_kink.iter().any(|&k| k)
    }
}

/// Partial derivatives ∂τ/∂q and ∂τ/∂q̇ of the inverse dynamics τ = [`rnea`](crate::rnea)(q, q̇, q̈)
/// with the same options (gravity, friction, rigid links or the robot's rotors, reflected or
/// full model with rotor masses), analytically: one recursion in the local DH frames (the
/// velocities and accelerations of the RNEA's forward pass, then the composite inertia, its
/// rate, the composite momentum and force tip → base) and O(n²) dot products in the base
/// frame (the module documentation has the formulas; Carpentier & Mansard, "Analytical
/// derivatives of rigid body dynamics algorithms", RSS 2018, in the local-frame form of this
/// crate's RNEA). ∂τ/∂q̈ is the mass matrix ([`crba`](crate::crba)).
///
/// Friction: viscous friction adds `G²·B + B_link` to the diagonal of ∂τ/∂q̇. Coulomb friction
/// is constant away from q̇_i = 0 and contributes nothing there; **at q̇_i = 0** τ_i jumps
/// (from `Tc⁻` through 0 to `Tc⁺`), the derivative does not exist, and the value returned is
/// the one-sided one of either side (the Coulomb part is flat on both), flagged in
/// [`RneaDerivatives::coulomb_kink`] when the joint's Coulomb levels are not both zero.
///
/// `q`, `qd`, `qdd`: length `robot.dof()`. The matrices land in the workspace
/// ([`DerivativesWorkspace::dtau_dq`], [`DerivativesWorkspace::dtau_dqd`]).
///
/// # Errors
/// [`DynamicsError::Input`] if a vector has the wrong length or a NaN/∞;
/// [`DynamicsError::Input`] ([`linalg::InputError::WorkspaceMismatch`]) if `ws` was built for another robot size.
pub fn rnea_derivatives<'w>(
    robot: &Robot,
    ws: &'w mut DerivativesWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
) -> Result<RneaDerivatives<'w>, DynamicsError> {
    ws.check(robot, [("q", q), ("qd", qd), ("qdd", qdd)])?;
    Ok(rnea_derivatives_unchecked(robot, ws, q, qd, qdd, opts))
}

/// [`rnea_derivatives`] without the input checks, for hot loops whose inputs are known to
/// be valid. Wrong lengths panic (index out of bounds); NaN propagates.
pub fn rnea_derivatives_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DerivativesWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
) -> RneaDerivatives<'w> {
    ws.dynamics.update_steps(q);
    derivatives_at_steps(robot, ws, qd, qdd, opts);
    let n = ws.dof();
    RneaDerivatives {
        dtau_dq: MatRef::from_column_major_slice(&ws.dtau_dq, n, n),
        dtau_dqd: MatRef::from_column_major_slice(&ws.dtau_dqd, n, n),
        tau: &ws.tau,
        coulomb_kink: &ws.coulomb_kink,
    }
}

/// The derivatives at the DH steps already in `ws.dynamics.steps`.
pub(crate) fn derivatives_at_steps(
    robot: &Robot,
    ws: &mut DerivativesWorkspace,
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
) {
    joint_local_terms(ws, qd, qdd, opts);
    let gravity =
        if opts.gravity { V3::from_dvec3(-(robot.base().matrix3.transpose() * robot.gravity())) } else { V3::ZERO };
    let spin = opts.motors == Motors::Model && ws.dynamics.any_rotor_coupled;
    match (ws.dynamics.modified, spin) {
        (true, true) => passes::<true, true>(ws, qd, qdd, opts.motors, gravity),
        (true, false) => passes::<true, false>(ws, qd, qdd, opts.motors, gravity),
        (false, true) => passes::<false, true>(ws, qd, qdd, opts.motors, gravity),
        (false, false) => passes::<false, false>(ws, qd, qdd, opts.motors, gravity),
    }
    fill(ws);
    if opts.friction {
        let n = ws.dof();
        for (i, j) in ws.dynamics.joints[..n].iter().enumerate() {
            ws.dtau_dqd[i * n + i] += j.viscous;
        }
    }
}

/// τ's terms that act at the joint alone (reflected rotor inertia, friction) and the Coulomb
/// kink flags.
fn joint_local_terms(ws: &mut DerivativesWorkspace, qd: &[f64], qdd: &[f64], opts: RneaOptions) {
    let n = ws.dof();
    let model = opts.motors == Motors::Model;
    let joints = &ws.dynamics.joints[..n];
    let (tau, kink, qd, qdd) = (&mut ws.tau[..n], &mut ws.coulomb_kink[..n], &qd[..n], &qdd[..n]);
    for i in 0..n {
        let (j, v) = (&joints[i], qd[i]);
        let mut t = if model { j.reflected * qdd[i] } else { 0.0 };
        kink[i] = false;
        if opts.friction {
            // the RNEA's friction term, exactly
            t += crate::friction::link_side_friction(j.viscous, j.coulomb, v);
            kink[i] = v == 0.0 && (j.coulomb[0] != 0.0 || j.coulomb[1] != 0.0);
        }
        tau[i] = t;
    }
}

/// A spatial motion vector (angular part `w`, linear part `v` at a point), Featherstone
/// 2008 §2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Motion {
    pub w: V3<f64>,
    pub v: V3<f64>,
}

/// A spatial force vector (moment `n` about a point, force `f`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Force {
    pub n: V3<f64>,
    pub f: V3<f64>,
}

/// `a × e_z`.
#[inline(always)]
fn cross_z(a: V3<f64>) -> V3<f64> {
    V3::new(a.y, -a.x, 0.0)
}

/// `e_z × a`.
#[inline(always)]
fn z_cross(a: V3<f64>) -> V3<f64> {
    V3::new(-a.y, a.x, 0.0)
}

/// A spatial inertia (or inertia rate, m = 0) times a motion vector: `(I·ω + h × ν, m·ν − h × ω)`.
#[inline(always)]
fn inertia_mul(c: &SymBody<f64>, m: Motion) -> Force {
    Force { n: c.i.mul(m.w) + c.h.cross(m.v), f: m.v * c.m - c.h.cross(m.w) }
}

/// The rate of a body's spatial inertia moving with velocity (ω, ν) (about the frame's
/// origin, in its axes): `v ×* I − I·v×` = (m = 0, ḣ = m·ν + ω × h,
/// İ_O = [ω]×·I_O − I_O·[ω]× + 2(h·ν)·1 − ν·hᵀ − h·νᵀ).
#[inline(always)]
fn inertia_rate((m, h, i): (f64, V3<f64>, &M3<f64>), w: V3<f64>, nu: V3<f64>) -> SymBody<f64> {
    let (cx, cy, cz) = (w.cross(i.x), w.cross(i.y), w.cross(i.z)); // [ω]×·I by columns
    let s = 2.0 * dot3(h, nu);
    SymBody {
        m: 0.0,
        h: nu * m + w.cross(h),
        i: Sym {
            xx: 2.0 * (cx.x - nu.x * h.x) + s,
            yy: 2.0 * (cy.y - nu.y * h.y) + s,
            zz: 2.0 * (cz.z - nu.z * h.z) + s,
            xy: cy.x + cx.y - (nu.x * h.y + h.x * nu.y),
            xz: cz.x + cx.z - (nu.x * h.z + h.x * nu.z),
            yz: cz.y + cy.z - (nu.y * h.z + h.y * nu.z),
        },
    }
}

impl Motion {
    /// Joint frame → base frame (rotation `r`, origin `o`); linear part at the base origin.
    #[inline(always)]
    fn to_base(self, r: &M3<f64>, o: V3<f64>) -> [f64; 6] {
        let w = r.mul(self.w);
        let v = r.mul(self.v) + o.cross(w);
        [w.x, w.y, w.z, v.x, v.y, v.z]
    }
}

impl Force {
    pub(crate) const ZERO: Self = Self { n: V3::ZERO, f: V3::ZERO };

    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self { n: self.n + o.n, f: self.f + o.f }
    }
    #[inline(always)]
    fn to_parent<const MODIFIED: bool>(self, s: &Step<f64>) -> Self {
        let (f, n) = s.wrench_to_parent::<MODIFIED>(self.f, self.n);
        Self { n, f }
    }
    /// Joint frame → base frame; moment about the base origin.
    #[inline(always)]
    fn to_base(self, r: &M3<f64>, o: V3<f64>) -> [f64; 6] {
        let f = r.mul(self.f);
        let n = r.mul(self.n) + o.cross(f);
        [n.x, n.y, n.z, f.x, f.y, f.z]
    }
}

/// The composites of one subtree in one frame: inertia Iᶜ, inertia rate İᶜ, momentum
/// Σ I_k·v_k, force F (the subtree's net force, the RNEA's joint reaction), and the vector e
/// of the rotor skew operator `[e]×` (full rotor model).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Composite {
    pub inertia: SymBody<f64>,
    pub rate: SymBody<f64>,
    pub momentum: Force,
    pub force: Force,
    pub skew: V3<f64>,
}

impl Composite {
    pub(crate) const ZERO: Self =
        Self { inertia: SymBody::ZERO, rate: SymBody::ZERO, momentum: Force::ZERO, force: Force::ZERO, skew: V3::ZERO };

    #[inline(always)]
    fn moved_to_parent<const MODIFIED: bool, const SPIN: bool>(&self, s: &Step<f64>) -> Self {
        Self {
            inertia: self.inertia.moved_to_parent::<MODIFIED>(&Consts::F64, s),
            rate: self.rate.moved_to_parent::<MODIFIED>(&Consts::F64, s),
            momentum: self.momentum.to_parent::<MODIFIED>(s),
            force: self.force.to_parent::<MODIFIED>(s),
            skew: if SPIN { s.rot::<MODIFIED>(self.skew) } else { V3::ZERO },
        }
    }
}

/// The recursion in passes with short loop bodies (few live values): poses, forward (motion,
/// body terms), backward (composites, τ), per-joint vectors in the base frame. Each pass is
/// its own function (`inline(never)`), so that each gets its own register allocation.
#[inline(never)]
fn passes<const MODIFIED: bool, const SPIN: bool>(
    ws: &mut DerivativesWorkspace,
    qd: &[f64],
    qdd: &[f64],
    motors: Motors,
    gravity: V3<f64>,
) {
    poses::<MODIFIED>(ws);
    forward::<MODIFIED, SPIN>(ws, qd, qdd, motors, gravity);
    backward::<MODIFIED, SPIN>(ws, motors);
    joint_vectors::<SPIN>(ws);
}

/// Base-frame pose of every joint frame ({i−1} standard, {i} modified), the DH rotation
/// applied to the parent's axes as two plane rotations.
#[inline(never)]
fn poses<const MODIFIED: bool>(ws: &mut DerivativesWorkspace) {
    let n = ws.dof();
    let steps = &ws.dynamics.steps[..n];
    let (joint_rot, joint_org) = (&mut ws.joint_rot[..n], &mut ws.joint_org[..n]);
    let (mut rot, mut org) = (M3::IDENTITY, V3::ZERO);
    for i in 0..n {
        let s = &steps[i];
        let (x, y, z) = (rot.x, rot.y, rot.z);
        let rot_i = if MODIFIED {
            // R·Rx(α)·Rz(θ)
            let (y1, z1) = (y * s.ca + z * s.sa, z * s.ca - y * s.sa);
            M3 { x: x * s.ct + y1 * s.st, y: y1 * s.ct - x * s.st, z: z1 }
        } else {
            // R·Rz(θ)·Rx(α)
            let t = y * s.ct - x * s.st;
            M3 { x: x * s.ct + y * s.st, y: t * s.ca + z * s.sa, z: z * s.ca - t * s.sa }
        };
        let org_i = if MODIFIED { org + rot.mul(s.r) } else { org + rot_i.mul(s.r) };
        (joint_rot[i], joint_org[i]) = if MODIFIED { (rot_i, org_i) } else { (rot, org) };
        (rot, org) = (rot_i, org_i);
    }
}

/// Forward pass: link i − 1's motion in joint i's frame, link i's motion in {i}, and body i's
/// momentum, net force and inertia rate (with the full model's rotor terms) in {i}.
#[inline(never)]
fn forward<const MODIFIED: bool, const SPIN: bool>(
    ws: &mut DerivativesWorkspace,
    qd: &[f64],
    qdd: &[f64],
    motors: Motors,
    gravity: V3<f64>,
) {
    let n = ws.dof();
    let DerivativesWorkspace {
        dynamics, momentum, body_force, inertia_rate: rate, rotor_skew, parent_motion, tau, ..
    } = ws;
    let bodies = &dynamics.bodies(motors)[..n];
    let (joints, steps) = (&dynamics.joints[..n], &dynamics.steps[..n]);
    let (qd, qdd, tau) = (&qd[..n], &qdd[..n], &mut tau[..n]);
    let (momentum, body_force, rate) = (&mut momentum[..n], &mut body_force[..n], &mut rate[..n]);
    let (rotor_skew, parent_motion) = (&mut rotor_skew[..n], &mut parent_motion[..n]);
    // link i − 1's spatial velocity (w, nu) and acceleration (dw, al) at the origin of its
    // frame, in its frame
    let (mut w, mut nu, mut dw, mut al) = (V3::ZERO, V3::ZERO, V3::ZERO, gravity);
    for i in 0..n {
        let (s, j, b) = (&steps[i], &joints[i], &bodies[i]);
        let (bh, bi) = (V3::from_dvec3(b.h), M3::from_dmat3(&b.i_o));
        let (v, a) = (qd[i], qdd[i]);
        let r = s.r;
        // link i − 1's motion in joint i's frame: {i−1} (standard), {i} (modified)
        let (jw, jnu, jdw, jal) = if MODIFIED {
            (
                s.rot_t::<true>(w),
                s.rot_t::<true>(nu + w.cross(r)),
                s.rot_t::<true>(dw),
                s.rot_t::<true>(al + dw.cross(r)),
            )
        } else {
            (w, nu, dw, al)
        };
        parent_motion[i] = [jw, jnu, jdw, jal];
        // link i: v_i = v_{i−1} + S·q̇, a_i = a_{i−1} + S·q̈ + Ψ̇·q̇ (Ψ̇ = v_{i−1} × S)
        let (bw, bnu, bdw, bal) = if j.revolute {
            (
                V3::new(jw.x, jw.y, jw.z + v),
                jnu,
                V3::new(jdw.x + jw.y * v, jdw.y - jw.x * v, jdw.z + a),
                V3::new(jal.x + jnu.y * v, jal.y - jnu.x * v, jal.z),
            )
        } else {
            (jw, V3::new(jnu.x, jnu.y, jnu.z + v), jdw, V3::new(jal.x + jw.y * v, jal.y - jw.x * v, jal.z + a))
        };
        // in link i's own frame {i}
        if MODIFIED {
            (w, nu, dw, al) = (bw, bnu, bdw, bal);
        } else {
            w = s.rot_t::<false>(bw);
            dw = s.rot_t::<false>(bdw);
            nu = s.rot_t::<false>(bnu) + w.cross(r);
            al = s.rot_t::<false>(bal) + dw.cross(r);
        }
        // momentum, net force and inertia rate of body i in {i}
        let p = Force { n: bi.mul(w) + bh.cross(nu), f: nu * b.m + w.cross(bh) };
        let mut f = Force {
            n: bi.mul(dw) + bh.cross(al) + w.cross(p.n) + nu.cross(p.f),
            f: al * b.m + dw.cross(bh) + w.cross(p.f),
        };
        rate[i] = inertia_rate((b.m, bh, &bi), w, nu);
        momentum[i] = p;
        if SPIN {
            let mut e = V3::ZERO;
            if i + 1 < n && joints[i + 1].rotor_coupled {
                // rotor i + 1 on link i (the RNEA's spin terms)
                let jn = &joints[i + 1];
                let z = jn.rotor_axis;
                let (vn, an) = (qd[i + 1], qdd[i + 1]);
                let g = jn.gear * jn.jm;
                f.n += (z * an + w.cross(z) * vn) * g;
                tau[i + 1] += g * dot3(z, dw);
                e = z * (-g * vn);
            }
            rotor_skew[i] = e;
        }
        body_force[i] = f;
    }
}

/// Backward pass: the composites of subtree i in joint i's frame, and τ_i = Sᵀ·F_i.
#[inline(never)]
fn backward<const MODIFIED: bool, const SPIN: bool>(ws: &mut DerivativesWorkspace, motors: Motors) {
    let n = ws.dof();
    let DerivativesWorkspace { dynamics, momentum, body_force, inertia_rate: rate, rotor_skew, composite, tau, .. } =
        ws;
    let bodies = &dynamics.bodies(motors)[..n];
    let (joints, steps) = (&dynamics.joints[..n], &dynamics.steps[..n]);
    let (momentum, body_force, rate, rotor_skew) = (&momentum[..n], &body_force[..n], &rate[..n], &rotor_skew[..n]);
    let (composite, tau) = (&mut composite[..n], &mut tau[..n]);
    let mut child = Composite::ZERO; // subtree i + 1 in {i}
    for i in (0..n).rev() {
        let s = &steps[i];
        let own = Composite {
            inertia: SymBody::sum((), &bodies[i], &child.inertia),
            rate: SymBody { m: rate[i].m + child.rate.m, h: rate[i].h + child.rate.h, i: rate[i].i.add(&child.rate.i) },
            momentum: momentum[i].add(child.momentum),
            force: body_force[i].add(child.force),
            skew: if SPIN { rotor_skew[i] + child.skew } else { V3::ZERO },
        };
        // joint i's frame: {i} (modified), {i−1} (standard)
        let c = if MODIFIED {
            if i > 0 {
                child = own.moved_to_parent::<true, SPIN>(s);
            }
            own
        } else {
            child = own.moved_to_parent::<false, SPIN>(s);
            child
        };
        tau[i] += if joints[i].revolute { c.force.n.z } else { c.force.f.z };
        composite[i] = c;
    }
}

/// Per joint, independently: Ψ̇, Ψ̈, the row vectors u, w and the column vectors of the upper
/// triangles in joint i's frame (where S = e_z), moved to the base frame.
#[inline(never)]
fn joint_vectors<const SPIN: bool>(ws: &mut DerivativesWorkspace) {
    let n = ws.dof();
    let DerivativesWorkspace {
        dynamics,
        parent_motion,
        composite,
        joint_rot,
        joint_org,
        axis_b,
        col_lower,
        col_q,
        col_qd,
        rows,
        ..
    } = ws;
    let joints = &dynamics.joints[..n];
    let (parent_motion, composite) = (&parent_motion[..n], &composite[..n]);
    let (joint_rot, joint_org) = (&joint_rot[..n], &joint_org[..n]);
    let (axis_b, col_lower) = (&mut axis_b[..n], &mut col_lower[..n]);
    let (col_q, col_qd, rows) = (&mut col_q[..n], &mut col_qd[..n], &mut rows[..n]);
    for i in 0..n {
        let j = &joints[i];
        let [jw, jnu, jdw, jal] = parent_motion[i];
        let c = &composite[i];
        let (ic, id, p, f) = (&c.inertia, &c.rate, c.momentum, c.force);
        let (r, o) = (&joint_rot[i], joint_org[i]);
        let z = r.z;
        // in joint i's frame S = e_z: Ψ̇ = v_{i−1} × S, Ψ̈ = a_{i−1} × S + v_{i−1} × Ψ̇,
        // u = 2·Bᶜᵀ·S = İᶜ·S − S ×* p, w = Iᶜ·S, y_q = 2·Bᶜ·Ψ̇ + Iᶜ·Ψ̈ + S ×* F,
        // y_q̇ = 2·Bᶜ·S + 2·Iᶜ·Ψ̇ (2·Bᶜ·x = İᶜ·x + x ×* p); vectors whose z components vanish
        // are kept as (x, y) pairs (the products with their zeros are not formed)
        let (axis, pd_b, pdd_b, mut u, mut w, mut yq, mut yqd);
        if j.revolute {
            let (a, b) = (jw.y, -jw.x); // Ψ̇ angular: ω × e_z
            let (cx, cy) = (jnu.y, -jnu.x); // Ψ̇ linear: ν × e_z
            let pd_w = V3::new(a, b, 0.0);
            let pd_v = V3::new(cx, cy, 0.0);
            let pdd = Motion { w: cross_z(jdw) + jw.cross(pd_w), v: cross_z(jal) + jw.cross(pd_v) + jnu.cross(pd_w) };
            // İᶜ·Ψ̇ + Ψ̇ ×* p (massless İᶜ), Iᶜ·Ψ̇
            let bpd = Force {
                n: sym_mul_xy(&id.i, a, b) + cross_xy(id.h, cx, cy) + xy_cross(a, b, p.n) + xy_cross(cx, cy, p.f),
                f: xy_cross(a, b, p.f) - cross_xy(id.h, a, b),
            };
            let ipd =
                Force { n: sym_mul_xy(&ic.i, a, b) + cross_xy(ic.h, cx, cy), f: pd_v * ic.m - cross_xy(ic.h, a, b) };
            let ipdd = inertia_mul(ic, pdd);
            let ids_n = id.i_z();
            let (sp_n, sf_n, sf_f) = (z_cross(p.n), z_cross(f.n), z_cross(f.f));
            // f parts with zero z: İᶜ·S → e_z × ḣ, S ×* p → e_z × p_f, Iᶜ·S → e_z × h
            let (ufx, ufy) = (p.f.y - id.h.y, id.h.x - p.f.x);
            let (wfx, wfy) = (-ic.h.y, ic.h.x);
            u = Force { n: ids_n - sp_n, f: V3::new(ufx, ufy, 0.0) };
            w = Force { n: ic.i_z(), f: V3::new(wfx, wfy, 0.0) };
            yq = Force { n: bpd.n + ipdd.n + sf_n, f: bpd.f + ipdd.f + sf_f };
            let ids_f = z_cross(id.h);
            yqd = Force { n: ids_n + sp_n + ipd.n * 2.0, f: ids_f + z_cross(p.f) + ipd.f * 2.0 };
            let l = o.cross(z);
            axis = [z.x, z.y, z.z, l.x, l.y, l.z];
            // to the base frame
            let pw = rot_xy(r, a, b);
            let pv = rot_xy(r, cx, cy) + o.cross(pw);
            pd_b = [pw.x, pw.y, pw.z, pv.x, pv.y, pv.z];
            pdd_b = pdd.to_base(r, o);
            if SPIN {
                // the skew operator [e]× of the subtree's rotors (angular block of 2·Bᶜ)
                let e = c.skew;
                u.n += z_cross(e);
                yq.n += e.cross(pd_w);
                yqd.n += cross_z(e);
            }
        } else {
            let (cx, cy) = (jw.y, -jw.x); // Ψ̇ = (0, ω × e_z)
            let pd_v = V3::new(cx, cy, 0.0);
            let pdd_v = cross_z(jdw) + jw.cross(pd_v);
            // İᶜ·Ψ̇ + Ψ̇ ×* p, Iᶜ·Ψ̇, Iᶜ·Ψ̈ with Ψ̇, Ψ̈ purely linear
            let bpd = Force { n: cross_xy(id.h, cx, cy) + xy_cross(cx, cy, p.f), f: V3::ZERO };
            let ipd = Force { n: cross_xy(ic.h, cx, cy), f: pd_v * ic.m };
            let ipdd = Force { n: ic.h.cross(pdd_v), f: pdd_v * ic.m };
            let sp_n = z_cross(p.f);
            u = Force { n: cross_z(id.h) - sp_n, f: V3::ZERO };
            w = Force { n: cross_z(ic.h), f: V3::new(0.0, 0.0, ic.m) };
            yq = Force { n: bpd.n + ipdd.n + z_cross(f.f), f: ipdd.f };
            yqd = Force { n: cross_z(id.h) + sp_n + ipd.n * 2.0, f: ipd.f * 2.0 };
            axis = [0.0, 0.0, 0.0, z.x, z.y, z.z];
            let pv = rot_xy(r, cx, cy);
            pd_b = [0.0, 0.0, 0.0, pv.x, pv.y, pv.z];
            let pv = r.mul(pdd_v);
            pdd_b = [0.0, 0.0, 0.0, pv.x, pv.y, pv.z];
        }
        if SPIN && j.rotor_coupled {
            // rotor i: its couple G·Jm·q̇·ω_{i−1} × z on link i − 1 and G·Jm·z·ω̇_{i−1} in τ_i
            let g = j.gear * j.jm;
            let rotor = cross_z(jw) * g;
            u.n += rotor;
            w.n.z += g;
            yqd.n += rotor;
        }
        let (ub, wb) = (u.to_base(r, o), w.to_base(r, o));
        axis_b[i] = axis;
        let (mut xq, mut xqd, mut row) = ([0.0; 12], [0.0; 12], [0.0; 12]);
        for k in 0..6 {
            (xq[k], xq[6 + k]) = (pd_b[k], pdd_b[k]);
            (xqd[k], xqd[6 + k]) = (axis[k], 2.0 * pd_b[k]);
            (row[k], row[6 + k]) = (ub[k], wb[k]);
        }
        col_lower[i] = [xq, xqd];
        rows[i] = row;
        col_q[i] = yq.to_base(r, o);
        col_qd[i] = yqd.to_base(r, o);
    }
}

/// `S·(x, y, 0)` for a symmetric S.
#[inline(always)]
fn sym_mul_xy(s: &Sym<f64>, x: f64, y: f64) -> V3<f64> {
    V3::new(s.xx * x + s.xy * y, s.xy * x + s.yy * y, s.xz * x + s.yz * y)
}

/// `h × (x, y, 0)`.
#[inline(always)]
fn cross_xy(h: V3<f64>, x: f64, y: f64) -> V3<f64> {
    V3::new(-h.z * y, h.z * x, h.x * y - h.y * x)
}

/// `(x, y, 0) × v`.
#[inline(always)]
fn xy_cross(x: f64, y: f64, v: V3<f64>) -> V3<f64> {
    V3::new(y * v.z, -x * v.z, x * v.y - y * v.x)
}

/// `R·(x, y, 0)`.
#[inline(always)]
fn rot_xy(r: &M3<f64>, x: f64, y: f64) -> V3<f64> {
    r.x * x + r.y * y
}

/// The n² entries from the base-frame vectors: column c of ∂τ/∂q is `S_r·y_q,c` above the
/// diagonal and `u_r·Ψ̇_c + w_r·Ψ̈_c` from it down; of ∂τ/∂q̇ `S_r·y_q̇,c` and
/// `u_r·S_c + 2·w_r·Ψ̇_c`. Fixed-size dot products row by row: the row's vectors stay in
/// registers and each column's are read contiguously (the chains are short: a loop
/// vectorised over rows would not pay for its set-up).
#[inline(never)]
fn fill(ws: &mut DerivativesWorkspace) {
    let n = ws.dof();
    let DerivativesWorkspace { axis_b, col_lower, col_q, col_qd, rows, dtau_dq, dtau_dqd, .. } = ws;
    let (axis_b, col_lower, col_q, col_qd, rows) =
        (&axis_b[..n], &col_lower[..n], &col_q[..n], &col_qd[..n], &rows[..n]);
    let (dtau_dq, dtau_dqd) = (&mut dtau_dq[..n * n], &mut dtau_dqd[..n * n]);
    // row r at a time: its vectors stay in registers, the columns' are read contiguously
    for r in 0..n {
        let (row, s) = (&rows[r], &axis_b[r]);
        for c in 0..=r {
            let [xq, xqd] = &col_lower[c];
            dtau_dq[c * n + r] = dot(row, xq);
            dtau_dqd[c * n + r] = dot(row, xqd);
        }
        for c in r + 1..n {
            dtau_dq[c * n + r] = dot(s, &col_q[c]);
            dtau_dqd[c * n + r] = dot(s, &col_qd[c]);
        }
    }
}

/// Dot product in two lanes (even and odd entries), summed at the end.
#[inline(always)]
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let (mut even, mut odd) = (0.0, 0.0);
    for k in (0..N).step_by(2) {
        even += a[k] * b[k];
        odd += a[k + 1] * b[k + 1];
    }
    even + odd
}

#[cfg(test)]
mod tests {
    use linalg::{DMat3, DVec3};

    use crate::spatial::Body;

    use super::*;

    /// 6 × 6 spatial matrices (angular first) to check the structured products.
    type M6 = [[f64; 6]; 6];

    fn cross_mat(a: DVec3) -> [[f64; 3]; 3] {
        [[0.0, -a.z, a.y], [a.z, 0.0, -a.x], [-a.y, a.x, 0.0]]
    }

    fn motion_cross(w: DVec3, v: DVec3) -> M6 {
        let (cw, cv) = (cross_mat(w), cross_mat(v));
        let mut m = [[0.0; 6]; 6];
        for r in 0..3 {
            for c in 0..3 {
                m[r][c] = cw[r][c];
                m[r + 3][c + 3] = cw[r][c];
                m[r + 3][c] = cv[r][c];
            }
        }
        m
    }

    fn force_cross(w: DVec3, v: DVec3) -> M6 {
        // v×* = −(v×)ᵀ
        let m = motion_cross(w, v);
        let mut t = [[0.0; 6]; 6];
        for r in 0..6 {
            for c in 0..6 {
                t[r][c] = -m[c][r];
            }
        }
        t
    }

    fn inertia6(b: &Body) -> M6 {
        let ch = cross_mat(b.h);
        let mut m = [[0.0; 6]; 6];
        for r in 0..3 {
            for c in 0..3 {
                m[r][c] = b.i_o.col(c)[r];
                m[r][c + 3] = ch[r][c];
                m[r + 3][c] = -ch[r][c];
            }
            m[r + 3][r + 3] = b.m;
        }
        m
    }

    fn sym6(s: &SymBody<f64>) -> M6 {
        let i = &s.i;
        let body = Body {
            m: s.m,
            h: s.h.to_dvec3(),
            i_o: DMat3::from_cols(
                DVec3::new(i.xx, i.xy, i.xz),
                DVec3::new(i.xy, i.yy, i.yz),
                DVec3::new(i.xz, i.yz, i.zz),
            ),
        };
        inertia6(&body)
    }

    fn mul(a: &M6, b: &M6) -> M6 {
        let mut m = [[0.0; 6]; 6];
        for r in 0..6 {
            for c in 0..6 {
                m[r][c] = (0..6).map(|k| a[r][k] * b[k][c]).sum();
            }
        }
        m
    }

    #[test]
    fn inertia_rate_is_v_cross_star_i_minus_i_v_cross() {
        let ic = DMat3::from_cols(DVec3::new(0.3, 0.01, 0.02), DVec3::new(0.01, 0.2, 0.0), DVec3::new(0.02, 0.0, 0.4));
        let b = Body::from_com(2.5, DVec3::new(0.1, -0.4, 0.3), ic);
        let (w, nu) = (DVec3::new(0.7, -1.2, 0.4), DVec3::new(-0.3, 0.5, 1.1));
        let i6 = inertia6(&b);
        let a = mul(&force_cross(w, nu), &i6);
        let c = mul(&i6, &motion_cross(w, nu));
        let body = (b.m, V3::from_dvec3(b.h), &M3::from_dmat3(&b.i_o));
        let got = sym6(&inertia_rate(body, V3::from_dvec3(w), V3::from_dvec3(nu)));
        for r in 0..6 {
            for k in 0..6 {
                assert!((got[r][k] - (a[r][k] - c[r][k])).abs() < 1e-14, "({r}, {k})");
            }
        }
        // the structured product of a spatial inertia with a motion vector
        let m = Motion { w: V3::from_dvec3(w), v: V3::from_dvec3(nu) };
        let f = inertia_mul(&SymBody::sum((), &b, &SymBody::ZERO), m);
        let x = [w.x, w.y, w.z, nu.x, nu.y, nu.z];
        let want: Vec<f64> = (0..6).map(|r| (0..6).map(|k| i6[r][k] * x[k]).sum()).collect();
        let got = [f.n.x, f.n.y, f.n.z, f.f.x, f.f.y, f.f.z];
        for r in 0..6 {
            assert!((got[r] - want[r]).abs() < 1e-14);
        }
    }
}
