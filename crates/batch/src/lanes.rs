//! Structure-of-arrays lanes: one configuration per SIMD lane, one source for every lane
//! width. `V<S>` wraps pulp's `S::f64s` (AVX-512: 8 lanes, AVX2 + FMA: 4, SSE 4.2 and NEON:
//! 2, pulp's `Scalar`: 1) with the arithmetic operators, so that a kernel is written once,
//! generic over `S: pulp::Simd`, and runs at the width detected at run time ([`dispatch`]:
//! `pulp::Arch`, and SSE 4.2 below it on x86-64). The one-lane instantiation is the same code
//! with `f64`.
//!
//! Buffers inside a kernel are SoA: quantity k of the chunk's rows at `buf[k·CHUNK_ROWS ..]`,
//! lane group g (rows g·L .. g·L + L) the g-th vector of that slice. No `unsafe`: pulp's safe
//! slice splitting (`as_simd_f64s`) does the loads and stores.
//!
//! Arithmetic follows the scalar kernels' order, with `a·b + c` fused into one multiply-add
//! where the CPU has it ([`fuses`]: x86-64 v3/v4 and NEON fuse, SSE 4.2 and the one-lane
//! `Scalar` multiply and add), so the results match the scalar kernels' to rounding, not bit
//! for bit (the tests allow 1e-14 relative).

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

use pulp::Simd;

use crate::drive::CHUNK_ROWS;

/// The most f64 lanes of any of pulp's vector types (AVX-512's 8), the size of a group-local
/// scratch quantity.
pub(crate) const MAX_LANES: usize = 8;

/// Whether the lane type `S` has a fused multiply-add: AVX2 + FMA, AVX-512 and NEON do;
/// pulp's `Scalar` (whose `mul_add_e` is a multiply and an add) and x86-64-v2's SSE 4.2 (whose
/// fused `mul_add` pulp computes in software, lane by lane) do not, and there the kernels
/// multiply and add. A constant once `S` is known.
#[inline(always)]
pub(crate) fn fuses<S: Simd>() -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::any::TypeId::of::<S>() == std::any::TypeId::of::<pulp::x86::V2>() {
        return false;
    }
    !S::IS_SCALAR
}

/// One f64 per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct V<S: Simd> {
    s: S,
    v: S::f64s,
}

impl<S: Simd> V<S> {
    /// Lanes per vector.
    pub(crate) const LANES: usize = S::F64_LANES;

    #[inline(always)]
    pub(crate) fn splat(s: S, x: f64) -> Self {
        Self { s, v: s.splat_f64s(x) }
    }

    /// Lane group `g` of quantity `k` of an SoA buffer.
    #[inline(always)]
    pub(crate) fn load(s: S, buf: &[f64], k: usize, g: usize) -> Self {
        // one range check: the split of a slice of exactly one vector folds away
        let at = k * CHUNK_ROWS + g * Self::LANES;
        Self { s, v: S::as_simd_f64s(&buf[at..at + Self::LANES]).0[0] }
    }

    /// The square root (correctly rounded, as `f64::sqrt`).
    #[inline(always)]
    pub(crate) fn sqrt(self) -> Self {
        Self { s: self.s, v: self.s.sqrt_f64s(self.v) }
    }

    /// `self·b + c`, fused where the CPU has a fused multiply-add ([`fuses`]).
    #[inline(always)]
    pub(crate) fn mul_add(self, b: Self, c: Self) -> Self {
        if fuses::<S>() { Self { s: self.s, v: self.s.mul_add_e_f64s(self.v, b.v, c.v) } } else { self * b + c }
    }

    /// `self·b − c`, fused where the CPU has a fused multiply-add.
    #[inline(always)]
    pub(crate) fn mul_sub(self, b: Self, c: Self) -> Self {
        self.mul_add(b, -c)
    }

    /// Quantity `k` of a group-local scratch buffer (one vector per quantity, packed, so
    /// that a group's scratch stays in a few cache lines of L1).
    #[inline(always)]
    pub(crate) fn load_scratch(s: S, buf: &[f64], k: usize) -> Self {
        let at = k * Self::LANES;
        Self { s, v: S::as_simd_f64s(&buf[at..at + Self::LANES]).0[0] }
    }

    /// Stores into quantity `k` of a group-local scratch buffer ([`V::load_scratch`]).
    #[inline(always)]
    pub(crate) fn store_scratch(self, buf: &mut [f64], k: usize) {
        let at = k * Self::LANES;
        S::as_mut_simd_f64s(&mut buf[at..at + Self::LANES]).0[0] = self.v;
    }

    /// Stores into lane group `g` of quantity `k` of an SoA buffer.
    #[inline(always)]
    pub(crate) fn store(self, buf: &mut [f64], k: usize, g: usize) {
        let at = k * CHUNK_ROWS + g * Self::LANES;
        S::as_mut_simd_f64s(&mut buf[at..at + Self::LANES]).0[0] = self.v;
    }
}

impl<S: Simd> Add for V<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self { s: self.s, v: self.s.add_f64s(self.v, o.v) }
    }
}

impl<S: Simd> AddAssign for V<S> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<S: Simd> Sub for V<S> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self { s: self.s, v: self.s.sub_f64s(self.v, o.v) }
    }
}

impl<S: Simd> Mul for V<S> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self { s: self.s, v: self.s.mul_f64s(self.v, o.v) }
    }
}

impl<S: Simd> Div for V<S> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        Self { s: self.s, v: self.s.div_f64s(self.v, o.v) }
    }
}

impl<S: Simd> Neg for V<S> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self { s: self.s, v: self.s.neg_f64s(self.v) }
    }
}

/// A 3-vector per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct V3<S: Simd> {
    pub x: V<S>,
    pub y: V<S>,
    pub z: V<S>,
}

impl<S: Simd> V3<S> {
    #[inline(always)]
    pub(crate) fn new(x: V<S>, y: V<S>, z: V<S>) -> Self {
        Self { x, y, z }
    }

    #[inline(always)]
    pub(crate) fn splat(s: S, v: linalg::DVec3) -> Self {
        Self::new(V::splat(s, v.x), V::splat(s, v.y), V::splat(s, v.z))
    }

    /// glam's `DVec3::cross`, lane-wise, in its operation order (fused: `a·b − (c·d)`).
    #[inline(always)]
    pub(crate) fn cross(self, o: Self) -> Self {
        Self::new(
            self.y.mul_sub(o.z, o.y * self.z),
            self.z.mul_sub(o.x, o.z * self.x),
            self.x.mul_sub(o.y, o.x * self.y),
        )
    }

    /// `self · k` per lane.
    #[inline(always)]
    pub(crate) fn scale(self, k: V<S>) -> Self {
        Self::new(self.x * k, self.y * k, self.z * k)
    }

    /// `self · k + o` per lane, fused.
    #[inline(always)]
    pub(crate) fn scale_add(self, k: V<S>, o: Self) -> Self {
        Self::new(self.x.mul_add(k, o.x), self.y.mul_add(k, o.y), self.z.mul_add(k, o.z))
    }

    /// `self · k − o` per lane, fused.
    #[inline(always)]
    pub(crate) fn scale_sub(self, k: V<S>, o: Self) -> Self {
        Self::new(self.x.mul_sub(k, o.x), self.y.mul_sub(k, o.y), self.z.mul_sub(k, o.z))
    }

    /// Quantities `k..k + 3` of a group-local scratch buffer ([`V::load_scratch`]).
    #[inline(always)]
    pub(crate) fn load_scratch(s: S, buf: &[f64], k: usize) -> Self {
        Self::new(V::load_scratch(s, buf, k), V::load_scratch(s, buf, k + 1), V::load_scratch(s, buf, k + 2))
    }

    /// Stores into quantities `k..k + 3` of a group-local scratch buffer.
    #[inline(always)]
    pub(crate) fn store_scratch(self, buf: &mut [f64], k: usize) {
        self.x.store_scratch(buf, k);
        self.y.store_scratch(buf, k + 1);
        self.z.store_scratch(buf, k + 2);
    }
}

impl<S: Simd> Add for V3<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<S: Simd> AddAssign for V3<S> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<S: Simd> Sub for V3<S> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

/// A 3 × 3 matrix of per-joint constants (columns, as glam's `DMat3`), applied lane-wise.
#[derive(Debug, Clone, Copy)]
pub(crate) struct M3<S: Simd> {
    pub x: V3<S>,
    pub y: V3<S>,
    pub z: V3<S>,
}

impl<S: Simd> M3<S> {
    #[inline(always)]
    pub(crate) fn splat(s: S, m: &linalg::DMat3) -> Self {
        Self { x: V3::splat(s, m.x_axis), y: V3::splat(s, m.y_axis), z: V3::splat(s, m.z_axis) }
    }

    /// glam's `DMat3 * DVec3`: `x·v.x + y·v.y + z·v.z` (fused).
    #[inline(always)]
    pub(crate) fn mul(&self, v: V3<S>) -> V3<S> {
        self.z.scale_add(v.z, self.y.scale_add(v.y, self.x.scale(v.x)))
    }
}

/// A joint's twist α as the kernels apply `Rx(α)`, decided once per joint: where sin α or
/// cos α is within [`Twist::TINY`] of zero (α = 0, ±π/2, π, whose cosine or sine rounds to
/// about 6e-17 in f64, not 0) it is taken as an exact zero, and `Rx(α)` becomes the identity
/// or a swap with a sign change instead of four multiplications. This changes a result by at
/// most about 1e-16 of its scale: the scalar kernels multiply by the 6e-17.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Twist {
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
    pub(crate) const TINY: f64 = 1e-15;

    /// The twist of sin α = `sa`, cos α = `ca`.
    pub(crate) fn of(sa: f64, ca: f64) -> Self {
        if sa.abs() <= Self::TINY {
            if ca > 0.0 { Self::Zero } else { Self::Pi }
        } else if ca.abs() <= Self::TINY {
            if sa > 0.0 { Self::Plus } else { Self::Minus }
        } else {
            Self::General
        }
    }

    /// The twist of `joint` with the (sin α, cos α) the kernels compute with.
    pub(crate) fn of_joint(joint: &dh_model::Joint) -> (Self, f64, f64) {
        let tw = Self::of(joint.sin_alpha(), joint.cos_alpha());
        let (sa, ca) = tw.sin_cos(joint.sin_alpha(), joint.cos_alpha());
        (tw, sa, ca)
    }

    /// The (sin α, cos α) the kernels compute with: exact where the twist is special.
    pub(crate) fn sin_cos(self, sa: f64, ca: f64) -> (f64, f64) {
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
    pub(crate) fn rx<S: Simd>(self, sa: V<S>, ca: V<S>, y: V<S>, z: V<S>) -> (V<S>, V<S>) {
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
    pub(crate) fn rx_t<S: Simd>(self, sa: V<S>, ca: V<S>, y: V<S>, z: V<S>) -> (V<S>, V<S>) {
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
pub(crate) enum K<S: Simd> {
    Zero,
    Val { v: V<S>, neg: V<S> },
}

impl<S: Simd> K<S> {
    /// The constant `x` in every lane (`Zero` where x = 0).
    #[inline(always)]
    pub(crate) fn splat(s: S, x: f64) -> Self {
        if x == 0.0 { Self::Zero } else { Self::Val { v: V::splat(s, x), neg: V::splat(s, -x) } }
    }

    /// The lanes `v`.
    #[inline(always)]
    pub(crate) fn lanes(v: V<S>) -> Self {
        Self::Val { v, neg: -v }
    }

    /// `a·ka − b·kb`.
    #[inline(always)]
    fn prod_diff(a: V<S>, ka: Self, b: V<S>, kb: Self, zero: V<S>) -> V<S> {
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
pub(crate) struct KV3<S: Simd> {
    pub x: K<S>,
    pub y: K<S>,
    pub z: K<S>,
}

impl<S: Simd> KV3<S> {
    /// `u × self`, the products with known zeros left out.
    #[inline(always)]
    pub(crate) fn rcross(&self, u: V3<S>, zero: V<S>) -> V3<S> {
        V3::new(
            K::prod_diff(u.y, self.z, u.z, self.y, zero),
            K::prod_diff(u.z, self.x, u.x, self.z, zero),
            K::prod_diff(u.x, self.y, u.y, self.x, zero),
        )
    }

    /// `self × u` = −(u × self): (ry·uz − rz·uy, rz·ux − rx·uz, rx·uy − ry·ux).
    #[inline(always)]
    pub(crate) fn cross(&self, u: V3<S>, zero: V<S>) -> V3<S> {
        V3::new(
            K::prod_diff(u.z, self.y, u.y, self.z, zero),
            K::prod_diff(u.x, self.z, u.z, self.x, zero),
            K::prod_diff(u.y, self.x, u.x, self.y, zero),
        )
    }
}

/// Which lane width the kernels run at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Lanes {
    /// The widest the CPU supports, detected at run time: on x86-64 AVX-512's 8 lanes, else
    /// AVX2 + FMA's 4, else SSE 4.2's 2 ([`Lanes::Sse42`]); NEON's 2 on aarch64; else one lane.
    #[default]
    Auto,
    /// AVX2 + FMA's 4 lanes on an x86-64 CPU that has them, also where it has AVX-512 (whose
    /// 8 lanes [`Lanes::Auto`] takes): to test or time the AVX2 kernels on such a CPU, or to run
    /// them where AVX-512 lowers the clock. Without AVX2 + FMA, and on other architectures,
    /// the same as [`Lanes::Auto`].
    Avx2,
    /// x86-64-v2's SSE 4.2: 2 lanes, multiplies and adds not fused (the one-lane kernels'
    /// rounding). [`Lanes::Auto`] takes it on an x86-64 CPU without AVX2 + FMA (older or
    /// low-power ones, such as the Atom and Celeron cores of many embedded controllers); this
    /// forces it where the CPU has wider lanes, to test or time it. Without SSE 4.2, and on
    /// other architectures, the same as [`Lanes::Auto`].
    Sse42,
    /// The same SIMD-kernel source at one lane (pulp's `Scalar`): for tests and comparisons.
    One,
    /// No SIMD kernel: every row through the scalar crates' kernels (the reference path).
    PerRow,
}

impl Lanes {
    /// The configurations evaluated side by side, one per lane, at this choice on this CPU:
    /// 8 (AVX-512), 4 (AVX2 + FMA), 2 (SSE 4.2, NEON), 1 ([`Lanes::One`], [`Lanes::PerRow`], a
    /// CPU without any of them).
    ///
    /// ```
    /// use batch::Lanes;
    /// assert_eq!(Lanes::One.width(), 1);
    /// assert!(Lanes::Avx2.width() <= Lanes::Auto.width());
    /// ```
    #[must_use]
    pub fn width(self) -> usize {
        if self == Self::PerRow { 1 } else { lane_count(self) }
    }
}

/// The lane count of the width `lanes` selects.
pub(crate) fn lane_count(lanes: Lanes) -> usize {
    struct Count;
    impl pulp::WithSimd for Count {
        type Output = usize;
        #[inline(always)]
        fn with_simd<S: Simd>(self, _: S) -> usize {
            V::<S>::LANES
        }
    }
    dispatch(lanes, Count)
}

/// Runs `op` at the width `lanes` selects.
#[inline]
pub(crate) fn dispatch<Op: pulp::WithSimd>(lanes: Lanes, op: Op) -> Op::Output {
    #[cfg(target_arch = "x86_64")]
    {
        use pulp::x86::{V2, V3};
        let detected = pulp::Arch::new();
        match lanes {
            Lanes::One => op.with_simd(pulp::Scalar::new()),
            Lanes::Avx2 if let Some(avx2) = V3::try_new() => Simd::vectorize(avx2, op),
            Lanes::Sse42 if let Some(sse) = V2::try_new() => Simd::vectorize(sse, op),
            // pulp's detection goes from AVX-512 and AVX2 straight to one lane
            _ if matches!(detected, pulp::Arch::Scalar)
                && let Some(sse) = V2::try_new() =>
            {
                Simd::vectorize(sse, op)
            }
            _ => detected.dispatch(op),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    match lanes {
        Lanes::One => op.with_simd(pulp::Scalar::new()),
        _ => pulp::Arch::new().dispatch(op),
    }
}

/// `buf[k·CHUNK_ROWS + r] = aos[r·width + k]` for the `rows` rows of a chunk, padding the
/// lanes past `rows` up to `padded` with `pad` (finite, so that padded lanes compute
/// harmlessly).
///
/// Row by row (contiguous reads), with the row length a compile-time constant for the widths
/// of real arms (1 to 8 joints), so that a row is a fixed-size array and its values go to their
/// columns without a loop: about 0.8 cycles per value, against 3.6 for the column-by-column
/// strided reads this replaced.
#[inline(always)]
pub(crate) fn to_soa(aos: &[f64], width: usize, rows: usize, padded: usize, pad: f64, buf: &mut [f64]) {
    match width {
        1 => to_soa_n::<1>(aos, rows, padded, pad, buf),
        2 => to_soa_n::<2>(aos, rows, padded, pad, buf),
        3 => to_soa_n::<3>(aos, rows, padded, pad, buf),
        4 => to_soa_n::<4>(aos, rows, padded, pad, buf),
        5 => to_soa_n::<5>(aos, rows, padded, pad, buf),
        6 => to_soa_n::<6>(aos, rows, padded, pad, buf),
        7 => to_soa_n::<7>(aos, rows, padded, pad, buf),
        8 => to_soa_n::<8>(aos, rows, padded, pad, buf),
        _ => {
            let (cols, _) = buf[..width * CHUNK_ROWS].as_chunks_mut::<CHUNK_ROWS>();
            for (r, row) in aos[..rows * width].chunks_exact(width).enumerate() {
                for (&x, col) in row.iter().zip(cols.iter_mut()) {
                    col[r] = x;
                }
            }
            pad_columns(width, rows, padded, pad, buf);
        }
    }
}

/// [`to_soa`] of rows of `N` values.
#[inline(always)]
fn to_soa_n<const N: usize>(aos: &[f64], rows: usize, padded: usize, pad: f64, buf: &mut [f64]) {
    let (cols, _) = buf[..N * CHUNK_ROWS].as_chunks_mut::<CHUNK_ROWS>();
    let (src, _) = aos[..rows * N].as_chunks::<N>();
    for (r, row) in src.iter().enumerate() {
        for k in 0..N {
            cols[k][r] = row[k];
        }
    }
    pad_columns(N, rows, padded, pad, buf);
}

/// Lanes `rows..padded` of the first `width` columns set to `pad`.
#[inline(always)]
fn pad_columns(width: usize, rows: usize, padded: usize, pad: f64, buf: &mut [f64]) {
    if rows < padded {
        for k in 0..width {
            buf[k * CHUNK_ROWS + rows..k * CHUNK_ROWS + padded].fill(pad);
        }
    }
}

/// θ_i and d_i (SoA, `Joint::dh_variables`) of the chunk's `rows` rows of `q` (rows × n),
/// the lanes past `rows` up to `padded` at q = 0.
#[inline(always)]
pub(crate) fn dh_soa(robot: &dh_model::Robot, q: &[f64], rows: usize, padded: usize, theta: &mut [f64], d: &mut [f64]) {
    // q_i into θ's columns ([`to_soa`]), then moved to d_i for the prismatic joints
    to_soa(q, robot.dof(), rows, padded, 0.0, theta);
    for (i, j) in robot.joints().iter().enumerate() {
        let col = i * CHUNK_ROWS..i * CHUNK_ROWS + padded;
        let (t, dd) = (&mut theta[col.clone()], &mut d[col]);
        let offset = j.offset();
        if j.is_revolute() {
            t.iter_mut().for_each(|x| *x += offset);
            dd.fill(j.d());
        } else {
            dd.iter_mut().zip(t.iter()).for_each(|(x, &v)| *x = v + offset);
            t.fill(j.theta());
        }
    }
}

/// `sin`, `cos` of the first `padded` lanes of the `n` quantities of the SoA buffer `theta`
/// (`fused`: `linalg::fast_sin_cos_slice_fused`, inlined: called inside a dispatched kernel,
/// its loop vectorises at the kernel's width with fused multiply-adds; within 2 ulp of
/// `f64::sin_cos` as the scalar kernels' unfused form, `linalg::fast_sin_cos_slice`, taken
/// where `fused` is false). At one lane (pulp's `Scalar`, which has no multiply-add
/// instruction to rely on: `f64::mul_add` there is libm's software `fma`, which made the
/// one-lane kernels 3× slower than the scalar kernels) always the unfused form.
#[inline(always)]
pub(crate) fn sin_cos_soa<S: Simd>(
    n: usize,
    padded: usize,
    fused: bool,
    theta: &[f64],
    sin: &mut [f64],
    cos: &mut [f64],
) {
    for i in 0..n {
        let col = i * CHUNK_ROWS..i * CHUNK_ROWS + padded;
        let (t, s, c) = (&theta[col.clone()], &mut sin[col.clone()], &mut cos[col]);
        if !fused || !fuses::<S>() {
            linalg::fast_sin_cos_slice(t, s, c);
        } else {
            linalg::fast_sin_cos_slice_fused(t, s, c);
        }
    }
}

/// The inverse of [`to_soa`] for the first `rows` rows, row by row (contiguous writes), the
/// row a fixed-size array for 1 to 8 values.
#[inline(always)]
pub(crate) fn from_soa(buf: &[f64], width: usize, rows: usize, aos: &mut [f64]) {
    match width {
        1 => from_soa_n::<1>(buf, rows, aos),
        2 => from_soa_n::<2>(buf, rows, aos),
        3 => from_soa_n::<3>(buf, rows, aos),
        4 => from_soa_n::<4>(buf, rows, aos),
        5 => from_soa_n::<5>(buf, rows, aos),
        6 => from_soa_n::<6>(buf, rows, aos),
        7 => from_soa_n::<7>(buf, rows, aos),
        8 => from_soa_n::<8>(buf, rows, aos),
        _ => {
            let (cols, _) = buf[..width * CHUNK_ROWS].as_chunks::<CHUNK_ROWS>();
            for (r, row) in aos[..rows * width].chunks_exact_mut(width).enumerate() {
                for (x, col) in row.iter_mut().zip(cols) {
                    *x = col[r];
                }
            }
        }
    }
}

/// [`from_soa`] of rows of `N` values.
#[inline(always)]
fn from_soa_n<const N: usize>(buf: &[f64], rows: usize, aos: &mut [f64]) {
    let (cols, _) = buf[..N * CHUNK_ROWS].as_chunks::<CHUNK_ROWS>();
    let (dst, _) = aos[..rows * N].as_chunks_mut::<N>();
    for (r, row) in dst.iter_mut().enumerate() {
        for k in 0..N {
            row[k] = cols[k][r];
        }
    }
}

/// Rows rounded up to a whole number of lane groups of `lanes` (≤ CHUNK_ROWS).
pub(crate) fn padded(rows: usize, lanes: usize) -> usize {
    rows.div_ceil(lanes) * lanes
}

/// Whether every value of `xs` is finite, at the widest width the CPU has (pulp's run-time
/// dispatch; the answer does not depend on the width): four independent accumulators of
/// `x·0 + acc` (NaN/∞ · 0 is NaN), so the pass runs at load throughput, not at the latency
/// of one dependency chain.
pub(crate) fn slice_finite(xs: &[f64]) -> bool {
    struct Finite<'a>(&'a [f64]);
    impl pulp::WithSimd for Finite<'_> {
        type Output = bool;
        #[inline(always)]
        fn with_simd<S: Simd>(self, s: S) -> bool {
            let (head, tail) = S::as_simd_f64s(self.0);
            let zero = s.splat_f64s(0.0);
            let mut acc = [zero; 4];
            let mut quads = head.chunks_exact(4);
            for quad in &mut quads {
                for (a, &x) in acc.iter_mut().zip(quad) {
                    *a = s.mul_add_e_f64s(x, zero, *a);
                }
            }
            for &x in quads.remainder() {
                acc[0] = s.mul_add_e_f64s(x, zero, acc[0]);
            }
            let sum = s.add_f64s(s.add_f64s(acc[0], acc[1]), s.add_f64s(acc[2], acc[3]));
            s.reduce_sum_f64s(sum).is_finite() && tail.iter().all(|x| x.is_finite())
        }
    }
    pulp::Arch::new().dispatch(Finite(xs))
}

/// The first NaN/∞ of `rows` rows of `width` values, as a row error (`first_row` the chunk's
/// first row in the call): one vectorised pass ([`slice_finite`]), the search only when it
/// finds one.
pub(crate) fn check_rows(
    what: &'static str,
    aos: &[f64],
    width: usize,
    first_row: usize,
) -> Result<(), crate::BatchError> {
    if slice_finite(aos) {
        return Ok(());
    }
    match aos.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(crate::BatchError::Input {
            row: first_row + i / width,
            source: linalg::InputError::NonFinite { what, index: i % width, value: aos[i] },
        }),
    }
}

/// The first NaN/∞ of a forward-dynamics chunk's `q`, `qd`, `tau` (rows × n each): the
/// lowest row's, q before q̇ before τ within a row.
pub(crate) fn check_states(
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    n: usize,
    first_row: usize,
) -> Result<(), crate::BatchError> {
    if slice_finite(q) && slice_finite(qd) && slice_finite(tau) {
        return Ok(());
    }
    first_bad_row([
        check_rows("q", q, n, first_row),
        check_rows("qd", qd, n, first_row),
        check_rows("tau", tau, n, first_row),
    ])
}

/// The error of the lowest row among `checks` (the earlier argument on a tie), if any.
pub(crate) fn first_bad_row<const K: usize>(
    checks: [Result<(), crate::BatchError>; K],
) -> Result<(), crate::BatchError> {
    let mut first: Option<crate::BatchError> = None;
    for e in checks.into_iter().filter_map(Result::err) {
        if first.as_ref().is_none_or(|f| e.row() < f.row()) {
            first = Some(e);
        }
    }
    first.map_or(Ok(()), Err)
}

#[cfg(test)]
mod tests {
    use linalg::DVec3;

    use super::*;

    fn v(x: f64) -> V<pulp::Scalar> {
        V::splat(pulp::Scalar::new(), x)
    }

    fn x(v: V<pulp::Scalar>) -> f64 {
        v.v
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

    /// The cross products of [`KV3`] equal `V3::cross` for every pattern of zero components.
    #[test]
    fn sparse_cross_products_equal_the_full_ones() {
        let s = pulp::Scalar::new();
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
