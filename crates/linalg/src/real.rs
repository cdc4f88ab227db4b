//! The number type the rigid-body algorithms are written over: [`Real`], implemented by
//! `f64` (one state, the scalar path) and by [`Pack`] (one state per SIMD lane of pulp's
//! vector types: AVX-512's 8, AVX2 + FMA's 4, SSE 4.2's and NEON's 2, pulp's `Scalar` 1), so
//! that each algorithm has one source for one state and for many.
//!
//! Values live in flat `f64` buffers: [`Real::load`] reads the [`Real::LANES`] values of one
//! quantity starting at an index, [`Real::store`] writes them. An algorithm's buffers hold
//! quantity k of a group of states at `k·stride + g·LANES` (stride 1 for one state, the rows
//! of a chunk for many).
//!
//! Rounding: `f64` and the packs without a fused multiply-add instruction ([`Pack::FUSES`]
//! false: pulp's `Scalar`, x86-64-v2's SSE 4.2) compute [`Real::mul_add`] as a multiply and
//! an add; the others fuse, so their results match the unfused ones to rounding, not bit for
//! bit.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

use pulp::Simd;

/// A number the kernels compute with: `f64`, or a [`Pack`] of lanes.
pub trait Real:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
{
    /// The token that creates values (`()` for `f64`, the pulp SIMD token for a pack).
    type Simd: Copy;
    /// States per value.
    const LANES: usize;
    /// `x` in every lane.
    fn splat(s: Self::Simd, x: f64) -> Self;
    /// The [`Real::LANES`] values `buf[at..at + LANES]`.
    fn load(s: Self::Simd, buf: &[f64], at: usize) -> Self;
    /// Writes the lanes to `buf[at..at + LANES]`.
    fn store(self, buf: &mut [f64], at: usize);
    /// `self·b + c`, fused where the CPU has a fused multiply-add (module docs).
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// The square root, correctly rounded (as `f64::sqrt`).
    #[must_use]
    fn sqrt(self) -> Self;
    /// `self·b − c`, fused as [`Real::mul_add`].
    #[inline(always)]
    #[must_use]
    fn mul_sub(self, b: Self, c: Self) -> Self {
        self.mul_add(b, -c)
    }
}

impl Real for f64 {
    type Simd = ();
    const LANES: usize = 1;
    #[inline(always)]
    fn splat((): (), x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn load((): (), buf: &[f64], at: usize) -> Self {
        buf[at]
    }
    #[inline(always)]
    fn store(self, buf: &mut [f64], at: usize) {
        buf[at] = self;
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        // not `f64::mul_add`: without a target FMA that is libm's software fma
        self * b + c
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

/// Where quantity `k` of lane group `g` starts in a buffer of `stride` states per quantity
/// (module docs).
#[inline(always)]
#[must_use]
pub fn soa_index<T: Real>(k: usize, g: usize, stride: usize) -> usize {
    k * stride + g * T::LANES
}

/// One f64 per SIMD lane of pulp's vector type `S::f64s`.
#[derive(Debug, Clone, Copy)]
pub struct Pack<S: Simd> {
    s: S,
    v: S::f64s,
}

impl<S: Simd> Pack<S> {
    /// Whether `S` has a fused multiply-add: AVX2 + FMA, AVX-512 and NEON do; pulp's `Scalar`
    /// (whose `mul_add_e` is a multiply and an add) and x86-64-v2's SSE 4.2 (whose fused
    /// `mul_add` pulp computes in software, lane by lane) do not. A constant once `S` is known.
    #[inline(always)]
    #[must_use]
    pub fn fuses() -> bool {
        #[cfg(target_arch = "x86_64")]
        if std::any::TypeId::of::<S>() == std::any::TypeId::of::<pulp::x86::V2>() {
            return false;
        }
        !S::IS_SCALAR
    }
}

impl<S: Simd> Real for Pack<S> {
    type Simd = S;
    const LANES: usize = S::F64_LANES;
    #[inline(always)]
    fn splat(s: S, x: f64) -> Self {
        Self { s, v: s.splat_f64s(x) }
    }
    #[inline(always)]
    fn load(s: S, buf: &[f64], at: usize) -> Self {
        // one range check: the split of a slice of exactly one vector folds away
        Self { s, v: S::as_simd_f64s(&buf[at..at + Self::LANES]).0[0] }
    }
    #[inline(always)]
    fn store(self, buf: &mut [f64], at: usize) {
        S::as_mut_simd_f64s(&mut buf[at..at + Self::LANES]).0[0] = self.v;
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        if Self::fuses() { Self { s: self.s, v: self.s.mul_add_e_f64s(self.v, b.v, c.v) } } else { self * b + c }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self { s: self.s, v: self.s.sqrt_f64s(self.v) }
    }
}

macro_rules! pack_op {
    ($tr:ident, $f:ident, $op:ident) => {
        impl<S: Simd> $tr for Pack<S> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Self { s: self.s, v: self.s.$op(self.v, o.v) }
            }
        }
    };
}
pack_op!(Add, add, add_f64s);
pack_op!(Sub, sub, sub_f64s);
pack_op!(Mul, mul, mul_f64s);
pack_op!(Div, div, div_f64s);

impl<S: Simd> AddAssign for Pack<S> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<S: Simd> Neg for Pack<S> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self { s: self.s, v: self.s.neg_f64s(self.v) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-lane pack computes as `f64`: the same values, bit for bit, for every operation.
    #[test]
    fn a_one_lane_pack_computes_as_f64() {
        let s = pulp::Scalar::new();
        let (a, b, c) = (0.1_f64, -2.7_f64, 1e-3_f64);
        let p = |x| Pack::splat(s, x);
        let x = |v: Pack<pulp::Scalar>| {
            let mut o = [0.0];
            v.store(&mut o, 0);
            o[0]
        };
        assert!(!Pack::<pulp::Scalar>::fuses());
        assert_eq!(x(p(a).mul_add(p(b), p(c))).to_bits(), Real::mul_add(a, b, c).to_bits());
        assert_eq!(x(p(a).mul_sub(p(b), p(c))).to_bits(), Real::mul_sub(a, b, c).to_bits());
        assert_eq!(x(p(a) / p(b)).to_bits(), (a / b).to_bits());
        assert_eq!(x(-p(a) - p(b) * p(c)).to_bits(), (-a - b * c).to_bits());
        assert_eq!(x(Real::sqrt(p(2.0))).to_bits(), 2f64.sqrt().to_bits());
        let buf = [5.0, 6.0];
        assert_eq!(x(Pack::load(s, &buf, 1)), 6.0);
        assert_eq!(<f64 as Real>::load((), &buf, 1), 6.0);
    }
}
