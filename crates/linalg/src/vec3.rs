//! Small fixed-size algebra over a [`Real`]: 3-vectors ([`V3`]), 3 × 3 matrices by columns
//! ([`M3`]), the rotation `Rx(α)` of a DH twist with its exact special angles ([`Twist`]) and
//! values known to be zero for every lane ([`K`], [`KV3`]), in glam's operation order with
//! `a·b ± c` as [`Real::mul_add`], so that `f64` reproduces glam's `DVec3`/`DMat3` results
//! and a [`Pack`](crate::Pack) reproduces them to rounding.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use glam::{DMat3, DVec3};

use crate::Real;

/// A 3-vector of [`Real`]s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V3<T: Real> {
    /// The x component.
    pub x: T,
    /// The y component.
    pub y: T,
    /// The z component.
    pub z: T,
}

impl<T: Real> V3<T> {
    /// The vector (x, y, z).
    #[inline(always)]
    pub fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }

    /// The constant vector `v` in every lane.
    #[inline(always)]
    pub fn splat(s: T::Simd, v: DVec3) -> Self {
        Self::new(T::splat(s, v.x), T::splat(s, v.y), T::splat(s, v.z))
    }

    /// glam's `DVec3::cross`, lane-wise, in its operation order (fused: `a·b − (c·d)`).
    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        Self::new(
            self.y.mul_sub(o.z, o.y * self.z),
            self.z.mul_sub(o.x, o.z * self.x),
            self.x.mul_sub(o.y, o.x * self.y),
        )
    }

    /// `self · k` per lane.
    #[inline(always)]
    pub fn scale(self, k: T) -> Self {
        Self::new(self.x * k, self.y * k, self.z * k)
    }

    /// `self · k + o` per lane, fused.
    #[inline(always)]
    pub fn scale_add(self, k: T, o: Self) -> Self {
        Self::new(self.x.mul_add(k, o.x), self.y.mul_add(k, o.y), self.z.mul_add(k, o.z))
    }

    /// `self · k − o` per lane, fused.
    #[inline(always)]
    pub fn scale_sub(self, k: T, o: Self) -> Self {
        Self::new(self.x.mul_sub(k, o.x), self.y.mul_sub(k, o.y), self.z.mul_sub(k, o.z))
    }

    /// Quantities `k..k + 3` of a group-local scratch buffer (quantity k at `k·LANES`).
    #[inline(always)]
    pub fn load_packed(s: T::Simd, buf: &[f64], k: usize) -> Self {
        Self::new(
            T::load(s, buf, k * T::LANES),
            T::load(s, buf, (k + 1) * T::LANES),
            T::load(s, buf, (k + 2) * T::LANES),
        )
    }

    /// Stores into quantities `k..k + 3` of a group-local scratch buffer.
    #[inline(always)]
    pub fn store_packed(self, buf: &mut [f64], k: usize) {
        self.x.store(buf, k * T::LANES);
        self.y.store(buf, (k + 1) * T::LANES);
        self.z.store(buf, (k + 2) * T::LANES);
    }
}

impl<T: Real> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> AddAssign for V3<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Real> Neg for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

impl<T: Real> Mul<T> for V3<T> {
    type Output = Self;
    /// [`V3::scale`].
    #[inline(always)]
    fn mul(self, k: T) -> Self {
        self.scale(k)
    }
}

impl<T: Real> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

/// A 3 × 3 matrix of per-joint constants (columns, as glam's `DMat3`), applied lane-wise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct M3<T: Real> {
    /// The x column.
    pub x: V3<T>,
    /// The y column.
    pub y: V3<T>,
    /// The z column.
    pub z: V3<T>,
}

impl<T: Real> M3<T> {
    /// The constant matrix `m` in every lane.
    #[inline(always)]
    pub fn splat(s: T::Simd, m: &DMat3) -> Self {
        Self { x: V3::splat(s, m.x_axis), y: V3::splat(s, m.y_axis), z: V3::splat(s, m.z_axis) }
    }

    /// glam's `DMat3 * DVec3`: `x·v.x + y·v.y + z·v.z` (fused).
    #[inline(always)]
    pub fn mul(&self, v: V3<T>) -> V3<T> {
        self.z.scale_add(v.z, self.y.scale_add(v.y, self.x.scale(v.x)))
    }
}

/// A joint's twist α as the kernels apply `Rx(α)`, decided once per joint: where sin α or
/// cos α is within [`Twist::TINY`] of zero (α = 0, ±π/2, π, whose cosine or sine rounds to
/// about 6e-17 in f64, not 0) it is taken as an exact zero, and `Rx(α)` becomes the identity
/// or a swap with a sign change instead of four multiplications. This changes a result by at
/// most about 1e-16 of its scale: the scalar kernels multiply by the 6e-17.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Twist {
    /// α = 0: `Rx` is the identity.
    Zero,
    /// α = π: (y, z) ↦ (−y, −z).
    Pi,
    /// α = π/2: `Rx·(y, z) = (−z, y)`.
    Plus,
    /// α = −π/2: `Rx·(y, z) = (z, −y)`.
    Minus,
    /// Any other α.
    General,
}

impl Twist {
    /// What counts as a zero sine or cosine of α.
    pub const TINY: f64 = 1e-15;

    /// The twist of sin α = `sa`, cos α = `ca`.
    pub fn of(sa: f64, ca: f64) -> Self {
        if sa.abs() <= Self::TINY {
            if ca > 0.0 { Self::Zero } else { Self::Pi }
        } else if ca.abs() <= Self::TINY {
            if sa > 0.0 { Self::Plus } else { Self::Minus }
        } else {
            Self::General
        }
    }

    /// The twist of sin α = `sa`, cos α = `ca` with the (sin α, cos α) the kernels compute with.
    pub fn classify(sa: f64, ca: f64) -> (Self, f64, f64) {
        let tw = Self::of(sa, ca);
        let (sa, ca) = tw.sin_cos(sa, ca);
        (tw, sa, ca)
    }

    /// The (sin α, cos α) the kernels compute with: exact where the twist is special.
    pub fn sin_cos(self, sa: f64, ca: f64) -> (f64, f64) {
        match self {
            Self::Zero => (0.0, 1.0),
            Self::Pi => (0.0, -1.0),
            Self::Plus => (1.0, 0.0),
            Self::Minus => (-1.0, 0.0),
            Self::General => (sa, ca),
        }
    }

    /// `Rx(α)·(y, z)` = (ca·y − sa·z, sa·y + ca·z) on the y and z components.
    #[inline(always)]
    pub fn rx<T: Real>(self, sa: T, ca: T, y: T, z: T) -> (T, T) {
        match self {
            Self::Zero => (y, z),
            Self::Pi => (-y, -z),
            Self::Plus => (-z, y),
            Self::Minus => (z, -y),
            Self::General => (ca.mul_sub(y, sa * z), sa.mul_add(y, ca * z)),
        }
    }

    /// `Rx(α)ᵀ·(y, z)` = (ca·y + sa·z, ca·z − sa·y).
    #[inline(always)]
    pub fn rx_t<T: Real>(self, sa: T, ca: T, y: T, z: T) -> (T, T) {
        match self {
            Self::Zero => (y, z),
            Self::Pi => (-y, -z),
            Self::Plus => (z, -y),
            Self::Minus => (-z, y),
            Self::General => (ca.mul_add(y, sa * z), ca.mul_sub(z, sa * y)),
        }
    }
}

/// A per-lane value that may be known to be exactly zero for the whole lane group (a DH
/// offset a = 0, the d·sin α of α = 0 …), carried with its negation so that the products of a
/// cross product with it take one operation each, none where it is zero.
#[derive(Debug, Clone, Copy)]
pub enum K<T: Real> {
    /// Zero in every lane.
    Zero,
    /// The lanes `v` with their negation `neg`.
    Val {
        /// The lanes.
        v: T,
        /// Their negation.
        neg: T,
    },
}

impl<T: Real> K<T> {
    /// The constant `x` in every lane (`Zero` where x = 0).
    #[inline(always)]
    pub fn splat(s: T::Simd, x: f64) -> Self {
        if x == 0.0 { Self::Zero } else { Self::Val { v: T::splat(s, x), neg: T::splat(s, -x) } }
    }

    /// The lanes `v`.
    #[inline(always)]
    pub fn lanes(v: T) -> Self {
        Self::Val { v, neg: -v }
    }

    /// `a·ka − b·kb`.
    #[inline(always)]
    fn prod_diff(a: T, ka: Self, b: T, kb: Self, zero: T) -> T {
        match (ka, kb) {
            (Self::Val { v: x, .. }, Self::Val { v: y, .. }) => a.mul_sub(x, b * y),
            (Self::Val { v: x, .. }, Self::Zero) => a * x,
            (Self::Zero, Self::Val { neg: y, .. }) => b * y,
            (Self::Zero, Self::Zero) => zero,
        }
    }
}

/// A 3-vector of [`K`] components: a joint offset with its structural zeros.
#[derive(Debug, Clone, Copy)]
pub struct KV3<T: Real> {
    /// The x component.
    pub x: K<T>,
    /// The y component.
    pub y: K<T>,
    /// The z component.
    pub z: K<T>,
}

impl<T: Real> KV3<T> {
    /// `u × self`, the products with known zeros left out.
    #[inline(always)]
    pub fn rcross(&self, u: V3<T>, zero: T) -> V3<T> {
        V3::new(
            K::prod_diff(u.y, self.z, u.z, self.y, zero),
            K::prod_diff(u.z, self.x, u.x, self.z, zero),
            K::prod_diff(u.x, self.y, u.y, self.x, zero),
        )
    }

    /// `self × u` = −(u × self): (ry·uz − rz·uy, rz·ux − rx·uz, rx·uy − ry·ux).
    #[inline(always)]
    pub fn cross(&self, u: V3<T>, zero: T) -> V3<T> {
        V3::new(
            K::prod_diff(u.z, self.y, u.y, self.z, zero),
            K::prod_diff(u.x, self.z, u.z, self.x, zero),
            K::prod_diff(u.y, self.x, u.x, self.y, zero),
        )
    }
}

/// glam's `DVec3::dot`: `(x·x′ + y·y′) + z·z′` (fused: `z·z′ + (y·y′ + x·x′)`).
#[inline(always)]
pub fn dot<T: Real>(a: V3<T>, b: V3<T>) -> T {
    a.z.mul_add(b.z, a.y.mul_add(b.y, a.x * b.x))
}

/// `acc + a × b`, fused: `acc.x + (a.y·b.z − a.z·b.y)` as `a.y·b.z + (acc.x − a.z·b.y)`.
#[inline(always)]
pub fn cross_add<T: Real>(a: V3<T>, b: V3<T>, acc: V3<T>) -> V3<T> {
    V3::new(
        a.y.mul_add(b.z, (-a.z).mul_add(b.y, acc.x)),
        a.z.mul_add(b.x, (-a.x).mul_add(b.z, acc.y)),
        a.x.mul_add(b.y, (-a.y).mul_add(b.x, acc.z)),
    )
}

/// `acc − a·b` per component, fused.
#[inline(always)]
pub fn sub_mul<T: Real>(a: V3<T>, b: T, acc: V3<T>) -> V3<T> {
    V3::new((-a.x).mul_add(b, acc.x), (-a.y).mul_add(b, acc.y), (-a.z).mul_add(b, acc.z))
}

/// `m − u·vᵀ`, fused.
#[inline(always)]
pub fn m_sub_outer<T: Real>(m: &M3<T>, u: V3<T>, v: V3<T>) -> M3<T> {
    M3 { x: sub_mul(u, v.x, m.x), y: sub_mul(u, v.y, m.y), z: sub_mul(u, v.z, m.z) }
}

/// glam's `DMat3 − DMat3`.
#[inline(always)]
pub fn m_sub<T: Real>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    M3 { x: a.x - b.x, y: a.y - b.y, z: a.z - b.z }
}

/// The transpose.
#[inline(always)]
pub fn m_t<T: Real>(a: &M3<T>) -> M3<T> {
    M3 { x: V3::new(a.x.x, a.y.x, a.z.x), y: V3::new(a.x.y, a.y.y, a.z.y), z: V3::new(a.x.z, a.y.z, a.z.z) }
}

/// `b·[p]×`: glam's `DMat3 * DMat3` (every column of `[p]×` through `b`) with the zero entries of `[p]×` left out (the same values: a
/// product with an exact zero adds nothing but, at most, the sign of a zero).
#[inline(always)]
pub fn m_mul_skew<T: Real>(b: &M3<T>, p: V3<T>) -> M3<T> {
    M3 {
        x: b.y.scale_sub(p.z, b.z.scale(p.y)),
        y: b.z.scale_sub(p.x, b.x.scale(p.z)),
        z: b.x.scale_sub(p.y, b.y.scale(p.x)),
    }
}

/// The cross-product matrix `[p]×`.
#[inline(always)]
pub fn skew<T: Real>(zero: T, p: V3<T>) -> M3<T> {
    M3 { x: V3::new(zero, p.z, -p.y), y: V3::new(-p.z, zero, p.x), z: V3::new(p.y, -p.x, zero) }
}

impl V3<f64> {
    /// The zero vector.
    pub const ZERO: Self = Self { x: 0.0, y: 0.0, z: 0.0 };

    /// The glam vector `v`.
    #[inline(always)]
    #[must_use]
    pub fn from_dvec3(v: DVec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }

    /// As a glam vector.
    #[inline(always)]
    #[must_use]
    pub fn to_dvec3(self) -> DVec3 {
        DVec3::new(self.x, self.y, self.z)
    }
}

impl M3<f64> {
    /// The identity.
    pub const IDENTITY: Self =
        Self { x: V3 { x: 1.0, y: 0.0, z: 0.0 }, y: V3 { x: 0.0, y: 1.0, z: 0.0 }, z: V3 { x: 0.0, y: 0.0, z: 1.0 } };

    /// The glam matrix `m`.
    #[inline(always)]
    #[must_use]
    pub fn from_dmat3(m: &DMat3) -> Self {
        Self::splat((), m)
    }

    /// As a glam matrix.
    #[inline(always)]
    #[must_use]
    pub fn to_dmat3(&self) -> DMat3 {
        DMat3::from_cols(self.x.to_dvec3(), self.y.to_dvec3(), self.z.to_dvec3())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64) -> f64 {
        x
    }

    fn x(v: f64) -> f64 {
        v
    }

    /// Every twist's `Rx(α)` and `Rx(α)ᵀ` against the general formula with the f64 sine and
    /// cosine of α: the same to 1e-15, and inverse to each other.
    #[test]
    fn twists_rotate_as_the_general_formula() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let cases = [
            (0.0, Twist::Zero),
            (PI, Twist::Pi),
            (FRAC_PI_2, Twist::Plus),
            (-FRAC_PI_2, Twist::Minus),
            (0.3, Twist::General),
            (-2.0, Twist::General),
        ];
        for (alpha, kind) in cases {
            let (sa0, ca0) = (f64::sin(alpha), f64::cos(alpha));
            let tw = Twist::of(sa0, ca0);
            assert_eq!(tw, kind, "alpha {alpha}");
            let (sa, ca) = tw.sin_cos(sa0, ca0);
            assert!((sa - sa0).abs() <= 1e-15 && (ca - ca0).abs() <= 1e-15, "alpha {alpha}");
            for (y, z) in [(0.7, -1.3), (-2.5, 0.25), (1.0, 0.0)] {
                let (ry, rz) = tw.rx(v(sa), v(ca), v(y), v(z));
                assert!((x(ry) - (ca0 * y - sa0 * z)).abs() <= 1e-15 && (x(rz) - (sa0 * y + ca0 * z)).abs() <= 1e-15);
                let (ty, tz) = tw.rx_t(v(sa), v(ca), ry, rz);
                assert!(
                    (x(ty) - y).abs() <= 1e-15 && (x(tz) - z).abs() <= 1e-15,
                    "alpha {alpha}: rx_t is not rx's inverse"
                );
            }
        }
    }

    /// The f64 forms are glam's: conversions both ways, the zero, the identity, `v·k`, `M·v`.
    #[test]
    fn f64_forms_are_glams() {
        let (a, m) = (DVec3::new(0.3, -1.2, 2.5), DMat3::from_rotation_y(0.4) * 1.5);
        assert_eq!(V3::from_dvec3(a).to_dvec3(), a);
        assert_eq!(M3::from_dmat3(&m).to_dmat3(), m);
        assert_eq!(V3::ZERO.to_dvec3(), DVec3::ZERO);
        assert_eq!(M3::IDENTITY.to_dmat3(), DMat3::IDENTITY);
        assert_eq!((V3::from_dvec3(a) * -0.5).to_dvec3(), a * -0.5);
        assert_eq!(M3::from_dmat3(&m).mul(V3::from_dvec3(a)).to_dvec3(), m * a);
    }

    /// The cross products of [`KV3`] equal `V3::cross` for every pattern of zero components.
    #[test]
    fn sparse_cross_products_equal_the_full_ones() {
        let s = ();
        let zero = v(0.0);
        let u = V3::new(v(0.3), v(-1.7), v(2.9));
        for mask in 0..8u8 {
            let c = |bit: u8, val: f64| if mask & bit != 0 { val } else { 0.0 };
            let r = DVec3::new(c(1, 1.25), c(2, -0.5), c(4, 0.75));
            let k = KV3 { x: K::splat(s, r.x), y: K::splat(s, r.y), z: K::splat(s, r.z) };
            let rv = V3::splat(s, r);
            for (got, want) in [(k.rcross(u, zero), u.cross(rv)), (k.cross(u, zero), rv.cross(u))] {
                for (g, w) in [(got.x, want.x), (got.y, want.y), (got.z, want.z)] {
                    assert_eq!(x(g), x(w), "r {r:?}");
                }
            }
        }
    }
}
