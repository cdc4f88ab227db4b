//! A fast, accurate `sin_cos` for joint angles.
//!
//! Forward kinematics needs the sine and cosine of every joint angle, and with the C library
//! (`f64::sin_cos`, glibc's `sincos`) they are a large share of its time. [`fast_sin_cos`]
//! reduces the argument once with two multiplies and evaluates both polynomials, branch-free
//! in the quadrant; [`fast_sin_cos_slice`] does it for a whole slice in a loop the compiler
//! vectorises. The benchmarks `sin_cos/*` in `benches/benches/kinematics.rs` (1000 angles in
//! [−π, π]) time `f64::sin_cos`, `fast_sin_cos` and the slice form side by side.
//!
//! Algorithm (fdlibm/musl, Sun Microsystems 1993, public domain):
//! * Cody–Waite reduction `x = k·π/2 + r`, |r| ≤ π/4, with π/2 split in 33-bit pieces so
//!   that `k·piece` is exact for |k| < 2²⁰; a second and third piece are used only when the
//!   first subtraction cancels many bits (x close to a multiple of π/2). The reduced argument
//!   is a double-double `y0 + y1`.
//! * fdlibm's minimax polynomials for sin (degree 13) and cos (degree 14) on [−π/4, π/4],
//!   taking the tail `y1` into account.
//! * Quadrant `k mod 4` selects and negates the two values without branches.
//!
//! For |x| > [`FAST_SIN_COS_LIMIT`], NaN and ±∞ it returns `f64::sin_cos(x)` exactly.

/// Largest |x| (rad) handled by the fast path of [`fast_sin_cos`]; beyond it, NaN and ∞ go
/// to `f64::sin_cos`. Far above any joint angle, far below the 2²⁰·π/2 for which the
/// three-piece reduction is exact.
pub const FAST_SIN_COS_LIMIT: f64 = 1.0e5;

/// 1.5·2⁵²: adding and subtracting it rounds to the nearest integer (no SSE4.1 `roundsd`
/// needed, so no libm call in portable builds).
const TOINT: f64 = 1.5 / f64::EPSILON;
/// 2/π.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// First 33 bits of π/2.
const PIO2_1: f64 = f64::from_bits(0x3ff921fb_54400000);
/// π/2 − PIO2_1.
const PIO2_1T: f64 = f64::from_bits(0x3dd0b461_1a626331);
/// Second 33 bits of π/2.
const PIO2_2: f64 = f64::from_bits(0x3dd0b461_1a600000);
/// π/2 − (PIO2_1 + PIO2_2).
const PIO2_2T: f64 = f64::from_bits(0x3ba3198a_2e037073);
/// Third 33 bits of π/2.
const PIO2_3: f64 = f64::from_bits(0x3ba3198a_2e000000);
/// π/2 − (PIO2_1 + PIO2_2 + PIO2_3).
const PIO2_3T: f64 = f64::from_bits(0x397b839a_252049c1);

// sin(x) ≈ x + S1·x³ + … + S6·x¹³ on [−π/4, π/4] (fdlibm k_sin.c, its exact bit patterns)
const S1: f64 = f64::from_bits(0xbfc55555_55555549);
const S2: f64 = f64::from_bits(0x3f811111_1110f8a6);
const S3: f64 = f64::from_bits(0xbf2a01a0_19c161d5);
const S4: f64 = f64::from_bits(0x3ec71de3_57b1fe7d);
const S5: f64 = f64::from_bits(0xbe5ae5e6_8a2b9ceb);
const S6: f64 = f64::from_bits(0x3de5d93a_5acfd57c);

// cos(x) ≈ 1 − x²/2 + C1·x⁴ + … + C6·x¹⁴ on [−π/4, π/4] (fdlibm k_cos.c, its exact bit patterns)
const C1: f64 = f64::from_bits(0x3fa55555_5555554c);
const C2: f64 = f64::from_bits(0xbf56c16c_16c15177);
const C3: f64 = f64::from_bits(0x3efa01a0_19cb1590);
const C4: f64 = f64::from_bits(0xbe927e4f_809c52ad);
const C5: f64 = f64::from_bits(0x3e21ee9e_bdb4b1c4);
const C6: f64 = f64::from_bits(0xbda8fae9_be8838d4);

#[inline(always)]
fn biased_exponent(x: f64) -> i64 {
    ((x.to_bits() >> 52) & 0x7ff) as i64
}

/// `x = k·π/2 + y0 + y1` with |y0 + y1| ≤ π/4 (a little more after rounding of k), for
/// |x| ≤ [`FAST_SIN_COS_LIMIT`]. Returns `(k, y0, y1)`.
#[inline(always)]
fn rem_pio2(x: f64) -> (i64, f64, f64) {
    let f = x * INV_PIO2 + TOINT - TOINT;
    let k = f as i64;
    let mut r = x - f * PIO2_1; // exact: k·PIO2_1 has ≤ 53 bits and is close to x
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = biased_exponent(x);
    if ex - biased_exponent(y0) > 16 {
        // x is close to a multiple of π/2: 33 more bits of π/2
        (r, w, y0) = next_piece(r, f, PIO2_2, PIO2_2T);
        if ex - biased_exponent(y0) > 49 {
            // very close: the last piece (118 bits of π/2 in all)
            (r, w, y0) = next_piece(r, f, PIO2_3, PIO2_3T);
        }
    }
    let y1 = (r - y0) - w;
    (k, y0, y1)
}

/// One more piece `p` (its tail `tail`) of π/2 taken off the remainder `r` of `x − f·π/2`
/// (fdlibm's `__ieee754_rem_pio2`, medium case): the new remainder, the correction `w` and
/// the head `y0 = r − w`.
#[inline(always)]
fn next_piece(r: f64, f: f64, p: f64, tail: f64) -> (f64, f64, f64) {
    let w = f * p;
    let rn = r - w;
    let w = f * tail - ((r - rn) - w);
    (rn, w, rn - w)
}

/// sin(x + y) for |x| ≤ π/4, |y| ≤ ulp(x)/2 (fdlibm `__kernel_sin` with iy = 1). `FUSED`:
/// the polynomial and the tail with fused multiply-adds (fewer roundings, fewer operations
/// where the CPU has FMA; a libm call per `mul_add` where it does not).
#[inline(always)]
fn kernel_sin<const FUSED: bool>(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    if FUSED {
        let r = z.mul_add(z.mul_add(z.mul_add(z.mul_add(S6, S5), S4), S3), S2);
        let nv = -v;
        x - nv.mul_add(S1, z.mul_add(nv.mul_add(r, 0.5 * y), -y))
    } else {
        let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    }
}

/// cos(x + y) for |x| ≤ π/4, |y| ≤ ulp(x)/2 (fdlibm/musl `__cos`), `FUSED` as
/// [`kernel_sin`].
#[inline(always)]
fn kernel_cos<const FUSED: bool>(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    // z·r − x·y with r the polynomial
    let zr_xy = if FUSED {
        let lo = z.mul_add(z.mul_add(C3, C2), C1);
        let hi = z.mul_add(z.mul_add(C6, C5), C4);
        z.mul_add((w * w).mul_add(hi, z * lo), -(x * y))
    } else {
        let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
        z * r - x * y
    };
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + zr_xy)
}

/// `(sin x, cos x)`, as `f64::sin_cos` but faster (and faster still in the slice form,
/// [`fast_sin_cos_slice`]; see the `sin_cos/*` benchmarks).
///
/// For |x| ≤ [`FAST_SIN_COS_LIMIT`], fdlibm's reduction and kernels. The tests compare every
/// value with the platform's `f64::sin_cos`: at most 2 ulp apart on every point they try
/// (multiples of π/4 and their neighbours, tiny and subnormal values, about five million
/// random points), and more than 1 ulp apart on at most 50 of the random ones. Beyond the
/// limit, and for NaN and ±∞, it returns exactly `f64::sin_cos(x)`.
/// `fast_sin_cos(-0.0) = (-0.0, 1.0)`.
///
/// ```
/// let (s, c) = linalg::fast_sin_cos(0.5);
/// assert!((s - 0.5f64.sin()).abs() <= f64::EPSILON * s.abs());
/// assert!((c - 0.5f64.cos()).abs() <= f64::EPSILON * c.abs());
/// ```
#[inline]
#[must_use]
pub fn fast_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= FAST_SIN_COS_LIMIT {
        let (k, y0, y1) = rem_pio2(x);
        quadrant(k as u64, kernel_sin::<false>(y0, y1), kernel_cos::<false>(y0, y1))
    } else {
        // beyond the limit, NaN, ±∞
        x.sin_cos()
    }
}

/// `(sin x, cos x)` from `s = sin r`, `c = cos r` with `x = k·π/2 + r`: `(s, c)`, `(c, −s)`,
/// `(−s, −c)`, `(−c, s)` for k mod 4 = 0, 1, 2, 3, without branches. Only the low two bits
/// of `k` are read (two's complement).
#[inline(always)]
fn quadrant(k: u64, s: f64, c: f64) -> (f64, f64) {
    let swap = (k & 1).wrapping_neg(); // all ones when k is odd
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = (k & 2) << 62;
    let cos_sign = (k.wrapping_add(1) & 2) << 62;
    (f64::from_bits(sin_bits ^ sin_sign), f64::from_bits(cos_bits ^ cos_sign))
}

/// The branch-free body of [`fast_sin_cos_slice`]: the one-piece reduction and both kernels.
/// Returns `(sin, cos, exact)`; where `exact` is false (x near a multiple of π/2, |x| beyond
/// the limit, NaN, ∞) the values are to be recomputed by [`fast_sin_cos`].
#[inline(always)]
fn sin_cos_one_piece<const FUSED: bool>(x: f64) -> (f64, f64, bool) {
    let t = x * INV_PIO2 + TOINT;
    let f = t - TOINT;
    // k mod 4 is in the low bits of t's significand (two's complement)
    let k = t.to_bits();
    let r = x - f * PIO2_1;
    let w = f * PIO2_1T;
    let y0 = r - w;
    let y1 = (r - y0) - w;
    // |y0| ≥ 2⁻¹⁶·|x| implies an exponent difference ≤ 16: the one-piece reduction of fdlibm
    let exact = x.abs() <= FAST_SIN_COS_LIMIT && y0.abs() >= x.abs() * (1.0 / 65536.0);
    let (s, c) = quadrant(k, kernel_sin::<FUSED>(y0, y1), kernel_cos::<FUSED>(y0, y1));
    (s, c, exact)
}

/// `sin[i], cos[i] = fast_sin_cos(x[i])` for a whole slice, bit for bit the values of
/// [`fast_sin_cos`], with a loop body the compiler vectorises: the common case (x not within
/// 2⁻¹⁶·|x| of a multiple of π/2) is computed for every element without branches, and the
/// few others are redone one by one.
///
/// Only the first `min(x.len(), sin.len(), cos.len())` elements are used.
///
/// ```
/// let x = [0.1, -2.0, 3.0];
/// let (mut s, mut c) = ([0.0; 3], [0.0; 3]);
/// linalg::fast_sin_cos_slice(&x, &mut s, &mut c);
/// assert_eq!((s[1], c[1]), linalg::fast_sin_cos(-2.0));
/// ```
// always inlined: the SIMD kernels of the batch crate call it inside pulp's dispatched
// target-feature region, where the loop then vectorises at that width (AVX-512: 8 lanes)
// instead of the baseline SSE2 width of an out-of-line copy
#[inline(always)]
pub fn fast_sin_cos_slice(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    sin_cos_slice::<false>(x, sin, cos);
}

/// [`fast_sin_cos_slice`] with the polynomials evaluated by fused multiply-adds: within 2 ulp
/// of `f64::sin_cos` like [`fast_sin_cos`] (not bit for bit equal to it), with about a sixth
/// fewer operations. For callers that run where the CPU has FMA (inside a SIMD kernel's
/// target-feature region: the batch crate's lane kernels); elsewhere each multiply-add is a
/// libm call, correct but slow. The points near multiples of π/2, beyond the limit, NaN and
/// ∞ are those of [`fast_sin_cos`].
///
/// ```
/// let (mut s, mut c) = ([0.0; 2], [0.0; 2]);
/// linalg::fast_sin_cos_slice_fused(&[0.5, -2.0], &mut s, &mut c);
/// assert!((s[1] - (-2.0f64).sin()).abs() <= 2.0 * f64::EPSILON);
/// ```
#[inline(always)]
pub fn fast_sin_cos_slice_fused(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    sin_cos_slice::<true>(x, sin, cos);
}

#[inline(always)]
fn sin_cos_slice<const FUSED: bool>(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let n = x.len().min(sin.len()).min(cos.len());
    let (x, sin, cos) = (&x[..n], &mut sin[..n], &mut cos[..n]);
    let mut all_exact = true;
    for i in 0..n {
        let (s, c, exact) = sin_cos_one_piece::<FUSED>(x[i]);
        sin[i] = s;
        cos[i] = c;
        all_exact &= exact;
    }
    if !all_exact {
        for i in 0..n {
            if !sin_cos_one_piece::<FUSED>(x[i]).2 {
                (sin[i], cos[i]) = fast_sin_cos(x[i]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng, rngs::StdRng};
    use std::f64::consts::{FRAC_PI_2, PI};

    /// Distance in units in the last place between two finite doubles (+0 and −0 are 0 apart).
    fn ulps(a: f64, b: f64) -> u64 {
        key(a).abs_diff(key(b))
    }

    /// Position of a double on the integer line of all doubles (monotonic; ±0 both at 0).
    fn key(x: f64) -> i64 {
        let b = x.to_bits() as i64;
        if b < 0 { i64::MIN - b } else { b }
    }

    /// The double `steps` places after `x` on that line.
    fn step(x: f64, steps: i64) -> f64 {
        let k = key(x) + steps;
        f64::from_bits(if k < 0 { (i64::MIN - k) as u64 } else { k as u64 })
    }

    fn check(x: f64, worst: &mut (u64, f64)) {
        let (s, c) = fast_sin_cos(x);
        let (s0, c0) = x.sin_cos();
        let d = ulps(s, s0).max(ulps(c, c0));
        assert!(d <= 2, "x = {x:e} ({:#x}): sin {s:e} vs {s0:e}, cos {c:e} vs {c0:e}", x.to_bits());
        if d > worst.0 {
            *worst = (d, x);
        }
    }

    #[test]
    fn edge_cases() {
        assert_eq!(fast_sin_cos(0.0), (0.0, 1.0));
        let (s, c) = fast_sin_cos(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = fast_sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        // beyond the limit: exactly the platform's values
        for x in [1.0e5 + 1.0, -3.0e7, 1e300, f64::MAX, -f64::MAX, 2.0f64.powi(60)] {
            let (s, c) = fast_sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert_eq!((s.to_bits(), c.to_bits()), (s0.to_bits(), c0.to_bits()), "{x}");
        }
        let mut worst = (0, 0.0);
        // subnormals, tiny values, the limit itself
        for x in [5e-324, -5e-324, 1e-310, 1e-300, 1e-20, 1e-8, FAST_SIN_COS_LIMIT, -FAST_SIN_COS_LIMIT] {
            check(x, &mut worst);
        }
        // ±π, multiples of π/2 and π/4 and their neighbours a few ulps away
        for k in -64i32..=64 {
            for base in [f64::from(k) * FRAC_PI_2, f64::from(k) * PI / 4.0, f64::from(k) * PI] {
                for i in -8..=8 {
                    check(step(base, i), &mut worst);
                }
            }
        }
        // the doubles nearest to multiples of π/2 up to the limit (heavy cancellation)
        for k in [1i64, 2, 3, 4, 5, 10, 100, 1000, 6_000, 36_263, 63_661] {
            check(k as f64 * FRAC_PI_2, &mut worst);
            check(-(k as f64) * FRAC_PI_2, &mut worst);
        }
        assert_eq!(step(-0.0, 1), 5e-324);
        assert_eq!(step(0.0, -1), -5e-324);
        assert_eq!(fast_sin_cos(PI).0, PI.sin());
        assert_eq!(fast_sin_cos(FRAC_PI_2).1, FRAC_PI_2.cos());
    }

    #[test]
    fn slice_version_is_bitwise_equal() {
        let mut rng = StdRng::seed_from_u64(11);
        let mut x: Vec<f64> = (0..20_000)
            .map(|i| match i % 5 {
                0 => rng.random_range(-PI..PI),
                1 => rng.random_range(-1e4..1e4),
                2 => step(rng.random_range(-40i32..40) as f64 * FRAC_PI_2, rng.random_range(-3..=3)),
                3 => f64::from_bits(rng.random::<u64>()),
                _ => 10f64.powf(rng.random_range(-300.0..6.0)),
            })
            .collect();
        x.extend([0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, PI, -PI, FRAC_PI_2, 1e5, 1.000001e5]);
        for len in [0, 1, 2, 3, 7, x.len()] {
            let (mut s, mut c) = (vec![7.0; len], vec![7.0; len]);
            fast_sin_cos_slice(&x[x.len() - len..], &mut s, &mut c);
            for (i, &xi) in x[x.len() - len..].iter().enumerate() {
                let (s0, c0) = fast_sin_cos(xi);
                assert_eq!((s[i].to_bits(), c[i].to_bits()), (s0.to_bits(), c0.to_bits()), "x = {xi:e}");
            }
        }
        // shorter outputs: only the common prefix is written
        let (mut s, mut c) = ([9.0; 2], [9.0; 3]);
        fast_sin_cos_slice(&[0.5, 1.0, 2.0], &mut s, &mut c);
        assert_eq!(c[2], 9.0);
        assert_eq!((s[1], c[1]), fast_sin_cos(1.0));
    }

    /// The fused slice form: within 2 ulp of the platform's `sin_cos` on the points of
    /// [`slice_version_is_bitwise_equal`] and on 200 000 joint angles, at most 1 ulp from
    /// [`fast_sin_cos`], the special points (NaN, ∞, beyond the limit) exactly its values.
    #[test]
    fn fused_slice_version_is_within_two_ulp() {
        let mut rng = StdRng::seed_from_u64(12);
        let mut x: Vec<f64> = (0..200_000).map(|_| rng.random_range(-2.0 * PI..2.0 * PI)).collect();
        x.extend((0..20_000).map(|i| match i % 4 {
            0 => rng.random_range(-1e4..1e4),
            1 => step(rng.random_range(-40i32..40) as f64 * FRAC_PI_2, rng.random_range(-3..=3)),
            2 => f64::from_bits(rng.random::<u64>()),
            _ => 10f64.powf(rng.random_range(-300.0..6.0)),
        }));
        x.extend([0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, PI, -PI, FRAC_PI_2, 1e5, 1.000001e5]);
        let (mut s, mut c) = (vec![7.0; x.len()], vec![7.0; x.len()]);
        fast_sin_cos_slice_fused(&x, &mut s, &mut c);
        for (i, &xi) in x.iter().enumerate() {
            let (s1, c1) = fast_sin_cos(xi);
            if !xi.is_finite() || xi.abs() > FAST_SIN_COS_LIMIT {
                assert_eq!((s[i].to_bits(), c[i].to_bits()), (s1.to_bits(), c1.to_bits()), "x = {xi:e}");
                continue;
            }
            let (s0, c0) = xi.sin_cos();
            assert!(ulps(s[i], s0).max(ulps(c[i], c0)) <= 2, "x = {xi:e}: {} {} vs {s0} {c0}", s[i], c[i]);
            assert!(ulps(s[i], s1).max(ulps(c[i], c1)) <= 1, "x = {xi:e}: {} {} vs fast {s1} {c1}", s[i], c[i]);
        }
    }

    #[test]
    fn agrees_with_std_on_millions_of_points() {
        let mut rng = StdRng::seed_from_u64(0x5eed);
        let mut worst = (0u64, 0.0);
        let mut above_one = 0usize;
        let n = 1_000_000;
        let mut count = |x: f64, worst: &mut (u64, f64)| {
            let (s, c) = fast_sin_cos(x);
            let (s0, c0) = x.sin_cos();
            if ulps(s, s0).max(ulps(c, c0)) > 1 {
                above_one += 1;
            }
            check(x, worst);
        };
        // joint angles
        for _ in 0..n {
            count(rng.random_range(-2.0 * PI..2.0 * PI), &mut worst);
        }
        // wider range
        for _ in 0..n {
            count(rng.random_range(-200.0..200.0), &mut worst);
        }
        // log-uniform magnitudes from 1e-12 to the limit, both signs
        for _ in 0..n {
            let m = 10f64.powf(rng.random_range(-12.0..5.0));
            count(if rng.random::<bool>() { m } else { -m }, &mut worst);
        }
        // random bit patterns in range
        for _ in 0..n {
            let x = f64::from_bits(rng.random::<u64>());
            if x.abs() <= FAST_SIN_COS_LIMIT {
                count(x, &mut worst);
            }
        }
        // near multiples of π/2 up to the limit
        for _ in 0..n {
            let k = rng.random_range(-63_000i64..63_000);
            let x = k as f64 * FRAC_PI_2;
            count(step(x, rng.random_range(-2..=2)), &mut worst);
        }
        // at most 1 ulp from the platform's libm almost everywhere, never more than 2
        assert!(above_one * 100_000 <= 5 * n, "{above_one} points above 1 ulp (worst {worst:?})");
        println!("worst difference {} ulp at x = {:e}; {above_one} points above 1 ulp", worst.0, worst.1);
    }
}
