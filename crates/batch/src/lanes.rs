//! The lane width and its run-time dispatch ([`Lanes`], [`dispatch`]: `pulp::Arch`, and SSE
//! 4.2 below it on x86-64), the structure-of-arrays transposition of a chunk's rows
//! ([`to_soa`], [`from_soa`], [`dh_soa`]) and the finiteness checks of its inputs.
//!
//! The algorithms themselves are written once over `linalg::Real` in `kinematics` and
//! `rnea_dynamics`; inside the dispatched target features they run on `linalg::Pack<S>`, one
//! configuration per lane. Their buffers are SoA: quantity k of the chunk's rows at
//! `buf[k·CHUNK_ROWS ..]`, lane group g (rows g·L .. g·L + L) the g-th vector of that slice.
//! Where the CPU has a fused multiply-add (x86-64 v3/v4 and NEON; not SSE 4.2 and the
//! one-lane `Scalar`) `a·b + c` is fused, so the results match the one-state results to
//! rounding, not bit for bit (the tests allow 1e-14 relative).

use pulp::Simd;

use rnea_dynamics::DhVariables;

use crate::drive::CHUNK_ROWS;

/// The most f64 lanes of any of pulp's vector types (AVX-512's 8), the size of a group-local
/// scratch quantity.
pub(crate) const MAX_LANES: usize = 8;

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
    /// The lane path at one lane (pulp's `Scalar`: the SoA buffers and chunking, unfused
    /// arithmetic): for tests and comparisons.
    One,
    /// No lanes: every row on its own through the one-state entry points of `kinematics` and
    /// `rnea_dynamics` (the same algorithms at `f64`, with their input checks).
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
            S::F64_LANES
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

/// The DH variables of a chunk's states in SoA form (joint i's states at `i·CHUNK_ROWS`):
/// θ_i, its sine and cosine, d_i; n × CHUNK_ROWS each, allocated once per workspace.
#[derive(Debug)]
pub(crate) struct ChunkDh {
    n: usize,
    theta: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    d: Vec<f64>,
}

impl ChunkDh {
    /// Buffers for `n` joints.
    pub(crate) fn new(n: usize) -> Self {
        let z = || vec![0.0; n * CHUNK_ROWS];
        Self { n, theta: z(), sin: z(), cos: z(), d: z() }
    }

    /// θ_i and d_i of the `rows` states of `q` (rows × n), then sin θ_i and cos θ_i
    /// ([`sin_cos_soa`], `fused` as there), lanes up to `padded`.
    #[inline(always)]
    pub(crate) fn fill<S: Simd>(
        &mut self,
        robot: &dh_model::Robot,
        q: &[f64],
        rows: usize,
        padded: usize,
        fused: bool,
    ) {
        dh_soa(robot, q, rows, padded, &mut self.theta, &mut self.d);
        sin_cos_soa::<S>(self.n, padded, fused, &self.theta, &mut self.sin, &mut self.cos);
    }

    /// (sin θ, cos θ, d), as FK reads them.
    #[inline(always)]
    pub(crate) fn sin_cos_d(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.sin, &self.cos, &self.d)
    }

    /// The variables as the dynamics kernels read them.
    #[inline(always)]
    pub(crate) fn vars(&self) -> DhVariables<'_> {
        DhVariables { sin: &self.sin, cos: &self.cos, d: &self.d, stride: CHUNK_ROWS }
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
        if !fused || !linalg::Pack::<S>::fuses() {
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
