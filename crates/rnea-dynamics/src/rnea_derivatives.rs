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
use linalg::{DMat3, DVec3, MatRef};

use crate::derivatives_workspace::{Force, Motion};
use crate::spatial::{Body, Step, Sym, SymBody};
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
/// [`DynamicsError::WorkspaceMismatch`] if `ws` was built for another robot size.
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
    let gravity = if opts.gravity { -(robot.base().matrix3.transpose() * robot.gravity()) } else { DVec3::ZERO };
    let spin = opts.motors == Motors::Model && ws.dynamics.any_rotor_coupled;
    match (ws.dynamics.modified, spin) {
        (true, true) => recursion::<true, true>(ws, qd, qdd, opts.motors, gravity),
        (true, false) => recursion::<true, false>(ws, qd, qdd, opts.motors, gravity),
        (false, true) => recursion::<false, true>(ws, qd, qdd, opts.motors, gravity),
        (false, false) => recursion::<false, false>(ws, qd, qdd, opts.motors, gravity),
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
            // the RNEA's branch-free Coulomb term, exactly
            let c = f64::from(u8::from(v > 0.0)) * j.coulomb[0] + f64::from(u8::from(v < 0.0)) * j.coulomb[1];
            t += j.viscous * v + c;
            kink[i] = v == 0.0 && (j.coulomb[0] != 0.0 || j.coulomb[1] != 0.0);
        }
        tau[i] = t;
    }
}

/// `a × e_z`.
#[inline(always)]
fn cross_z(a: DVec3) -> DVec3 {
    DVec3::new(a.y, -a.x, 0.0)
}

/// `e_z × a`.
#[inline(always)]
fn z_cross(a: DVec3) -> DVec3 {
    DVec3::new(-a.y, a.x, 0.0)
}

/// `S·v` for a symmetric S.
#[inline(always)]
fn sym_mul(s: &Sym, v: DVec3) -> DVec3 {
    DVec3::new(
        s.xx * v.x + s.xy * v.y + s.xz * v.z,
        s.xy * v.x + s.yy * v.y + s.yz * v.z,
        s.xz * v.x + s.yz * v.y + s.zz * v.z,
    )
}

/// A spatial inertia (or inertia rate, m = 0) times a motion vector: `(I·ω + h × ν, m·ν − h × ω)`.
#[inline(always)]
fn inertia_mul(c: &SymBody, m: Motion) -> Force {
    Force { n: sym_mul(&c.i, m.w) + c.h.cross(m.v), f: m.v * c.m - c.h.cross(m.w) }
}

#[inline(always)]
fn sym_add(a: &SymBody, b: &SymBody) -> SymBody {
    let (x, y) = (&a.i, &b.i);
    SymBody {
        m: a.m + b.m,
        h: a.h + b.h,
        i: Sym { xx: x.xx + y.xx, yy: x.yy + y.yy, zz: x.zz + y.zz, xy: x.xy + y.xy, xz: x.xz + y.xz, yz: x.yz + y.yz },
    }
}

/// The rate of a body's spatial inertia moving with velocity (ω, ν) (about the frame's
/// origin, in its axes): `v ×* I − I·v×` = (m = 0, ḣ = m·ν + ω × h,
/// İ_O = [ω]×·I_O − I_O·[ω]× + 2(h·ν)·1 − ν·hᵀ − h·νᵀ).
#[inline(always)]
fn inertia_rate(b: &Body, w: DVec3, nu: DVec3) -> SymBody {
    let i = &b.i_o;
    let (cx, cy, cz) = (w.cross(i.x_axis), w.cross(i.y_axis), w.cross(i.z_axis)); // [ω]×·I by columns
    let h = b.h;
    let s = 2.0 * h.dot(nu);
    SymBody {
        m: 0.0,
        h: nu * b.m + w.cross(h),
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
    #[inline(always)]
    fn cross_f(self, f: Force) -> Force {
        Force { n: self.w.cross(f.n) + self.v.cross(f.f), f: self.w.cross(f.f) }
    }
    /// Joint frame → base frame (rotation `r`, origin `o`); linear part at the base origin.
    #[inline(always)]
    fn to_base(self, r: &DMat3, o: DVec3) -> [f64; 6] {
        let w = *r * self.w;
        let v = *r * self.v + o.cross(w);
        [w.x, w.y, w.z, v.x, v.y, v.z]
    }
}

impl Force {
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self { n: self.n + o.n, f: self.f + o.f }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self { n: self.n - o.n, f: self.f - o.f }
    }
    #[inline(always)]
    fn to_parent<const MODIFIED: bool>(self, s: &Step) -> Self {
        let (f, n) = s.wrench_to_parent::<MODIFIED>(self.f, self.n);
        Self { n, f }
    }
    /// Joint frame → base frame; moment about the base origin.
    #[inline(always)]
    fn to_base(self, r: &DMat3, o: DVec3) -> [f64; 6] {
        let f = *r * self.f;
        let n = *r * self.n + o.cross(f);
        [n.x, n.y, n.z, f.x, f.y, f.z]
    }
}

/// The composites of one subtree in one frame.
#[derive(Clone, Copy)]
struct Composite {
    inertia: SymBody,
    rate: SymBody,
    momentum: Force,
    force: Force,
    skew: DVec3,
}

impl Composite {
    const ZERO: Self = Self {
        inertia: SymBody::ZERO,
        rate: SymBody::ZERO,
        momentum: Force { n: DVec3::ZERO, f: DVec3::ZERO },
        force: Force { n: DVec3::ZERO, f: DVec3::ZERO },
        skew: DVec3::ZERO,
    };

    #[inline(always)]
    fn to_parent<const MODIFIED: bool, const SPIN: bool>(&self, s: &Step) -> Self {
        Self {
            inertia: self.inertia.moved_to_parent::<MODIFIED>(s),
            rate: self.rate.moved_to_parent::<MODIFIED>(s),
            momentum: self.momentum.to_parent::<MODIFIED>(s),
            force: self.force.to_parent::<MODIFIED>(s),
            skew: if SPIN { s.rot::<MODIFIED>(self.skew) } else { DVec3::ZERO },
        }
    }
}

/// Forward pass (velocities, accelerations, Ψ̇, Ψ̈, per-body momentum, force, inertia rate,
/// base-frame poses of the joint frames) and backward pass (composites, τ, and the base-frame
/// vectors of the entries).
#[inline(never)]
fn recursion<const MODIFIED: bool, const SPIN: bool>(
    ws: &mut DerivativesWorkspace,
    qd: &[f64],
    qdd: &[f64],
    motors: Motors,
    gravity: DVec3,
) {
    let n = ws.dof();
    let DerivativesWorkspace {
        dynamics,
        momentum,
        body_force,
        inertia_rate: rate,
        rotor_skew,
        parent_w,
        psi_d,
        psi_dd,
        joint_rot,
        joint_org,
        axis_b,
        psi_d_b,
        psi_dd_b,
        row_u,
        row_w,
        col_q,
        col_qd,
        tau,
        ..
    } = ws;
    let bodies = &dynamics.bodies(motors)[..n];
    let (joints, steps) = (&dynamics.joints[..n], &dynamics.steps[..n]);
    let (qd, qdd, tau) = (&qd[..n], &qdd[..n], &mut tau[..n]);

    // forward pass: link i − 1's spatial velocity (w, nu) and acceleration (dw, al) at the
    // origin of its frame, in its frame; the pose (rot, org) of that frame in the base frame
    let (mut w, mut nu, mut dw, mut al) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, gravity);
    let (mut rot, mut org) = (DMat3::IDENTITY, DVec3::ZERO);
    for i in 0..n {
        let (s, j, b) = (&steps[i], &joints[i], &bodies[i]);
        let (v, a) = (qd[i], qdd[i]);
        let r = s.r;
        // link i's frame in the base frame
        let rot_i = rot
            * DMat3::from_cols(s.rot::<MODIFIED>(DVec3::X), s.rot::<MODIFIED>(DVec3::Y), s.rot::<MODIFIED>(DVec3::Z));
        let org_i = if MODIFIED { org + rot * r } else { org + rot_i * r };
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
        (joint_rot[i], joint_org[i]) = if MODIFIED { (rot_i, org_i) } else { (rot, org) };
        parent_w[i] = jw;
        // Ψ̇ = v_{i−1} × S, Ψ̈ = a_{i−1} × S + v_{i−1} × Ψ̇; link i's motion in joint i's frame
        let (pd, pdd, bw, bnu, bdw, bal);
        if j.revolute {
            pd = Motion { w: cross_z(jw), v: cross_z(jnu) };
            pdd = Motion { w: cross_z(jdw) + jw.cross(pd.w), v: cross_z(jal) + jw.cross(pd.v) + jnu.cross(pd.w) };
            (bw, bnu) = (DVec3::new(jw.x, jw.y, jw.z + v), jnu);
            (bdw, bal) = (DVec3::new(jdw.x, jdw.y, jdw.z + a) + pd.w * v, jal + pd.v * v);
        } else {
            pd = Motion { w: DVec3::ZERO, v: cross_z(jw) };
            pdd = Motion { w: DVec3::ZERO, v: cross_z(jdw) + jw.cross(pd.v) };
            (bw, bnu) = (jw, DVec3::new(jnu.x, jnu.y, jnu.z + v));
            (bdw, bal) = (jdw, DVec3::new(jal.x, jal.y, jal.z + a) + pd.v * v);
        }
        (psi_d[i], psi_dd[i]) = (pd, pdd);
        // link i's motion in its own frame {i}
        if MODIFIED {
            (w, nu, dw, al) = (bw, bnu, bdw, bal);
        } else {
            w = s.rot_t::<false>(bw);
            dw = s.rot_t::<false>(bdw);
            nu = s.rot_t::<false>(bnu) + w.cross(r);
            al = s.rot_t::<false>(bal) + dw.cross(r);
        }
        (rot, org) = (rot_i, org_i);
        // momentum, net force and inertia rate of body i in {i}
        let p = Force { n: b.i_o * w + b.h.cross(nu), f: nu * b.m + w.cross(b.h) };
        let mut f = Force {
            n: b.i_o * dw + b.h.cross(al) + w.cross(p.n) + nu.cross(p.f),
            f: al * b.m + dw.cross(b.h) + w.cross(p.f),
        };
        rate[i] = inertia_rate(b, w, nu);
        momentum[i] = p;
        if SPIN {
            let mut e = DVec3::ZERO;
            if i + 1 < n && joints[i + 1].rotor_coupled {
                // rotor i + 1 on link i (the RNEA's spin terms)
                let jn = &joints[i + 1];
                let z = jn.rotor_axis;
                let (vn, an) = (qd[i + 1], qdd[i + 1]);
                let g = jn.gear * jn.jm;
                f.n += (z * an + w.cross(z) * vn) * g;
                tau[i + 1] += g * z.dot(dw);
                e = z * (-g * vn);
            }
            rotor_skew[i] = e;
        }
        body_force[i] = f;
    }

    // backward pass: composites of subtree i in joint i's frame
    let mut child = Composite::ZERO; // subtree i + 1 in {i}
    for i in (0..n).rev() {
        let s = &steps[i];
        let j = &joints[i];
        let own = Composite {
            inertia: SymBody::sum(&bodies[i], &child.inertia),
            rate: sym_add(&rate[i], &child.rate),
            momentum: momentum[i].add(child.momentum),
            force: body_force[i].add(child.force),
            skew: if SPIN { rotor_skew[i] + child.skew } else { DVec3::ZERO },
        };
        let c = if MODIFIED {
            if i > 0 {
                child = own.to_parent::<true, SPIN>(s);
            }
            own
        } else {
            child = own.to_parent::<false, SPIN>(s);
            child
        };
        let (pd, pdd) = (psi_d[i], psi_dd[i]);
        let (ic, id, p, f, e) = (&c.inertia, &c.rate, c.momentum, c.force, c.skew);
        // rotor i's couple on link i − 1 and its term in τ_i (full model)
        let g = if SPIN && j.rotor_coupled { j.gear * j.jm } else { 0.0 };
        let rotor = if SPIN { cross_z(parent_w[i]) * g } else { DVec3::ZERO };
        // I·S, İ·S, S ×* p, S ×* F in joint i's frame (S = e_z angular or linear)
        let (is, ids, sp, sf, tau_i);
        if j.revolute {
            is = Force { n: ic.i_z(), f: z_cross(ic.h) };
            ids = Force { n: id.i_z(), f: z_cross(id.h) };
            sp = Force { n: z_cross(p.n), f: z_cross(p.f) };
            sf = Force { n: z_cross(f.n), f: z_cross(f.f) };
            tau_i = f.n.z;
        } else {
            is = Force { n: cross_z(ic.h), f: DVec3::new(0.0, 0.0, ic.m) };
            ids = Force { n: cross_z(id.h), f: DVec3::ZERO };
            sp = Force { n: z_cross(p.f), f: DVec3::ZERO };
            sf = Force { n: z_cross(f.f), f: DVec3::ZERO };
            tau_i = f.f.z;
        }
        tau[i] += tau_i;
        let mut u = ids.sub(sp);
        let mut wv = is;
        let mut yq = inertia_mul(id, pd).add(pd.cross_f(p)).add(inertia_mul(ic, pdd)).add(sf);
        let i_pd = inertia_mul(ic, pd);
        let mut yqd = ids.add(sp).add(Force { n: i_pd.n * 2.0, f: i_pd.f * 2.0 });
        if SPIN {
            if j.revolute {
                u.n += z_cross(e);
                yq.n += e.cross(pd.w);
                yqd.n += cross_z(e);
            }
            u.n += rotor;
            wv.n.z += g;
            yqd.n += rotor;
        }
        // to the base frame
        let (r, o) = (&joint_rot[i], joint_org[i]);
        let z = r.z_axis;
        axis_b[i] = if j.revolute {
            let l = o.cross(z);
            [z.x, z.y, z.z, l.x, l.y, l.z]
        } else {
            [0.0, 0.0, 0.0, z.x, z.y, z.z]
        };
        psi_d_b[i] = pd.to_base(r, o);
        psi_dd_b[i] = pdd.to_base(r, o);
        row_u[i] = u.to_base(r, o);
        row_w[i] = wv.to_base(r, o);
        col_q[i] = yq.to_base(r, o);
        col_qd[i] = yqd.to_base(r, o);
    }
}

#[inline(always)]
fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) + (a[3] * b[3] + a[4] * b[4] + a[5] * b[5])
}

/// The n² entries from the base-frame vectors.
fn fill(ws: &mut DerivativesWorkspace) {
    let n = ws.dof();
    let DerivativesWorkspace { axis_b, psi_d_b, psi_dd_b, row_u, row_w, col_q, col_qd, dtau_dq, dtau_dqd, .. } = ws;
    let (axis, pd, pdd) = (&axis_b[..n], &psi_d_b[..n], &psi_dd_b[..n]);
    let (u, w, yq, yqd) = (&row_u[..n], &row_w[..n], &col_q[..n], &col_qd[..n]);
    for c in 0..n {
        let (dq, dqd) = (&mut dtau_dq[c * n..(c + 1) * n], &mut dtau_dqd[c * n..(c + 1) * n]);
        for r in 0..c {
            dq[r] = dot6(&axis[r], &yq[c]);
            dqd[r] = dot6(&axis[r], &yqd[c]);
        }
        let pd2 = pd[c].map(|x| 2.0 * x);
        for r in c..n {
            dq[r] = dot6(&u[r], &pd[c]) + dot6(&w[r], &pdd[c]);
            dqd[r] = dot6(&u[r], &axis[c]) + dot6(&w[r], &pd2);
        }
    }
}

#[cfg(test)]
mod tests {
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

    fn sym6(s: &SymBody) -> M6 {
        let i = &s.i;
        let body = Body {
            m: s.m,
            h: s.h,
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
        let got = sym6(&inertia_rate(&b, w, nu));
        for r in 0..6 {
            for k in 0..6 {
                assert!((got[r][k] - (a[r][k] - c[r][k])).abs() < 1e-14, "({r}, {k})");
            }
        }
        // the structured product of a spatial inertia with a motion vector
        let m = Motion { w, v: nu };
        let f = inertia_mul(&SymBody::sum(&b, &SymBody::ZERO), m);
        let x = [w.x, w.y, w.z, nu.x, nu.y, nu.z];
        let want: Vec<f64> = (0..6).map(|r| (0..6).map(|k| i6[r][k] * x[k]).sum()).collect();
        let got = [f.n.x, f.n.y, f.n.z, f.f.x, f.f.y, f.f.z];
        for r in 0..6 {
            assert!((got[r] - want[r]).abs() < 1e-14);
        }
    }
}
