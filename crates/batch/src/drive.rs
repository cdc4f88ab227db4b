//! The row-chunk driver every batch kernel runs on: the rows are cut into chunks of
//! [`CHUNK_ROWS`] configurations; with the `parallel` feature the chunks run on rayon's global
//! pool (`map_init`: one workspace per rayon task, reused for all of its chunks), without it
//! one after the other with one workspace. A chunk's function gets the row range and the
//! chunk's slices of the two output buffers. Every f64 a chunk computes is checked to be
//! finite while it is still in cache ([`Output`]): a NaN/∞ result is an error naming its row.

use std::ops::Range;

use crate::BatchError;

/// Configurations per chunk: large enough to amortise a task and the per-chunk set-up, small
/// enough that a chunk's SoA inputs and outputs stay in L1 (48 KiB here: with 64 rows the
/// Jacobian, CRBA and ABA kernels spilled to L2 and ran 5–20 % slower; 16 rows gave the same
/// times as 32) and that N = 4096 gives every thread work.
pub(crate) const CHUNK_ROWS: usize = 32;

/// A kernel's estimated time per row on one core, in nanoseconds (within about 2× of what the
/// AVX-512 lanes take here): it sets the fewest chunks a rayon task runs ([`min_chunks`]).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
pub(crate) struct RowCost(f64);

impl RowCost {
    /// The scalar kernels, one row after another (IK, `Lanes::PerRow`, chains no lane kernel
    /// covers): microseconds a chunk, any split pays.
    pub(crate) const PER_ROW: Self = Self(f64::INFINITY);

    /// `per_joint`·n + `per_joint_sq`·n² ns per row for a chain of `n` joints.
    fn lanes(n: usize, per_joint: f64, per_joint_sq: f64) -> Self {
        let n = n as f64;
        Self(per_joint * n + per_joint_sq * n * n)
    }

    /// The FK lanes (puma560 / panda: 16–22 ns per row).
    pub(crate) fn fk(n: usize) -> Self {
        Self::lanes(n, 3.0, 0.0)
    }

    /// The FK + Jacobian lanes (29–50 ns).
    pub(crate) fn fk_jacobian(n: usize) -> Self {
        Self::lanes(n, 6.0, 0.0)
    }

    /// The RNEA lanes, every variant (37–60 ns).
    pub(crate) fn rnea(n: usize) -> Self {
        Self::lanes(n, 7.0, 0.0)
    }

    /// The CRBA lanes (38–66 ns; planar10 / 20: 172 / 555).
    pub(crate) fn crba(n: usize) -> Self {
        Self::lanes(n, 2.0, 1.4)
    }

    /// The ABA lanes (82–130 ns).
    pub(crate) fn aba(n: usize) -> Self {
        Self::lanes(n, 15.0, 0.0)
    }

    /// The CRBA + Cholesky lanes of the full rotor model (puma560_rotor: 230–250 ns).
    pub(crate) fn crba_cholesky(n: usize) -> Self {
        Self::lanes(n, 10.0, 5.0)
    }
}

/// The least estimated work of a rayon task. Handing a task to another thread costs about a
/// microsecond when that thread is awake (and tens when it sleeps): a call of 64 states of
/// FK on two threads took 33 ns a state where one thread took 24, so a call with less work than
/// this runs on one thread, and a larger one is cut into tasks of at least this much.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
const MIN_TASK_NS: f64 = 2000.0;

/// The fewest chunks of a rayon task for a kernel of cost `cost`.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
fn min_chunks(cost: RowCost) -> usize {
    let chunk = cost.0 * CHUNK_ROWS as f64;
    if chunk >= MIN_TASK_NS { 1 } else { (MIN_TASK_NS / chunk).ceil() as usize }
}

/// An output value of a batch kernel, checked by the driver once its chunk is computed.
pub(crate) trait Output: Send + Sized {
    /// The index and value of the first entry of `chunk` that is not a valid result, if any.
    fn first_bad(_chunk: &[Self]) -> Option<(usize, f64)> {
        None
    }
}

impl Output for f64 {
    /// The first NaN/∞: one vectorised pass without an early exit
    /// ([`crate::lanes::slice_finite`]), a search only when it finds one.
    #[inline]
    fn first_bad(chunk: &[f64]) -> Option<(usize, f64)> {
        if crate::lanes::slice_finite(chunk) {
            return None;
        }
        chunk.iter().position(|x| !x.is_finite()).map(|i| (i, chunk[i]))
    }
}

impl Output for () {}

impl Output for Option<crate::IkRowStatus> {}

/// `r`, the result of the chunk whose rows start at `first`, and then the check of its
/// outputs `a` and `b` (`wa`, `wb` values per row) by [`Output::first_bad`].
fn checked<A: Output, B: Output>(
    r: Result<(), BatchError>,
    first: usize,
    (a, wa): (&[A], usize),
    (b, wb): (&[B], usize),
) -> Result<(), BatchError> {
    r?;
    for (bad, w) in [(A::first_bad(a), wa), (B::first_bad(b), wb)] {
        if let Some((i, value)) = bad {
            return Err(BatchError::NonFinite { row: first + i / w, index: i % w, value });
        }
    }
    Ok(())
}

/// Runs `f` over the chunks of `rows` rows, in rayon tasks of at least [`min_chunks`] of
/// `cost`. `a` and `b` are output buffers of `wa` and `wb` values per row (`a.len() = rows·wa`,
/// `b.len() = rows·wb`, both checked by the caller; pass `&mut units` of `vec![(); rows]` and
/// width 1 when there is a single output). `init` builds a workspace. Returns the error of the
/// lowest failing row.
#[allow(clippy::too_many_arguments)]
pub(crate) fn drive<W, A, B, I, F>(
    rows: usize,
    cost: RowCost,
    a: &mut [A],
    wa: usize,
    b: &mut [B],
    wb: usize,
    init: I,
    f: F,
) -> Result<(), BatchError>
where
    A: Output,
    B: Output,
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, Range<usize>, &mut [A], &mut [B]) -> Result<(), BatchError> + Sync + Send,
{
    if rows == 0 {
        return Ok(());
    }
    debug_assert!(a.len() == rows * wa && b.len() == rows * wb && wa > 0 && wb > 0);
    let range = |k: usize, len: usize| k * CHUNK_ROWS..k * CHUNK_ROWS + len / wa;
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let first = a
            .par_chunks_mut(CHUNK_ROWS * wa)
            .zip(b.par_chunks_mut(CHUNK_ROWS * wb))
            .enumerate()
            .with_min_len(min_chunks(cost))
            .map_init(&init, |w, (k, (ca, cb))| {
                let r = f(w, range(k, ca.len()), ca, cb);
                checked(r, k * CHUNK_ROWS, (ca, wa), (cb, wb))
            })
            .filter_map(Result::err)
            .min_by_key(|e| e.row().unwrap_or(0));
        first.map_or(Ok(()), Err)
    }
    #[cfg(not(feature = "parallel"))]
    {
        // one thread: nothing to cut into tasks
        let _ = cost;
        let mut w = init();
        for (k, (ca, cb)) in a.chunks_mut(CHUNK_ROWS * wa).zip(b.chunks_mut(CHUNK_ROWS * wb)).enumerate() {
            let r = f(&mut w, range(k, ca.len()), ca, cb);
            checked(r, k * CHUNK_ROWS, (ca, wa), (cb, wb))?;
        }
        Ok(())
    }
}

/// [`drive`] with one output buffer.
pub(crate) fn drive1<W, A, I, F>(
    rows: usize,
    cost: RowCost,
    a: &mut [A],
    wa: usize,
    init: I,
    f: F,
) -> Result<(), BatchError>
where
    A: Output,
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, Range<usize>, &mut [A]) -> Result<(), BatchError> + Sync + Send,
{
    // a Vec of a zero-sized type does not allocate
    let mut units = vec![(); rows];
    drive(rows, cost, a, wa, &mut units, 1, init, |w, r, ca, _| f(w, r, ca))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_task_gets_at_least_min_task_ns_of_estimated_work() {
        // FK of 7 joints: 21 ns a row, 672 a chunk: three chunks a task
        assert_eq!(min_chunks(RowCost::fk(7)), 3);
        assert_eq!(min_chunks(RowCost::rnea(6)), 2);
        // a chunk of ABA or of a scalar kernel is already worth a task
        assert_eq!(min_chunks(RowCost::aba(7)), 1);
        assert_eq!(min_chunks(RowCost::PER_ROW), 1);
        for n in 1..=64 {
            for cost in [RowCost::fk(n), RowCost::fk_jacobian(n), RowCost::crba(n), RowCost::crba_cholesky(n)] {
                let k = min_chunks(cost);
                assert!(k >= 1 && (k as f64) * cost.0 * CHUNK_ROWS as f64 >= MIN_TASK_NS, "{n}: {k}");
            }
        }
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn small_calls_run_as_one_task_and_larger_ones_in_tasks_of_the_minimum() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let pool = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
        let tasks = |rows: usize, cost: RowCost| {
            let inits = AtomicUsize::new(0);
            let mut out = vec![0.0; rows];
            let seen = pool.install(|| {
                let seen = std::sync::Mutex::new(Vec::new());
                drive1(
                    rows,
                    cost,
                    &mut out,
                    1,
                    || inits.fetch_add(1, Ordering::Relaxed),
                    |_, range, _| {
                        seen.lock().unwrap().push(range.start);
                        Ok(())
                    },
                )
                .unwrap();
                seen.into_inner().unwrap()
            });
            // every chunk once
            let mut seen = seen;
            seen.sort_unstable();
            assert_eq!(seen, (0..rows.div_ceil(CHUNK_ROWS)).map(|k| k * CHUNK_ROWS).collect::<Vec<_>>());
            inits.into_inner()
        };
        // two chunks of FK (min 3 a task): one task, whatever the threads
        for _ in 0..20 {
            assert_eq!(tasks(2 * CHUNK_ROWS, RowCost::fk(7)), 1);
        }
        // 24 chunks: at most 8 tasks of 3
        for _ in 0..20 {
            assert!(tasks(24 * CHUNK_ROWS, RowCost::fk(7)) <= 8);
        }
    }
}
