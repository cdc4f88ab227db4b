//! `X = A·B` for the small dense products of
//! [`forward_dynamics_derivatives`](crate::forward_dynamics_derivatives) (∂q̈/∂x = −M⁻¹·∂τ/∂x):
//! a register-blocked kernel with fused multiply-adds at the SIMD width pulp detects at run
//! time.

use pulp::{Simd, WithSimd};

/// `x = a·b` and `y = a·c`: `a` n × n column-major with leading dimension `ld` (a multiple of
/// the SIMD width that [`SpdInverse::sweep`](crate::spd_inverse::SpdInverse::sweep) ran at,
/// rows from n to `ld` zero), `b`, `c`, `x`, `y` n × n column-major.
///
/// Blocks of 2 SIMD vectors of rows × 4 columns of the result are accumulated in 8 registers
/// over the columns of `a` (per step: 2 loads of a's column, 4 broadcasts of b's entries, 8
/// fused multiply-adds), then stored; the last rows by a masked store. 2n³ multiply-adds.
pub(crate) fn matmul2(a: &[f64], ld: usize, [b, c]: [&[f64]; 2], [x, y]: [&mut [f64]; 2], n: usize) {
    pulp::Arch::new().dispatch(Matmul2 { a, ld, b, c, x, y, n });
}

struct Matmul2<'a> {
    a: &'a [f64],
    ld: usize,
    b: &'a [f64],
    c: &'a [f64],
    x: &'a mut [f64],
    y: &'a mut [f64],
    n: usize,
}

impl WithSimd for Matmul2<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { a, ld, b, c, x, y, n } = self;
        debug_assert!(ld % S::F64_LANES == 0 && ld >= n);
        matmul(s, &a[..ld * n], ld, b, x, n);
        matmul(s, &a[..ld * n], ld, c, y, n);
    }
}

/// `x = a·b`, `a` with leading dimension `p` (a multiple of the lane count, zero rows past n).
#[inline(always)]
pub(crate) fn matmul<S: Simd>(s: S, a: &[f64], p: usize, b: &[f64], x: &mut [f64], n: usize) {
    let mut j0 = 0;
    while j0 + 4 <= n {
        columns::<S, 4>(s, a, p, b, x, n, j0);
        j0 += 4;
    }
    match n - j0 {
        3 => columns::<S, 3>(s, a, p, b, x, n, j0),
        2 => columns::<S, 2>(s, a, p, b, x, n, j0),
        1 => columns::<S, 1>(s, a, p, b, x, n, j0),
        _ => {}
    }
}

/// Columns j0 .. j0 + NC of `x = a·b`.
#[inline(always)]
fn columns<S: Simd, const NC: usize>(s: S, a: &[f64], p: usize, b: &[f64], x: &mut [f64], n: usize, j0: usize) {
    let lanes = S::F64_LANES;
    let b_cols: [&[f64]; NC] = std::array::from_fn(|c| &b[(j0 + c) * n..(j0 + c + 1) * n]);
    let mut r0 = 0;
    while r0 + 2 * lanes <= p {
        let mut acc = [[s.splat_f64s(0.0); 2]; NC];
        for k in 0..n {
            let (col, _) = S::as_simd_f64s(&a[k * p + r0..k * p + r0 + 2 * lanes]);
            let (a0, a1) = (col[0], col[1]);
            for c in 0..NC {
                let bk = s.splat_f64s(b_cols[c][k]);
                acc[c][0] = s.mul_add_f64s(a0, bk, acc[c][0]);
                acc[c][1] = s.mul_add_f64s(a1, bk, acc[c][1]);
            }
        }
        for c in 0..NC {
            let out = &mut x[(j0 + c) * n..(j0 + c + 1) * n];
            store(s, out, r0, lanes, acc[c][0]);
            store(s, out, r0 + lanes, lanes, acc[c][1]);
        }
        r0 += 2 * lanes;
    }
    if r0 < p {
        // one vector of rows left (p − r0 = lanes)
        let mut acc = [s.splat_f64s(0.0); NC];
        for k in 0..n {
            let (col, _) = S::as_simd_f64s(&a[k * p + r0..k * p + r0 + lanes]);
            let a0 = col[0];
            for c in 0..NC {
                acc[c] = s.mul_add_f64s(a0, s.splat_f64s(b_cols[c][k]), acc[c]);
            }
        }
        for c in 0..NC {
            let out = &mut x[(j0 + c) * n..(j0 + c + 1) * n];
            store(s, out, r0, lanes, acc[c]);
        }
    }
}

/// Stores v into rows r0 .. r0 + lanes of the column `out`, those below its end dropped.
#[inline(always)]
fn store<S: Simd>(s: S, out: &mut [f64], r0: usize, lanes: usize, v: S::f64s) {
    if r0 >= out.len() {
        return;
    }
    if r0 + lanes <= out.len() {
        S::as_mut_simd_f64s(&mut out[r0..r0 + lanes]).0[0] = v;
    } else {
        s.partial_store_f64s(&mut out[r0..], v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linalg::SplitMix64;

    /// Every column tail (n mod 4) and row tail (n mod the width), at the dispatched width and
    /// at one lane, against the plain triple loop.
    #[test]
    fn products_match_the_triple_loop() {
        let mut rng = SplitMix64::new(5);
        for n in 1usize..=19 {
            let ld = n.div_ceil(8) * 8;
            let mut a = vec![0.0; ld * n];
            for c in 0..n {
                for r in 0..n {
                    a[c * ld + r] = rng.uniform(-1.0, 1.0);
                }
            }
            let b: Vec<f64> = (0..n * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let c: Vec<f64> = (0..n * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
            for arch in [true, false] {
                let (mut x, mut y) = (vec![f64::NAN; n * n], vec![f64::NAN; n * n]);
                let op = Matmul2 { a: &a, ld, b: &b, c: &c, x: &mut x, y: &mut y, n };
                if arch {
                    pulp::Arch::new().dispatch(op);
                } else {
                    op.with_simd(pulp::Scalar::new());
                }
                for (rhs, out) in [(&b, &x), (&c, &y)] {
                    for j in 0..n {
                        for i in 0..n {
                            let want: f64 = (0..n).map(|k| a[k * ld + i] * rhs[j * n + k]).sum();
                            let got = out[j * n + i];
                            assert!(
                                (got - want).abs() < 1e-13 * n as f64,
                                "n = {n}, arch {arch}: [{i},{j}] {got} vs {want}"
                            );
                        }
                    }
                }
            }
        }
    }
}
