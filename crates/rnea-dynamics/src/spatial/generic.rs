//! The spatial layer over the number type ([`Real`]): symmetric inertias as six entries
//! ([`Sym`], [`SymBody`]), the DH step ([`Step`]) applied to vectors, symmetric and general
//! 3 × 3 matrices and wrenches as plane rotations (`Rx(α)` of α = 0, ±π/2 as a swap:
//! [`Twist`]), the parallel-axis shift and the poses of the frames, in glam's operation order
//! with `a·b ± c` as [`Real::mul_add`].
//!
//! Notation: `R_i` is the rotation of frame {i} relative to {i−1} (standard: `Rz(θ)·Rx(α)`,
//! modified: `Rx(α)·Rz(θ)`), `rot` maps {i} → {i−1}, `rot_t` the other way. At `f64` it is
//! the spatial layer of the one-state algorithms that have no batch form (the derivatives,
//! the RNEA-column mass matrix, the energies, the end-effector wrench's frame).

use linalg::{DMat3, M3, Real, Twist, V3, cross_add, dot};

use super::Body;

impl Step<f64> {
    /// The step of θ = 0, α = 0 without offset: the identity.
    pub(crate) const IDENTITY: Self = Self {
        st: 0.0,
        ct: 1.0,
        sa: 0.0,
        ca: 1.0,
        alpha: AlphaConsts { c: 1.0, s: 0.0, c2: 1.0, s2: 0.0, hs2: 0.0, ss: 0.0 },
        r: V3::ZERO,
        form: Twist::Zero,
    };
}

/// The six entries of a symmetric matrix per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sym<T: Real> {
    pub xx: T,
    pub yy: T,
    pub zz: T,
    pub xy: T,
    pub xz: T,
    pub yz: T,
}

impl<T: Real> Sym<T> {
    /// A constant symmetric matrix's upper triangle.
    #[inline(always)]
    pub(crate) fn splat(s: T::Simd, m: &DMat3) -> Self {
        Self {
            xx: T::splat(s, m.x_axis.x),
            yy: T::splat(s, m.y_axis.y),
            zz: T::splat(s, m.z_axis.z),
            xy: T::splat(s, m.y_axis.x),
            xz: T::splat(s, m.z_axis.x),
            yz: T::splat(s, m.z_axis.y),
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
    pub(crate) fn add_diag(&self, m: T) -> Self {
        Self { xx: self.xx + m, yy: self.yy + m, zz: self.zz + m, ..*self }
    }

    /// The third column `S·e_z`.
    #[inline(always)]
    pub(crate) fn z(&self) -> V3<T> {
        V3::new(self.xz, self.yz, self.zz)
    }

    /// `S − u·vᵀ` (its upper triangle: `u·vᵀ` symmetric, as `u·(u/D)ᵀ`), fused.
    #[inline(always)]
    pub(crate) fn sub_outer(&self, u: V3<T>, v: V3<T>) -> Self {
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
    pub(crate) fn mul(&self, v: V3<T>) -> V3<T> {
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
    pub(crate) fn shifted(&self, bpx: &M3<T>, cpx: &M3<T>, p: V3<T>) -> Self {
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
    pub(crate) fn to_m3(self) -> M3<T> {
        let Self { xx, yy, zz, xy, xz, yz } = self;
        M3 { x: V3::new(xx, xy, xz), y: V3::new(xy, yy, yz), z: V3::new(xz, yz, zz) }
    }

    /// `Rz(θ)·S·Rz(θ)ᵀ`, (c, s) = (cos θ, sin θ) (the scalar `Sym::rot_z`, fused; `c·s` is
    /// the scalar's `0.5·(2·c·s)` exactly, `cs + cs` its `2·c·s`).
    #[inline(always)]
    pub(crate) fn rot_z(&self, c: T, s: T) -> Self {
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
    pub(crate) fn rot_x(&self, k: &AlphaConsts<T>) -> Self {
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AlphaConsts<T: Real> {
    pub c: T,
    pub s: T,
    pub c2: T,
    pub s2: T,
    pub hs2: T,
    pub ss: T,
}

impl AlphaConsts<f64> {
    /// The constants of cos α = `c`, sin α = `s`: what a joint's derived data holds, computed
    /// once per robot.
    pub(crate) fn of(c: f64, s: f64) -> Self {
        let (c2, s2) = (c * c - s * s, 2.0 * c * s);
        Self { c, s, c2, s2, hs2: 0.5 * s2, ss: s * s }
    }
}

impl<T: Real> AlphaConsts<T> {
    /// The constants `k` in every lane.
    #[inline(always)]
    pub(crate) fn splat(simd: T::Simd, k: &AlphaConsts<f64>) -> Self {
        Self {
            c: T::splat(simd, k.c),
            s: T::splat(simd, k.s),
            c2: T::splat(simd, k.c2),
            s2: T::splat(simd, k.s2),
            hs2: T::splat(simd, k.hs2),
            ss: T::splat(simd, k.ss),
        }
    }
}

/// A body with its rotational inertia as six entries, per lane (the scalar `SymBody`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SymBody<T: Real> {
    pub m: T,
    pub h: V3<T>,
    pub i: Sym<T>,
}

impl SymBody<f64> {
    /// The body without mass.
    pub(crate) const ZERO: Self =
        Self { m: 0.0, h: V3::ZERO, i: Sym { xx: 0.0, yy: 0.0, zz: 0.0, xy: 0.0, xz: 0.0, yz: 0.0 } };
}

impl<T: Real> SymBody<T> {
    #[inline(always)]
    pub(crate) fn zero(s: T::Simd) -> Self {
        let z = T::splat(s, 0.0);
        Self { m: z, h: V3::new(z, z, z), i: Sym { xx: z, yy: z, zz: z, xy: z, xz: z, yz: z } }
    }

    /// `b + o` of a constant body and a composite (the scalar `SymBody::sum`).
    #[inline(always)]
    pub(crate) fn sum(s: T::Simd, b: &Body, o: &Self) -> Self {
        let i = &b.i_o;
        let j = &o.i;
        // V::splat written out: a closure would not be inlined into the target-feature region
        Self {
            m: T::splat(s, b.m) + o.m,
            h: V3::splat(s, b.h) + o.h,
            i: Sym {
                xx: T::splat(s, i.x_axis.x) + j.xx,
                yy: T::splat(s, i.y_axis.y) + j.yy,
                zz: T::splat(s, i.z_axis.z) + j.zz,
                xy: T::splat(s, i.y_axis.x) + j.xy,
                xz: T::splat(s, i.z_axis.x) + j.xz,
                yz: T::splat(s, i.z_axis.y) + j.yz,
            },
        }
    }

    /// `I·e_z`.
    #[inline(always)]
    pub(crate) fn i_z(&self) -> V3<T> {
        V3::new(self.i.xz, self.i.yz, self.i.zz)
    }

    /// The parallel-axis shift to the origin O′ with O = O′ + r (the scalar `SymBody::shift`).
    #[inline(always)]
    fn shift(&self, two: T, r: V3<T>) -> Self {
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
    pub(crate) fn moved_to_parent<const MODIFIED: bool>(&self, k: &Consts<T>, step: &Step<T>) -> Self {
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
pub(crate) struct Consts<T: Real> {
    pub zero: T,
    pub two: T,
}

impl Consts<f64> {
    /// The constants at `f64`.
    pub(crate) const F64: Self = Self { zero: 0.0, two: 2.0 };
}

impl<T: Real> Consts<T> {
    #[inline(always)]
    pub(crate) fn new(s: T::Simd) -> Self {
        Self { zero: T::splat(s, 0.0), two: T::splat(s, 2.0) }
    }
}

/// A joint's twist α as the steps apply it, derived once per robot: the form `Rx(α)` takes,
/// the sine and cosine the steps compute with, and the constants of `Rx(α)·S·Rx(α)ᵀ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointTwist {
    pub form: Twist,
    pub sa: f64,
    pub ca: f64,
    pub k: AlphaConsts<f64>,
}

impl JointTwist {
    /// The twist of sin α = `sa`, cos α = `ca` as given (only `Rx` itself takes a special
    /// twist as exact).
    pub(crate) fn of(sa: f64, ca: f64) -> Self {
        Self { form: Twist::of(sa, ca), sa, ca, k: AlphaConsts::of(ca, sa) }
    }

    /// The twist with the exact sine and cosine of a special twist ([`Twist::classify`]).
    pub(crate) fn exact(sa: f64, ca: f64) -> Self {
        let (form, sa, ca) = Twist::classify(sa, ca);
        Self { form, sa, ca, k: AlphaConsts::of(ca, sa) }
    }
}

/// One joint's DH step per lane (the scalar `Step`): sin/cos θ per lane, α per joint, the
/// offset `r` (standard: origin of {i} from {i−1} in {i}; modified: in {i−1}).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step<T: Real> {
    pub st: T,
    pub ct: T,
    pub sa: T,
    pub ca: T,
    pub alpha: AlphaConsts<T>,
    pub r: V3<T>,
    /// Which form `Rx(α)` takes.
    pub form: Twist,
}

impl<T: Real> Step<T> {
    /// The step of the twist `twist` at sin/cos θ `st`, `ct`, offset `r`.
    #[inline(always)]
    pub(crate) fn new(s: T::Simd, st: T, ct: T, twist: &JointTwist, r: V3<T>) -> Self {
        Self {
            st,
            ct,
            sa: T::splat(s, twist.sa),
            ca: T::splat(s, twist.ca),
            alpha: AlphaConsts::splat(s, &twist.k),
            r,
            form: twist.form,
        }
    }

    /// `R_i·v`.
    #[inline(always)]
    pub(crate) fn rot<const MODIFIED: bool>(&self, v: V3<T>) -> V3<T> {
        if MODIFIED { self.rot_x(self.rot_z(v)) } else { self.rot_z(self.rot_x(v)) }
    }

    /// `R_iᵀ·v` (frame {i−1} → frame {i}).
    #[inline(always)]
    pub(crate) fn rot_t<const MODIFIED: bool>(&self, v: V3<T>) -> V3<T> {
        if MODIFIED { self.rot_z_t(self.rot_x_t(v)) } else { self.rot_x_t(self.rot_z_t(v)) }
    }

    /// `Rz(θ)ᵀ·v`.
    #[inline(always)]
    fn rot_z_t(&self, v: V3<T>) -> V3<T> {
        let (st, ct) = (self.st, self.ct);
        V3::new(ct.mul_add(v.x, st * v.y), ct.mul_sub(v.y, st * v.x), v.z)
    }

    /// `Rx(α)ᵀ·v`.
    #[inline(always)]
    fn rot_x_t(&self, v: V3<T>) -> V3<T> {
        let (y, z) = self.form.rx_t(self.sa, self.ca, v.y, v.z);
        V3::new(v.x, y, z)
    }

    /// `Rz(θ)·v`.
    #[inline(always)]
    pub(crate) fn rot_z(&self, v: V3<T>) -> V3<T> {
        let (st, ct) = (self.st, self.ct);
        V3::new(ct.mul_sub(v.x, st * v.y), st.mul_add(v.x, ct * v.y), v.z)
    }

    /// `Rx(α)·v`.
    #[inline(always)]
    pub(crate) fn rot_x(&self, v: V3<T>) -> V3<T> {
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
    pub(crate) fn sym_rot_x(&self, m: &Sym<T>) -> Sym<T> {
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
    pub(crate) fn wrench_to_parent<const MODIFIED: bool>(&self, f: V3<T>, n: V3<T>) -> (V3<T>, V3<T>) {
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
    pub(crate) fn projected_to_parent<const MODIFIED: bool>(&self, f: V3<T>, n: V3<T>, revolute: bool) -> T {
        if revolute { self.wrench_to_parent::<MODIFIED>(f, n).1.z } else { self.rot::<MODIFIED>(f).z }
    }

    /// The pose of frame {i} from that of {i−1} (`rot_prev`, `org_prev`, in a common frame:
    /// the scalar `Step::pose`): `R_{i−1}·R_i` (where α = 0 the product with Rz(θ) written
    /// out), the origin moved by `r`.
    #[inline(always)]
    pub(crate) fn pose<const MODIFIED: bool>(&self, s: T::Simd, rot_prev: &M3<T>, org_prev: V3<T>) -> (M3<T>, V3<T>) {
        let rot = if self.form == Twist::Zero {
            let (x, y) = (rot_prev.x, rot_prev.y);
            M3 { x: x.scale_add(self.ct, y.scale(self.st)), y: y.scale_sub(self.ct, x.scale(self.st)), z: rot_prev.z }
        } else {
            let unit = |k: usize| {
                let e = |j: usize| T::splat(s, if j == k { 1.0 } else { 0.0 });
                rot_prev.mul(self.rot::<MODIFIED>(V3::new(e(0), e(1), e(2))))
            };
            M3 { x: unit(0), y: unit(1), z: unit(2) }
        };
        let org = if MODIFIED { org_prev + rot_prev.mul(self.r) } else { org_prev + rot.mul(self.r) };
        (rot, org)
    }

    /// `Rz(θ)·M·Rz(θ)ᵀ` of a general matrix (the scalar `conj_z`).
    #[inline(always)]
    pub(crate) fn conj_z(&self, m: &M3<T>) -> M3<T> {
        let (st, ct) = (self.st, self.ct);
        let (c0, c1, c2) = (self.rot_z(m.x), self.rot_z(m.y), self.rot_z(m.z));
        M3 { x: c0.scale_sub(ct, c1.scale(st)), y: c0.scale_add(st, c1.scale(ct)), z: c2 }
    }

    /// `Rx(α)·M·Rx(α)ᵀ` of a general matrix (the scalar `conj_x`).
    #[inline(always)]
    pub(crate) fn conj_x(&self, m: &M3<T>) -> M3<T> {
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
fn neg3<T: Real>(v: V3<T>) -> V3<T> {
    V3::new(-v.x, -v.y, -v.z)
}

#[cfg(test)]
mod tests {
    use linalg::{DMat3, DVec3};

    use super::*;

    fn v3(v: DVec3) -> V3<f64> {
        V3::splat((), v)
    }

    fn close(a: V3<f64>, b: DVec3, tol: f64) -> bool {
        (a.to_dvec3() - b).length() <= tol
    }

    fn close_m(a: &M3<f64>, b: DMat3, tol: f64) -> bool {
        (a.to_dmat3() - b).to_cols_array().iter().all(|e| e.abs() <= tol)
    }

    /// Steps of α = −1.3 (general), 0, π/2, −π/2 and π (the exact twists) at θ = 0.7.
    fn steps() -> Vec<(Step<f64>, f64, f64)> {
        use std::f64::consts::{FRAC_PI_2, PI};
        [-1.3, 0.0, FRAC_PI_2, -FRAC_PI_2, PI]
            .into_iter()
            .map(|alpha: f64| {
                let tw = JointTwist::exact(alpha.sin(), alpha.cos());
                let t: f64 = 0.7;
                (Step::new((), t.sin(), t.cos(), &tw, v3(DVec3::new(0.1, 0.2, 0.3))), t, alpha)
            })
            .collect()
    }

    fn rmat(t: f64, alpha: f64, modified: bool) -> DMat3 {
        let (rz, rx) = (DMat3::from_rotation_z(t), DMat3::from_rotation_x(alpha));
        if modified { rx * rz } else { rz * rx }
    }

    /// Rotations, wrench transport, the projection on the parent's axis and the conjugations
    /// of general and symmetric matrices equal the matrix products, for every twist.
    #[test]
    fn the_step_equals_the_matrix_products() {
        let v = DVec3::new(0.3, -1.1, 2.0);
        let (f, n) = (DVec3::new(0.4, -0.9, 1.3), DVec3::new(-0.2, 0.5, 0.8));
        let m = DMat3::from_cols(DVec3::new(0.3, -1.2, 0.7), DVec3::new(2.0, 0.1, -0.4), DVec3::new(-0.6, 0.9, 1.5));
        let sym = m + m.transpose();
        for (s, t, alpha) in steps() {
            let (rz, rx) = (DMat3::from_rotation_z(t), DMat3::from_rotation_x(alpha));
            assert!(close(s.rot_z(v3(v)), rz * v, 1e-15) && close(s.rot_x(v3(v)), rx * v, 1e-15), "α {alpha}");
            assert!(close_m(&s.conj_z(&M3::splat((), &m)), rz * m * rz.transpose(), 1e-14), "α {alpha}");
            assert!(close_m(&s.conj_x(&M3::splat((), &m)), rx * m * rx.transpose(), 1e-14), "α {alpha}");
            let sy = Sym::splat((), &sym);
            assert!(close_m(&sy.rot_z(s.ct, s.st).to_m3(), rz * sym * rz.transpose(), 1e-14), "α {alpha}");
            assert!(close_m(&s.sym_rot_x(&sy).to_m3(), rx * sym * rx.transpose(), 1e-14), "α {alpha}");
            for modified in [false, true] {
                let r = rmat(t, alpha, modified);
                let (rv, (fp, np)) = if modified {
                    (s.rot::<true>(v3(v)), s.wrench_to_parent::<true>(v3(f), v3(n)))
                } else {
                    (s.rot::<false>(v3(v)), s.wrench_to_parent::<false>(v3(f), v3(n)))
                };
                assert!(close(rv, r * v, 1e-15), "α {alpha}");
                let rtv = if modified { s.rot_t::<true>(v3(v)) } else { s.rot_t::<false>(v3(v)) };
                assert!(close(rtv, r.transpose() * v, 1e-15), "α {alpha}");
                // the moment about the parent's origin: {i}'s origin at r (modified: in {i−1})
                let p = if modified { s.r.to_dvec3() } else { r * s.r.to_dvec3() };
                assert!(close(fp, r * f, 1e-15) && close(np, r * n + p.cross(r * f), 1e-14), "α {alpha}");
                for revolute in [true, false] {
                    let z = if modified {
                        s.projected_to_parent::<true>(v3(f), v3(n), revolute)
                    } else {
                        s.projected_to_parent::<false>(v3(f), v3(n), revolute)
                    };
                    assert!((z - if revolute { np.z } else { fp.z }).abs() < 1e-15, "α {alpha}");
                }
            }
        }
    }

    /// A body moved to the parent frame is the rotated, shifted body; a pose composes the step.
    #[test]
    fn bodies_and_poses_move_with_the_step() {
        let (m, c) = (2.5, DVec3::new(0.1, -0.4, 0.3));
        let ic = DMat3::from_cols(DVec3::new(0.3, 0.01, 0.02), DVec3::new(0.01, 0.2, 0.0), DVec3::new(0.02, 0.0, 0.4));
        let body = SymBody::sum((), &Body::from_com(m, c, ic), &SymBody::zero(()));
        let (rot0, org0) = (DMat3::from_rotation_y(0.4), DVec3::new(0.5, -0.2, 1.0));
        for (s, t, alpha) in steps() {
            for modified in [false, true] {
                let r = rmat(t, alpha, modified);
                let k = Consts::new(());
                let moved =
                    if modified { body.moved_to_parent::<true>(&k, &s) } else { body.moved_to_parent::<false>(&k, &s) };
                let sr = s.r.to_dvec3();
                let c_parent = if modified { r * c + sr } else { r * (c + sr) };
                let direct = Body::from_com(m, c_parent, r * ic * r.transpose());
                assert!((moved.m - m).abs() < 1e-15 && close(moved.h, direct.h, 1e-14), "α {alpha}");
                assert!(close_m(&moved.i.to_m3(), direct.i_o, 1e-14), "α {alpha}");
                let (rot, org) = if modified {
                    s.pose::<true>((), &M3::splat((), &rot0), v3(org0))
                } else {
                    s.pose::<false>((), &M3::splat((), &rot0), v3(org0))
                };
                let want = if modified { org0 + rot0 * sr } else { org0 + rot0 * r * sr };
                assert!(close_m(&rot, rot0 * r, 1e-15) && close(org, want, 1e-15), "α {alpha}");
            }
        }
    }
}
