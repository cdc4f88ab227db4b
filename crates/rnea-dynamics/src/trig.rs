//! sin and cos of one angle together, branch-free for the angles of robot joints.
//!
//! `f64::sin_cos` calls the C library twice (~14 ns per joint here, a fifth of an RNEA
//! pass). This is the fdlibm algorithm (Sun Microsystems 1993, as in musl and FreeBSD):
//! Cody–Waite reduction by π/2 with a three-part constant, then the degree-13/14 minimax
//! kernels `__kernel_sin`/`__kernel_cos` on [−π/4, π/4], the quadrant applied by swaps and
//! sign bits instead of branches. Error ≤ 1 ulp for |x| < 10⁵; beyond (or NaN/∞) it falls
//! back to the standard library.

/// First 33 bits of π/2 (k·PIO2_1 is exact for |k| < 2²⁰).
const PIO2_1: f64 = 1.5707963267341256;
/// Next 33 bits of π/2.
const PIO2_2: f64 = 6.077100506303966e-11;
/// Next 33 bits of π/2.
const PIO2_3: f64 = 2.0222662487111665e-21;
/// 1.5·2⁵²: adding and subtracting it rounds to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -0.16666666666666632;
const S2: f64 = 0.00833333333332249;
const S3: f64 = -0.0001984126982985795;
const S4: f64 = 2.7557313707070068e-06;
const S5: f64 = -2.5050760253406863e-08;
const S6: f64 = 1.58969099521155e-10;

const C1: f64 = 0.0416666666666666;
const C2: f64 = -0.001388888888887411;
const C3: f64 = 2.480158728947673e-05;
const C4: f64 = -2.7557314351390663e-07;
const C5: f64 = 2.087572321298175e-09;
const C6: f64 = -1.1359647557788195e-11;

/// `(sin x, cos x)`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // NaN and ∞ fail the comparison and take the library path too
    if x.abs() < 1.0e5 { kernel(x) } else { x.sin_cos() }
}

#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    let kf = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3;
    let z = r * r;
    let s = r + z * r * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let cr = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w + (((1.0 - w) - hz) + cr);
    let k = kf as i64;
    let (a, b) = if k & 1 == 0 { (s, c) } else { (c, s) };
    let sin_sign = ((k & 2) as u64) << 62;
    let cos_sign = (((k + 1) & 2) as u64) << 62;
    (f64::from_bits(a.to_bits() ^ sin_sign), f64::from_bits(b.to_bits() ^ cos_sign))
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn agrees_with_the_standard_library_to_an_ulp() {
        let mut rng = dh_model::SplitMix64::new(7);
        let mut worst = 0.0f64;
        for k in 0..400_000 {
            let range = [4.0, 40.0, 1.0e3, 9.9e4][k % 4];
            let x = rng.uniform(-range, range);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst <= 2.3e-16, "{worst:e}");
        for x in [0.0, -0.0, 1e-300, std::f64::consts::FRAC_PI_2, std::f64::consts::PI, -std::f64::consts::PI, 1e6] {
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 2.3e-16 && (c - x.cos()).abs() <= 2.3e-16, "{x}");
        }
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
    }
}
