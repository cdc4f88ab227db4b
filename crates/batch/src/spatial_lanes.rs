//! Lane-wise rigid-body bookkeeping of the CRBA and ABA kernels (`crba_lanes.rs`,
//! `aba_lanes.rs`): `rnea_dynamics`'s spatial layer one configuration per lane, in the scalar
//! code's operation order with `a·b ± c` fused into one multiply-add (`V::mul_add`; the
//! one-lane `Scalar` does not fuse, so there the order alone differs): DH steps applied to
//! vectors and 3 × 3 matrices as plane rotations, `Rx(α)` of α = 0, ±π/2 as a swap
//! ([`Twist`]), symmetric inertias as six entries, the parallel-axis shift, and the
//! per-joint constants (link bodies with their rotors) built as
//! `rnea_dynamics::DynamicsWorkspace::new` builds them, so that the kernels reproduce the
//! scalar kernels' results to rounding (1e-14 relative).
//!
//! Notation as in `rnea_dynamics`' `spatial.rs`: `R_i` is the rotation of frame {i} relative
//! to {i−1} (standard: `Rz(θ)·Rx(α)`, modified: `Rx(α)·Rz(θ)`), `rot` maps {i} → {i−1}.

use dh_model::{Convention, Robot, RotorModel};
use linalg::{DMat3, DVec3};
use pulp::Simd;

use crate::lanes::{M3, Twist, V, V3};

/// Mass properties of a body about the origin of the frame they are given in (the scalar
/// kernels' `Body`): mass m (kg), first moment h = m·c (kg·m), inertia about the origin
/// (kg·m²).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Body {
    pub m: f64,
    pub h: DVec3,
    pub i_o: DMat3,
}

impl Body {
    /// Mass `m`, centre of mass `c`, inertia `i_c` about the centre of mass.
    pub(crate) fn from_com(m: f64, c: DVec3, i_c: DMat3) -> Self {
        Self { m, h: c * m, i_o: i_c + (DMat3::from_diagonal(DVec3::splat(c.dot(c))) - outer_s(c, c)) * m }
    }

    /// A point mass `m` at `p`.
    pub(crate) fn point(m: f64, p: DVec3) -> Self {
        Self::from_com(m, p, DMat3::ZERO)
    }

    pub(crate) fn add(&self, o: &Self) -> Self {
        Self { m: self.m + o.m, h: self.h + o.h, i_o: self.i_o + o.i_o }
    }
}

/// `a·bᵀ` of two constant vectors.
fn outer_s(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Whether rotor i (0-based) is coupled in Siciliano's full rotor model: a rotor inertia on a
/// moving link (joint 2 onwards).
pub(crate) fn rotor_coupled(robot: &Robot, i: usize) -> bool {
    robot.rotor_model() == RotorModel::Full && i > 0 && robot.joints()[i].drive().motor_inertia > 0.0
}

/// Spin axis of rotor i in the frame of the link carrying it (link i − 1): standard
/// (0, 0, 1), modified (0, −sin α_i, cos α_i).
pub(crate) fn rotor_axis(robot: &Robot, i: usize) -> DVec3 {
    let j = &robot.joints()[i];
    if robot.convention() == Convention::Modified { DVec3::new(0.0, -j.sin_alpha(), j.cos_alpha()) } else { DVec3::Z }
}

/// Link i in frame {i} about its origin: the rigid link (`with_rotors = false`), or with the
/// rotors it carries (`true`): rotor i + 1's mass at the origin of {i} (standard) or at
/// (a_{i+1}, 0, 0) (modified), and a coupled full-model rotor's inertia Jm·z_m·z_mᵀ.
pub(crate) fn link_bodies(robot: &Robot, with_rotors: bool) -> Vec<Body> {
    let modified = robot.convention() == Convention::Modified;
    let mut b: Vec<Body> =
        robot.joints().iter().map(|j| Body::from_com(j.link().mass, j.link().com, j.link().inertia)).collect();
    if with_rotors {
        for (i, j) in robot.joints().iter().enumerate().skip(1) {
            let p = if modified { DVec3::new(j.a(), 0.0, 0.0) } else { DVec3::ZERO };
            let mut r = Body::point(j.drive().motor_mass, p);
            if rotor_coupled(robot, i) {
                let z = rotor_axis(robot, i);
                r.i_o += outer_s(z, z) * j.drive().motor_inertia;
            }
            b[i - 1] = b[i - 1].add(&r);
        }
    }
    b
}

/// glam's `DVec3::dot`, lane-wise: `(x·x′ + y·y′) + z·z′` (fused: `z·z′ + (y·y′ + x·x′)`).
#[inline(always)]
pub(crate) fn dot<S: Simd>(a: V3<S>, b: V3<S>) -> V<S> {
    a.z.mul_add(b.z, a.y.mul_add(b.y, a.x * b.x))
}

/// `acc + a × b`, fused: `acc.x + (a.y·b.z − a.z·b.y)` as `a.y·b.z + (acc.x − a.z·b.y)`.
#[inline(always)]
pub(crate) fn cross_add<S: Simd>(a: V3<S>, b: V3<S>, acc: V3<S>) -> V3<S> {
    V3::new(
        a.y.mul_add(b.z, (-a.z).mul_add(b.y, acc.x)),
        a.z.mul_add(b.x, (-a.x).mul_add(b.z, acc.y)),
        a.x.mul_add(b.y, (-a.y).mul_add(b.x, acc.z)),
    )
}

/// `acc − a·b` per component, fused.
#[inline(always)]
pub(crate) fn sub_mul<S: Simd>(a: V3<S>, b: V<S>, acc: V3<S>) -> V3<S> {
    V3::new((-a.x).mul_add(b, acc.x), (-a.y).mul_add(b, acc.y), (-a.z).mul_add(b, acc.z))
}

/// `m − u·vᵀ`, fused.
#[inline(always)]
pub(crate) fn m_sub_outer<S: Simd>(m: &M3<S>, u: V3<S>, v: V3<S>) -> M3<S> {
    M3 { x: sub_mul(u, v.x, m.x), y: sub_mul(u, v.y, m.y), z: sub_mul(u, v.z, m.z) }
}

/// glam's `DMat3 − DMat3`.
#[inline(always)]
pub(crate) fn m_sub<S: Simd>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    M3 { x: a.x - b.x, y: a.y - b.y, z: a.z - b.z }
}

/// The transpose.
#[inline(always)]
pub(crate) fn m_t<S: Simd>(a: &M3<S>) -> M3<S> {
    M3 { x: V3::new(a.x.x, a.y.x, a.z.x), y: V3::new(a.x.y, a.y.y, a.z.y), z: V3::new(a.x.z, a.y.z, a.z.z) }
}

/// `b·[p]×`: glam's `DMat3 * DMat3` (every column of `[p]×` through `b`) with the zero entries of `[p]×` left out (the same values: a
/// product with an exact zero adds nothing but, at most, the sign of a zero).
#[inline(always)]
pub(crate) fn m_mul_skew<S: Simd>(b: &M3<S>, p: V3<S>) -> M3<S> {
    M3 {
        x: b.y.scale_sub(p.z, b.z.scale(p.y)),
        y: b.z.scale_sub(p.x, b.x.scale(p.z)),
        z: b.x.scale_sub(p.y, b.y.scale(p.x)),
    }
}

/// The cross-product matrix `[p]×`.
#[inline(always)]
pub(crate) fn skew<S: Simd>(zero: V<S>, p: V3<S>) -> M3<S> {
    M3 { x: V3::new(zero, p.z, -p.y), y: V3::new(-p.z, zero, p.x), z: V3::new(p.y, -p.x, zero) }
}

/// The six entries of a symmetric matrix per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sym<S: Simd> {
    pub xx: V<S>,
    pub yy: V<S>,
    pub zz: V<S>,
    pub xy: V<S>,
    pub xz: V<S>,
    pub yz: V<S>,
}

impl<S: Simd> Sym<S> {
    /// A constant symmetric matrix's upper triangle.
    #[inline(always)]
    pub(crate) fn splat(s: S, m: &DMat3) -> Self {
        Self {
            xx: V::splat(s, m.x_axis.x),
            yy: V::splat(s, m.y_axis.y),
            zz: V::splat(s, m.z_axis.z),
            xy: V::splat(s, m.y_axis.x),
            xz: V::splat(s, m.z_axis.x),
            yz: V::splat(s, m.z_axis.y),
        }
    }

    /// `self + o`.
    #[inline(always)]
    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            xx: self.xx + o.xx,
            yy: self.yy + o.yy,
            zz: self.zz + o.zz,
            xy: self.xy + o.xy,
            xz: self.xz + o.xz,
            yz: self.yz + o.yz,
        }
    }

    /// `self + m·1`.
    #[inline(always)]
    pub(crate) fn add_diag(&self, m: V<S>) -> Self {
        Self { xx: self.xx + m, yy: self.yy + m, zz: self.zz + m, ..*self }
    }

    /// The third column `S·e_z`.
    #[inline(always)]
    pub(crate) fn z(&self) -> V3<S> {
        V3::new(self.xz, self.yz, self.zz)
    }

    /// `S − u·vᵀ` (its upper triangle: `u·vᵀ` symmetric, as `u·(u/D)ᵀ`), fused.
    #[inline(always)]
    pub(crate) fn sub_outer(&self, u: V3<S>, v: V3<S>) -> Self {
        Self {
            xx: (-u.x).mul_add(v.x, self.xx),
            yy: (-u.y).mul_add(v.y, self.yy),
            zz: (-u.z).mul_add(v.z, self.zz),
            xy: (-u.x).mul_add(v.y, self.xy),
            xz: (-u.x).mul_add(v.z, self.xz),
            yz: (-u.y).mul_add(v.z, self.yz),
        }
    }

    /// `S·v` (glam's `DMat3 * DVec3` of the mirrored matrix, fused).
    #[inline(always)]
    pub(crate) fn mul(&self, v: V3<S>) -> V3<S> {
        let Self { xx, yy, zz, xy, xz, yz } = *self;
        V3::new(
            xz.mul_add(v.z, xy.mul_add(v.y, xx * v.x)),
            yz.mul_add(v.z, yy.mul_add(v.y, xy * v.x)),
            zz.mul_add(v.z, yz.mul_add(v.y, xz * v.x)),
        )
    }

    /// The ABA's shift of an articulated inertia's angular block to the parent's origin:
    /// `A − B·[p]× − (B·[p]×)ᵀ − [p]×·C·[p]×` with `bpx = B·[p]×`, `cpx = C·[p]×` (the upper
    /// triangle, fused).
    #[inline(always)]
    pub(crate) fn shifted(&self, bpx: &M3<S>, cpx: &M3<S>, p: V3<S>) -> Self {
        let a = self;
        // entry (i, j): ((a − B·[p]×) − (B·[p]×)ᵀ) − (p × cpx_j)_i, as the scalar order
        let (x, y, z) = (p.cross(cpx.x), p.cross(cpx.y), p.cross(cpx.z));
        Self {
            xx: a.xx - bpx.x.x - bpx.x.x - x.x,
            yy: a.yy - bpx.y.y - bpx.y.y - y.y,
            zz: a.zz - bpx.z.z - bpx.z.z - z.z,
            xy: a.xy - bpx.y.x - bpx.x.y - y.x,
            xz: a.xz - bpx.z.x - bpx.x.z - z.x,
            yz: a.yz - bpx.z.y - bpx.y.z - z.y,
        }
    }

    /// The full (mirrored) matrix.
    #[inline(always)]
    pub(crate) fn to_m3(self) -> M3<S> {
        let Self { xx, yy, zz, xy, xz, yz } = self;
        M3 { x: V3::new(xx, xy, xz), y: V3::new(xy, yy, yz), z: V3::new(xz, yz, zz) }
    }

    /// `Rz(θ)·S·Rz(θ)ᵀ`, (c, s) = (cos θ, sin θ) (the scalar `Sym::rot_z`, fused; `c·s` is
    /// the scalar's `0.5·(2·c·s)` exactly, `cs + cs` its `2·c·s`).
    #[inline(always)]
    pub(crate) fn rot_z(&self, c: V<S>, s: V<S>) -> Self {
        let Self { xx, yy, zz, xy, xz, yz } = *self;
        let (ss, cs) = (s * s, c * s);
        let (c2, s2) = (c.mul_sub(c, ss), cs + cs);
        let diff = xx - yy;
        let d = ss.mul_add(diff, s2 * xy);
        Self {
            xx: xx - d,
            yy: yy + d,
            zz,
            xy: cs.mul_add(diff, c2 * xy),
            xz: c.mul_sub(xz, s * yz),
            yz: s.mul_add(xz, c * yz),
        }
    }

    /// `Rx(α)·S·Rx(α)ᵀ` (the scalar `Sym::rot_x`) with the per-joint constants of α:
    /// `c2 = c² − s²`, `s2 = 2·c·s`, `hs2 = 0.5·s2`, `ss = s·s`.
    #[inline(always)]
    pub(crate) fn rot_x(&self, k: &AlphaConsts<S>) -> Self {
        let Self { xx, yy, zz, xy, xz, yz } = *self;
        let diff = yy - zz;
        let d = k.ss.mul_add(diff, k.s2 * yz);
        Self {
            xx,
            yy: yy - d,
            zz: zz + d,
            xy: k.c.mul_sub(xy, k.s * xz),
            xz: k.s.mul_add(xy, k.c * xz),
            yz: k.hs2.mul_add(diff, k.c2 * yz),
        }
    }
}

/// The constants of a joint's α for [`Sym::rot_x`], computed once in the scalar order.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AlphaConsts<S: Simd> {
    pub c: V<S>,
    pub s: V<S>,
    pub c2: V<S>,
    pub s2: V<S>,
    pub hs2: V<S>,
    pub ss: V<S>,
}

impl<S: Simd> AlphaConsts<S> {
    #[inline(always)]
    pub(crate) fn new(simd: S, c: f64, s: f64) -> Self {
        let (c2, s2) = (c * c - s * s, 2.0 * c * s);
        Self {
            c: V::splat(simd, c),
            s: V::splat(simd, s),
            c2: V::splat(simd, c2),
            s2: V::splat(simd, s2),
            hs2: V::splat(simd, 0.5 * s2),
            ss: V::splat(simd, s * s),
        }
    }
}

/// A body with its rotational inertia as six entries, per lane (the scalar `SymBody`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SymBody<S: Simd> {
    pub m: V<S>,
    pub h: V3<S>,
    pub i: Sym<S>,
}

impl<S: Simd> SymBody<S> {
    #[inline(always)]
    pub(crate) fn zero(s: S) -> Self {
        let z = V::splat(s, 0.0);
        Self { m: z, h: V3::new(z, z, z), i: Sym { xx: z, yy: z, zz: z, xy: z, xz: z, yz: z } }
    }

    /// `b + o` of a constant body and a composite (the scalar `SymBody::sum`).
    #[inline(always)]
    pub(crate) fn sum(s: S, b: &Body, o: &Self) -> Self {
        let i = &b.i_o;
        let j = &o.i;
        // V::splat written out: a closure would not be inlined into the target-feature region
        Self {
            m: V::splat(s, b.m) + o.m,
            h: V3::splat(s, b.h) + o.h,
            i: Sym {
                xx: V::splat(s, i.x_axis.x) + j.xx,
                yy: V::splat(s, i.y_axis.y) + j.yy,
                zz: V::splat(s, i.z_axis.z) + j.zz,
                xy: V::splat(s, i.y_axis.x) + j.xy,
                xz: V::splat(s, i.z_axis.x) + j.xz,
                yz: V::splat(s, i.z_axis.y) + j.yz,
            },
        }
    }

    /// `I·e_z`.
    #[inline(always)]
    pub(crate) fn i_z(&self) -> V3<S> {
        V3::new(self.i.xz, self.i.yz, self.i.zz)
    }

    /// The parallel-axis shift to the origin O′ with O = O′ + r (the scalar `SymBody::shift`).
    #[inline(always)]
    fn shift(&self, two: V<S>, r: V3<S>) -> Self {
        let (m, h, i) = (self.m, self.h, &self.i);
        let s = m.mul_add(dot(r, r), two * dot(r, h));
        let hr = r.scale_add(m, h);
        // `c − a·b` as `(−a)·b + c`: one negated multiply-add
        let nr = V3::new(-r.x, -r.y, -r.z);
        let nhr = V3::new(-hr.x, -hr.y, -hr.z);
        Self {
            m,
            h: hr,
            i: Sym {
                xx: nr.x.mul_add(h.x, nhr.x.mul_add(r.x, i.xx)) + s,
                yy: nr.y.mul_add(h.y, nhr.y.mul_add(r.y, i.yy)) + s,
                zz: nr.z.mul_add(h.z, nhr.z.mul_add(r.z, i.zz)) + s,
                xy: nr.x.mul_add(h.y, nhr.x.mul_add(r.y, i.xy)),
                xz: nr.x.mul_add(h.z, nhr.x.mul_add(r.z, i.xz)),
                yz: nr.y.mul_add(h.z, nhr.y.mul_add(r.z, i.yz)),
            },
        }
    }

    /// Frame {i} about its origin → frame {i−1} about its origin (the scalar
    /// `SymBody::moved_to_parent`).
    #[inline(always)]
    pub(crate) fn moved_to_parent<const MODIFIED: bool>(&self, k: &Consts<S>, step: &Step<S>) -> Self {
        if MODIFIED {
            let (h, i) = (step.rot::<MODIFIED>(self.h), step.sym_rot_x(&self.i.rot_z(step.ct, step.st)));
            Self { m: self.m, h, i }.shift(k.two, step.r)
        } else {
            let s = self.shift(k.two, step.r);
            let (h, i) = (step.rot::<MODIFIED>(s.h), step.sym_rot_x(&s.i).rot_z(step.ct, step.st));
            Self { m: s.m, h, i }
        }
    }
}

/// Splatted numeric constants.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Consts<S: Simd> {
    pub zero: V<S>,
    pub two: V<S>,
}

impl<S: Simd> Consts<S> {
    #[inline(always)]
    pub(crate) fn new(s: S) -> Self {
        Self { zero: V::splat(s, 0.0), two: V::splat(s, 2.0) }
    }
}

/// One joint's DH step per lane (the scalar `Step`): sin/cos θ per lane, α per joint, the
/// offset `r` (standard: origin of {i} from {i−1} in {i}; modified: in {i−1}).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step<S: Simd> {
    pub st: V<S>,
    pub ct: V<S>,
    pub sa: V<S>,
    pub ca: V<S>,
    pub alpha: AlphaConsts<S>,
    pub r: V3<S>,
    /// Which form `Rx(α)` takes.
    pub form: Twist,
}

impl<S: Simd> Step<S> {
    /// The step of α = (sin `sa`, cos `ca`, of the form `form`) at sin/cos θ `st`, `ct`,
    /// offset `r`.
    #[inline(always)]
    pub(crate) fn new(s: S, st: V<S>, ct: V<S>, sa: f64, ca: f64, form: Twist, r: V3<S>) -> Self {
        Self { st, ct, sa: V::splat(s, sa), ca: V::splat(s, ca), alpha: AlphaConsts::new(s, ca, sa), r, form }
    }

    /// `R_i·v`.
    #[inline(always)]
    pub(crate) fn rot<const MODIFIED: bool>(&self, v: V3<S>) -> V3<S> {
        if MODIFIED { self.rot_x(self.rot_z(v)) } else { self.rot_z(self.rot_x(v)) }
    }

    /// `Rz(θ)·v`.
    #[inline(always)]
    pub(crate) fn rot_z(&self, v: V3<S>) -> V3<S> {
        let (st, ct) = (self.st, self.ct);
        V3::new(ct.mul_sub(v.x, st * v.y), st.mul_add(v.x, ct * v.y), v.z)
    }

    /// `Rx(α)·v`.
    #[inline(always)]
    pub(crate) fn rot_x(&self, v: V3<S>) -> V3<S> {
        match self.form {
            Twist::Zero => v,
            Twist::Plus => V3::new(v.x, -v.z, v.y),
            Twist::Minus => V3::new(v.x, v.z, -v.y),
            Twist::Pi | Twist::General => {
                let (sa, ca) = (self.sa, self.ca);
                V3::new(v.x, ca.mul_sub(v.y, sa * v.z), sa.mul_add(v.y, ca * v.z))
            }
        }
    }

    /// `Rx(α)·S·Rx(α)ᵀ` of a symmetric matrix ([`Sym::rot_x`] where α is general).
    #[inline(always)]
    pub(crate) fn sym_rot_x(&self, m: &Sym<S>) -> Sym<S> {
        let Sym { xx, yy, zz, xy, xz, yz } = *m;
        match self.form {
            Twist::Zero => *m,
            Twist::Plus => Sym { xx, yy: zz, zz: yy, xy: -xz, xz: xy, yz: -yz },
            Twist::Minus => Sym { xx, yy: zz, zz: yy, xy: xz, xz: -xy, yz: -yz },
            Twist::Pi | Twist::General => m.rot_x(&self.alpha),
        }
    }

    /// A wrench (force, moment about the origin of {i}) in {i} → {i−1} about its origin (the
    /// scalar `wrench_to_parent`, and `wrench_to_parent_planar` where α = 0).
    #[inline(always)]
    pub(crate) fn wrench_to_parent<const MODIFIED: bool>(&self, f: V3<S>, n: V3<S>) -> (V3<S>, V3<S>) {
        if MODIFIED {
            let fr = self.rot::<MODIFIED>(f);
            (fr, cross_add(self.r, fr, self.rot::<MODIFIED>(n)))
        } else {
            (self.rot::<MODIFIED>(f), self.rot::<MODIFIED>(cross_add(self.r, f, n)))
        }
    }

    /// The z component of [`wrench_to_parent`](Self::wrench_to_parent)'s moment (`revolute`)
    /// or force (the scalar `projected_to_parent`): the components not needed are not
    /// computed (the kernels inline it whole).
    #[inline(always)]
    pub(crate) fn projected_to_parent<const MODIFIED: bool>(&self, f: V3<S>, n: V3<S>, revolute: bool) -> V<S> {
        if revolute { self.wrench_to_parent::<MODIFIED>(f, n).1.z } else { self.rot::<MODIFIED>(f).z }
    }

    /// The pose of frame {i} from that of {i−1} (`rot_prev`, `org_prev`, in a common frame:
    /// the scalar `Step::pose`): `R_{i−1}·R_i` (where α = 0 the product with Rz(θ) written
    /// out), the origin moved by `r`.
    #[inline(always)]
    pub(crate) fn pose<const MODIFIED: bool>(&self, s: S, rot_prev: &M3<S>, org_prev: V3<S>) -> (M3<S>, V3<S>) {
        let rot = if self.form == Twist::Zero {
            let (x, y) = (rot_prev.x, rot_prev.y);
            M3 { x: x.scale_add(self.ct, y.scale(self.st)), y: y.scale_sub(self.ct, x.scale(self.st)), z: rot_prev.z }
        } else {
            let unit = |k: usize| {
                let e = |j: usize| V::splat(s, if j == k { 1.0 } else { 0.0 });
                rot_prev.mul(self.rot::<MODIFIED>(V3::new(e(0), e(1), e(2))))
            };
            M3 { x: unit(0), y: unit(1), z: unit(2) }
        };
        let org = if MODIFIED { org_prev + rot_prev.mul(self.r) } else { org_prev + rot.mul(self.r) };
        (rot, org)
    }

    /// `Rz(θ)·M·Rz(θ)ᵀ` of a general matrix (the scalar `conj_z`).
    #[inline(always)]
    pub(crate) fn conj_z(&self, m: &M3<S>) -> M3<S> {
        let (st, ct) = (self.st, self.ct);
        let (c0, c1, c2) = (self.rot_z(m.x), self.rot_z(m.y), self.rot_z(m.z));
        M3 { x: c0.scale_sub(ct, c1.scale(st)), y: c0.scale_add(st, c1.scale(ct)), z: c2 }
    }

    /// `Rx(α)·M·Rx(α)ᵀ` of a general matrix (the scalar `conj_x`).
    #[inline(always)]
    pub(crate) fn conj_x(&self, m: &M3<S>) -> M3<S> {
        let (c0, c1, c2) = (self.rot_x(m.x), self.rot_x(m.y), self.rot_x(m.z));
        match self.form {
            Twist::Zero => *m,
            Twist::Plus => M3 { x: c0, y: neg3(c2), z: c1 },
            Twist::Minus => M3 { x: c0, y: c2, z: neg3(c1) },
            Twist::Pi | Twist::General => {
                let (sa, ca) = (self.sa, self.ca);
                M3 { x: c0, y: c1.scale_sub(ca, c2.scale(sa)), z: c1.scale_add(sa, c2.scale(ca)) }
            }
        }
    }
}

/// `−v` (a function, not a closure, as [`m_mul_skew`]'s helpers).
#[inline(always)]
fn neg3<S: Simd>(v: V3<S>) -> V3<S> {
    V3::new(-v.x, -v.y, -v.z)
}
