//! Lane-wise rigid-body bookkeeping of the CRBA and ABA kernels (`crba_lanes.rs`,
//! `aba_lanes.rs`): `rnea_dynamics`'s spatial layer one configuration per lane, in the scalar
//! code's operation order: DH steps applied to vectors and 3 × 3 matrices as plane rotations,
//! symmetric inertias as six entries, the parallel-axis shift, and the per-joint constants
//! (link bodies with their rotors) built as `rnea_dynamics::DynamicsWorkspace::new` builds
//! them, so that the kernels reproduce the scalar kernels' results to rounding.
//!
//! Notation as in `rnea_dynamics`' `spatial.rs`: `R_i` is the rotation of frame {i} relative
//! to {i−1} (standard: `Rz(θ)·Rx(α)`, modified: `Rx(α)·Rz(θ)`), `rot` maps {i} → {i−1}.

use dh_model::{Convention, Robot, RotorModel};
use linalg::{DMat3, DVec3};
use pulp::Simd;

use crate::lanes::{M3, V, V3};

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

/// glam's `DVec3::dot`, lane-wise: `(x·x′ + y·y′) + z·z′`.
#[inline(always)]
pub(crate) fn dot<S: Simd>(a: V3<S>, b: V3<S>) -> V<S> {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// glam's `DMat3 + DMat3`.
#[inline(always)]
pub(crate) fn m_add<S: Simd>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    M3 { x: a.x + b.x, y: a.y + b.y, z: a.z + b.z }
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

/// `a·bᵀ`.
#[inline(always)]
pub(crate) fn outer<S: Simd>(a: V3<S>, b: V3<S>) -> M3<S> {
    M3 { x: a.scale(b.x), y: a.scale(b.y), z: a.scale(b.z) }
}

/// `b·[p]×`: glam's `DMat3 * DMat3` (every column of `[p]×` through `b`) with the zero entries of `[p]×` left out (the same values: a
/// product with an exact zero adds nothing but, at most, the sign of a zero).
#[inline(always)]
pub(crate) fn m_mul_skew<S: Simd>(b: &M3<S>, p: V3<S>) -> M3<S> {
    M3 { x: b.y.scale(p.z) + b.z.scale(-p.y), y: b.x.scale(-p.z) + b.z.scale(p.x), z: b.x.scale(p.y) + b.y.scale(-p.x) }
}

/// `[p]×·m`, as [`m_mul_skew`] without the products with zeros.
#[inline(always)]
pub(crate) fn skew_mul<S: Simd>(p: V3<S>, m: &M3<S>) -> M3<S> {
    M3 { x: skew_mul_col(p, m.x), y: skew_mul_col(p, m.y), z: skew_mul_col(p, m.z) }
}

/// `[p]×·v` of one column (a function, not a closure: a closure is not inlined into pulp's
/// target-feature region and would call its intrinsics out of line).
#[inline(always)]
fn skew_mul_col<S: Simd>(p: V3<S>, v: V3<S>) -> V3<S> {
    V3::new(-p.z * v.y + p.y * v.z, p.z * v.x + -p.x * v.z, -p.y * v.x + p.x * v.y)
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
    /// The upper triangle of `m`.
    #[inline(always)]
    pub(crate) fn from_m3(m: &M3<S>) -> Self {
        Self { xx: m.x.x, yy: m.y.y, zz: m.z.z, xy: m.y.x, xz: m.z.x, yz: m.z.y }
    }

    /// The full (mirrored) matrix.
    #[inline(always)]
    pub(crate) fn to_m3(self) -> M3<S> {
        let Self { xx, yy, zz, xy, xz, yz } = self;
        M3 { x: V3::new(xx, xy, xz), y: V3::new(xy, yy, yz), z: V3::new(xz, yz, zz) }
    }

    /// `Rz(θ)·S·Rz(θ)ᵀ`, (c, s) = (cos θ, sin θ) (the scalar `Sym::rot_z`).
    #[inline(always)]
    pub(crate) fn rot_z(&self, two: V<S>, half: V<S>, c: V<S>, s: V<S>) -> Self {
        let Self { xx, yy, zz, xy, xz, yz } = *self;
        let (c2, s2) = (c * c - s * s, two * c * s);
        let diff = xx - yy;
        let d = s * s * diff + s2 * xy;
        Self { xx: xx - d, yy: yy + d, zz, xy: half * s2 * diff + c2 * xy, xz: c * xz - s * yz, yz: s * xz + c * yz }
    }

    /// `Rx(α)·S·Rx(α)ᵀ` (the scalar `Sym::rot_x`) with the per-joint constants of α:
    /// `c2 = c² − s²`, `s2 = 2·c·s`, `hs2 = 0.5·s2`, `ss = s·s`.
    #[inline(always)]
    pub(crate) fn rot_x(&self, k: &AlphaConsts<S>) -> Self {
        let Self { xx, yy, zz, xy, xz, yz } = *self;
        let diff = yy - zz;
        let d = k.ss * diff + k.s2 * yz;
        Self {
            xx,
            yy: yy - d,
            zz: zz + d,
            xy: k.c * xy - k.s * xz,
            xz: k.s * xy + k.c * xz,
            yz: k.hs2 * diff + k.c2 * yz,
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
        let s = m * dot(r, r) + two * dot(r, h);
        let hr = h + r.scale(m);
        Self {
            m,
            h: hr,
            i: Sym {
                xx: i.xx - hr.x * r.x - r.x * h.x + s,
                yy: i.yy - hr.y * r.y - r.y * h.y + s,
                zz: i.zz - hr.z * r.z - r.z * h.z + s,
                xy: i.xy - hr.x * r.y - r.x * h.y,
                xz: i.xz - hr.x * r.z - r.x * h.z,
                yz: i.yz - hr.y * r.z - r.y * h.z,
            },
        }
    }

    /// Frame {i} about its origin → frame {i−1} about its origin (the scalar
    /// `SymBody::moved_to_parent`).
    #[inline(always)]
    pub(crate) fn moved_to_parent<const MODIFIED: bool>(&self, k: &Consts<S>, step: &Step<S>) -> Self {
        if MODIFIED {
            let (h, i) = if step.planar {
                (step.rot_z(self.h), self.i.rot_z(k.two, k.half, step.ct, step.st))
            } else {
                (step.rot::<MODIFIED>(self.h), self.i.rot_z(k.two, k.half, step.ct, step.st).rot_x(&step.alpha))
            };
            Self { m: self.m, h, i }.shift(k.two, step.r)
        } else {
            let s = self.shift(k.two, step.r);
            let (h, i) = if step.planar {
                (step.rot_z(s.h), s.i.rot_z(k.two, k.half, step.ct, step.st))
            } else {
                (step.rot::<MODIFIED>(s.h), s.i.rot_x(&step.alpha).rot_z(k.two, k.half, step.ct, step.st))
            };
            Self { m: s.m, h, i }
        }
    }
}

/// Splatted numeric constants.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Consts<S: Simd> {
    pub zero: V<S>,
    pub two: V<S>,
    pub half: V<S>,
}

impl<S: Simd> Consts<S> {
    #[inline(always)]
    pub(crate) fn new(s: S) -> Self {
        Self { zero: V::splat(s, 0.0), two: V::splat(s, 2.0), half: V::splat(s, 0.5) }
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
    /// sin α = 0 exactly: `Rx(α)` is the identity and skipped, as in the scalar kernels.
    pub planar: bool,
}

impl<S: Simd> Step<S> {
    /// The step of α = (sin `sa`, cos `ca`) at sin/cos θ `st`, `ct`, offset `r`.
    #[inline(always)]
    pub(crate) fn new(s: S, st: V<S>, ct: V<S>, sa: f64, ca: f64, r: V3<S>) -> Self {
        Self {
            st,
            ct,
            sa: V::splat(s, sa),
            ca: V::splat(s, ca),
            alpha: AlphaConsts::new(s, ca, sa),
            r,
            planar: sa == 0.0,
        }
    }

    /// `R_i·v`.
    #[inline(always)]
    pub(crate) fn rot<const MODIFIED: bool>(&self, v: V3<S>) -> V3<S> {
        let (st, ct, sa, ca) = (self.st, self.ct, self.sa, self.ca);
        if MODIFIED {
            let (x, y) = (ct * v.x - st * v.y, st * v.x + ct * v.y);
            V3::new(x, ca * y - sa * v.z, sa * y + ca * v.z)
        } else {
            let (y, z) = (ca * v.y - sa * v.z, sa * v.y + ca * v.z);
            V3::new(ct * v.x - st * y, st * v.x + ct * y, z)
        }
    }

    /// `R_iᵀ·v`.
    #[inline(always)]
    pub(crate) fn rot_t<const MODIFIED: bool>(&self, v: V3<S>) -> V3<S> {
        let (st, ct, sa, ca) = (self.st, self.ct, self.sa, self.ca);
        if MODIFIED {
            let (y, z) = (ca * v.y + sa * v.z, -sa * v.y + ca * v.z);
            V3::new(ct * v.x + st * y, -st * v.x + ct * y, z)
        } else {
            let (x, y) = (ct * v.x + st * v.y, -st * v.x + ct * v.y);
            V3::new(x, ca * y + sa * v.z, -sa * y + ca * v.z)
        }
    }

    /// `Rz(θ)·v`.
    #[inline(always)]
    pub(crate) fn rot_z(&self, v: V3<S>) -> V3<S> {
        let (st, ct) = (self.st, self.ct);
        V3::new(ct * v.x - st * v.y, st * v.x + ct * v.y, v.z)
    }

    /// `Rz(θ)ᵀ·v`.
    #[inline(always)]
    pub(crate) fn rot_z_t(&self, v: V3<S>) -> V3<S> {
        let (st, ct) = (self.st, self.ct);
        V3::new(ct * v.x + st * v.y, -st * v.x + ct * v.y, v.z)
    }

    /// `Rx(α)·v`.
    #[inline(always)]
    pub(crate) fn rot_x(&self, v: V3<S>) -> V3<S> {
        let (sa, ca) = (self.sa, self.ca);
        V3::new(v.x, ca * v.y - sa * v.z, sa * v.y + ca * v.z)
    }

    /// A wrench (force, moment about the origin of {i}) in {i} → {i−1} about its origin (the
    /// scalar `wrench_to_parent`, and `wrench_to_parent_planar` where α = 0).
    #[inline(always)]
    pub(crate) fn wrench_to_parent<const MODIFIED: bool>(&self, f: V3<S>, n: V3<S>) -> (V3<S>, V3<S>) {
        if self.planar {
            if MODIFIED {
                let fr = self.rot_z(f);
                (fr, self.rot_z(n) + self.r.cross(fr))
            } else {
                (self.rot_z(f), self.rot_z(n + self.r.cross(f)))
            }
        } else if MODIFIED {
            let fr = self.rot::<MODIFIED>(f);
            (fr, self.rot::<MODIFIED>(n) + self.r.cross(fr))
        } else {
            (self.rot::<MODIFIED>(f), self.rot::<MODIFIED>(n + self.r.cross(f)))
        }
    }

    /// The z component of [`wrench_to_parent`](Self::wrench_to_parent)'s moment (`revolute`)
    /// or force (the scalar `projected_to_parent`).
    #[inline(always)]
    pub(crate) fn projected_to_parent<const MODIFIED: bool>(&self, f: V3<S>, n: V3<S>, revolute: bool) -> V<S> {
        let (st, ct, sa, ca, r) = (self.st, self.ct, self.sa, self.ca, self.r);
        if MODIFIED {
            if revolute {
                let (fx, fy) = (ct * f.x - st * f.y, st * f.x + ct * f.y);
                let fy = ca * fy - sa * f.z;
                sa * (st * n.x + ct * n.y) + ca * n.z + r.x * fy - r.y * fx
            } else {
                sa * (st * f.x + ct * f.y) + ca * f.z
            }
        } else if revolute {
            let uy = n.y + r.z * f.x - r.x * f.z;
            let uz = n.z + r.x * f.y - r.y * f.x;
            sa * uy + ca * uz
        } else {
            sa * f.y + ca * f.z
        }
    }

    /// `Rz(θ)·M·Rz(θ)ᵀ` of a general matrix (the scalar `conj_z`).
    #[inline(always)]
    pub(crate) fn conj_z(&self, m: &M3<S>) -> M3<S> {
        let (st, ct) = (self.st, self.ct);
        let (c0, c1, c2) = (self.rot_z(m.x), self.rot_z(m.y), self.rot_z(m.z));
        M3 { x: c0.scale(ct) - c1.scale(st), y: c0.scale(st) + c1.scale(ct), z: c2 }
    }

    /// `Rx(α)·M·Rx(α)ᵀ` of a general matrix (the scalar `conj_x`).
    #[inline(always)]
    pub(crate) fn conj_x(&self, m: &M3<S>) -> M3<S> {
        let (sa, ca) = (self.sa, self.ca);
        let (c0, c1, c2) = (self.rot_x(m.x), self.rot_x(m.y), self.rot_x(m.z));
        M3 { x: c0, y: c1.scale(ca) - c2.scale(sa), z: c1.scale(sa) + c2.scale(ca) }
    }

    /// `Rz(θ)·S·Rz(θ)ᵀ` of a symmetric matrix given in full (upper triangle read).
    #[inline(always)]
    pub(crate) fn conj_z_sym(&self, k: &Consts<S>, m: &M3<S>) -> M3<S> {
        Sym::from_m3(m).rot_z(k.two, k.half, self.ct, self.st).to_m3()
    }

    /// `Rx(α)·Rz(θ)·S·Rz(θ)ᵀ·Rx(α)ᵀ` of a symmetric matrix given in full.
    #[inline(always)]
    pub(crate) fn conj_zx_sym(&self, k: &Consts<S>, m: &M3<S>) -> M3<S> {
        Sym::from_m3(m).rot_z(k.two, k.half, self.ct, self.st).rot_x(&self.alpha).to_m3()
    }
}
