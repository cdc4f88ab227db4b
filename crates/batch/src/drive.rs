//! The row-chunk driver every batch kernel runs on: the rows are cut into chunks of
//! [`CHUNK_ROWS`] configurations. With the `parallel` feature, a call with work for more than
//! one of the current pool's threads runs, from a pool thread, as rayon tasks of chunks
//! (`map_init`: one workspace per task, reused for all of its chunks), and from a thread
//! outside any pool on the calling thread and threads of rayon's global pool
//! ([`beside_the_caller`]); a smaller call, one on a pool of one thread, and every call without
//! the feature run the chunks one after the other on the calling thread with one workspace.
//! A chunk's function gets the row range and the chunk's slices of the two output buffers.
//! Every f64 a chunk computes is checked to be finite while it is still in cache
//! ([`Output`]): a NaN/∞ result is an error naming its row.

use std::ops::Range;

use crate::BatchError;

/// Configurations per chunk: large enough to amortise a task and the per-chunk set-up, small
/// enough that a chunk's SoA inputs and outputs stay in L1 and that N = 4096 gives every thread
/// work (`benches/RESULTS.md`, "Scheduling").
pub(crate) const CHUNK_ROWS: usize = 32;

/// A kernel's estimated time per row on one core, in nanoseconds (within about 2× of what the
/// AVX-512 lanes take): it sets the fewest chunks a rayon task runs ([`min_chunks`]). A slower
/// core runs longer tasks than these minima.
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

    /// The FK lanes.
    pub(crate) fn fk(n: usize) -> Self {
        Self::lanes(n, 3.0, 0.0)
    }

    /// The FK + Jacobian lanes.
    pub(crate) fn fk_jacobian(n: usize) -> Self {
        Self::lanes(n, 6.0, 0.0)
    }

    /// The RNEA lanes, every variant.
    pub(crate) fn rnea(n: usize) -> Self {
        Self::lanes(n, 7.0, 0.0)
    }

    /// The CRBA lanes (O(n²)).
    pub(crate) fn crba(n: usize) -> Self {
        Self::lanes(n, 2.0, 1.4)
    }

    /// The ABA lanes.
    pub(crate) fn aba(n: usize) -> Self {
        Self::lanes(n, 15.0, 0.0)
    }

    /// The CRBA + Cholesky lanes of the full rotor model.
    pub(crate) fn crba_cholesky(n: usize) -> Self {
        Self::lanes(n, 10.0, 5.0)
    }
}

/// The least estimated work of a rayon task. Handing a task to another thread costs about a
/// microsecond when that thread is awake (and tens when it sleeps), so a call with less work
/// than this runs on one thread, and a larger one is cut into tasks of at least this much.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
const MIN_TASK_NS: f64 = 2000.0;

/// The tasks per pool thread a large call is cut into at least (see [`max_items`]).
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
const TASKS_PER_THREAD: usize = 16;

/// The least estimated work of a task that [`max_items`]'s cap leaves: each task pays for its
/// split, its workspace lease and its first chunk's cold lines.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
const MIN_CAPPED_TASK_NS: f64 = 8000.0;

/// The most items (chunks, or the derivatives' groups of rows) of a rayon task of a call of
/// `items` items on a pool of `threads`: a 16th of a thread's share, but not fewer than `floor`
/// (unbounded on one thread).
///
/// Rayon cuts a call into as many tasks as threads and cuts a task again only when another
/// thread steals it, so without the cap the caller's first task of a call of 4096 states on
/// two threads is a quarter of the call, which the other thread cannot share: when the
/// caller's core runs slow, the other waits. The floor ([`MIN_CAPPED_TASK_NS`]) keeps the
/// tasks of cheap kernels from paying more in splits than they save.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
fn max_items(floor: usize, items: usize, threads: usize) -> usize {
    if threads <= 1 { usize::MAX } else { floor.max(items.div_ceil(TASKS_PER_THREAD * threads)) }
}

/// The fewest chunks of a rayon task for a kernel of cost `cost`.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
fn min_chunks(cost: RowCost) -> usize {
    chunks_of(cost, MIN_TASK_NS)
}

/// The fewest chunks of a task that [`max_items`] leaves for a kernel of cost `cost`.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
fn min_capped_chunks(cost: RowCost) -> usize {
    chunks_of(cost, MIN_CAPPED_TASK_NS)
}

/// The fewest chunks of estimated work of at least `ns` (one at least).
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
fn chunks_of(cost: RowCost, ns: f64) -> usize {
    let chunk = cost.0 * CHUNK_ROWS as f64;
    if chunk >= ns { 1 } else { (ns / chunk).ceil() as usize }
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
            return Err(BatchError::NonFinite { row: first + i / w, index: i % w, value, quantity: None });
        }
    }
    Ok(())
}

/// Runs `f` over the chunks of `rows` rows (see the module's doc; rayon tasks and blocks of at
/// least [`min_chunks`] of `cost`). `a` and `b` are output buffers of `wa` and `wb` values per
/// row (`a.len() = rows·wa`, `b.len() = rows·wb`, both checked by the caller; pass `&mut
/// units` of `vec![(); rows]` and width 1 when there is a single output). `init` builds a
/// workspace. Returns the error of the lowest failing row.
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
    W: Send,
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, Range<usize>, &mut [A], &mut [B]) -> Result<(), BatchError> + Sync + Send,
{
    if rows == 0 {
        return Ok(());
    }
    debug_assert!(a.len() == rows * wa && b.len() == rows * wb && wa > 0 && wb > 0);
    let range = |k: usize, len: usize| k * CHUNK_ROWS..k * CHUNK_ROWS + len / wa;
    let chunk = |w: &mut W, k: usize, ca: &mut [A], cb: &mut [B]| {
        let r = f(w, range(k, ca.len()), ca, cb);
        checked(r, k * CHUNK_ROWS, (ca, wa), (cb, wb))
    };
    // the chunks of a block of rows, in row order, the first of index `first`
    let block = |w: &mut W, first: usize, a: &mut [A], b: &mut [B]| {
        for (j, (ca, cb)) in a.chunks_mut(CHUNK_ROWS * wa).zip(b.chunks_mut(CHUNK_ROWS * wb)).enumerate() {
            chunk(w, first + j, ca, cb)?;
        }
        Ok(())
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let (least, chunks, inside) =
            (min_chunks(cost), rows.div_ceil(CHUNK_ROWS), rayon::current_thread_index().is_some());
        // the threads a call this large keeps busy: from outside a pool, each of them gets the
        // capped tasks' floor, which pays for waiting on a thread that wakes up late
        let share = if inside { least } else { min_capped_chunks(cost) };
        let threads = rayon::current_num_threads().min(chunks / share).max(1);
        if threads > 1 && inside {
            let chunks = a.par_chunks_mut(CHUNK_ROWS * wa).zip(b.par_chunks_mut(CHUNK_ROWS * wb)).enumerate();
            return run_tasks(chunks, (least, min_capped_chunks(cost)), init, |w, (k, (ca, cb))| chunk(w, k, ca, cb));
        }
        if threads > 1 {
            let parts = (Cut(a, CHUNK_ROWS * wa), Cut(b, CHUNK_ROWS * wb));
            return beside_the_caller(chunks, threads, least, parts, &init, &|w, first, (ca, cb)| {
                block(w, first, ca.0, cb.0)
            });
        }
    }
    #[cfg(not(feature = "parallel"))]
    let _ = cost;
    // one thread, or too little work to share: on the calling thread, in row order
    block(&mut init(), 0, a, b)
}

/// Output buffers that [`beside_the_caller`] hands out a block of items (chunks, groups of
/// rows) at a time.
#[cfg(feature = "parallel")]
pub(crate) trait Items: Send + Sized {
    /// The first `items` items (fewer where fewer are left), cut off the front.
    fn take(&mut self, items: usize) -> Self;
}

/// A buffer of items of `per` values each (the last one may be shorter).
#[cfg(feature = "parallel")]
pub(crate) struct Cut<'a, T>(pub(crate) &'a mut [T], pub(crate) usize);

#[cfg(feature = "parallel")]
impl<T: Send> Items for Cut<'_, T> {
    fn take(&mut self, items: usize) -> Self {
        let at = items.saturating_mul(self.1).min(self.0.len());
        let (front, rest) = std::mem::take(&mut self.0).split_at_mut(at);
        self.0 = rest;
        Cut(front, self.1)
    }
}

#[cfg(feature = "parallel")]
impl<X: Items, Y: Items> Items for (X, Y) {
    fn take(&mut self, items: usize) -> Self {
        (self.0.take(items), self.1.take(items))
    }
}

/// A call from a thread outside any rayon pool, on `threads` threads: the calling thread and
/// `threads - 1` jobs it spawns into rayon's global pool take blocks of the `items` items of
/// `parts` from one shared rest (guided self-scheduling: a `2·threads`-th of the items left,
/// at least `least`), each with a workspace of its own from `init`; `f(workspace, first item,
/// block)`. Returns the error of the lowest row.
///
/// The calling thread takes all `threads` workspaces from `init` before it spawns a job, one
/// for itself and one for each job: which threads pull blocks, and how many at once, depends
/// on the scheduler, so a workspace built inside a job would be built on whichever thread the
/// kept ones happened to be busy on. Taken up front, a repeated call builds none on any thread
/// once the first has built them, and allocates on the calling thread only the list of the
/// workspaces and the `threads - 1` jobs rayon boxes, whatever the load (the allocation test
/// counts on it).
///
/// Rayon alone would hand such a call to the pool and put the caller to sleep until it is
/// done, waking a pool thread on either core and moving the rows' cache lines with it.
#[cfg(feature = "parallel")]
pub(crate) fn beside_the_caller<W, P, I, F>(
    items: usize,
    threads: usize,
    least: usize,
    parts: P,
    init: &I,
    f: &F,
) -> Result<(), BatchError>
where
    W: Send,
    P: Items,
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, usize, P) -> Result<(), BatchError> + Sync + Send,
{
    use std::sync::{Mutex, PoisonError};
    let rest = Mutex::new((0, parts));
    let grab = || {
        let mut g = rest.lock().unwrap_or_else(PoisonError::into_inner);
        let (next, parts) = &mut *g;
        let left = items - *next;
        if left == 0 {
            return None;
        }
        let take = (left / (2 * threads)).max(least).min(left);
        let first = *next;
        *next += take;
        Some((first, parts.take(take)))
    };
    // a puller's blocks come in row order, so its first error is its lowest
    let pull = |mut w: W| {
        while let Some((first, block)) = grab() {
            f(&mut w, first, block)?;
        }
        Ok(())
    };
    let lowest = Mutex::new(None::<BatchError>);
    let keep = |r: Result<(), BatchError>| {
        if let Err(e) = r {
            let mut l = lowest.lock().unwrap_or_else(PoisonError::into_inner);
            if l.as_ref().is_none_or(|o| e.row() < o.row()) {
                *l = Some(e);
            }
        }
    };
    // every puller's workspace, taken before the first job starts (one that finished at once
    // would give its workspace back to be taken again for the next)
    let mut ws: Vec<W> = Vec::with_capacity(threads);
    ws.extend((0..threads).map(|_| init()));
    let (pull, keep) = (&pull, &keep);
    rayon::in_place_scope(|scope| {
        let mine = ws.pop();
        for w in ws.drain(..) {
            scope.spawn(move |_| keep(pull(w)));
        }
        if let Some(w) = mine {
            keep(pull(w));
        }
    });
    lowest.into_inner().unwrap_or_else(PoisonError::into_inner).map_or(Ok(()), Err)
}

/// `f(workspace, item)` for every item of `items`, on rayon's pool in tasks of at least
/// `least` and at most [`max_items`]`(floor, …)` items (`floor` ≥ `least`), each task with a
/// workspace of its own from `init`. Returns the error of the lowest row.
#[cfg(feature = "parallel")]
pub(crate) fn run_tasks<It, W, I, F>(items: It, (least, floor): (usize, usize), init: I, f: F) -> Result<(), BatchError>
where
    It: rayon::iter::IndexedParallelIterator,
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, It::Item) -> Result<(), BatchError> + Sync + Send,
{
    use rayon::prelude::*;
    let most = max_items(floor.max(least), items.len(), rayon::current_num_threads());
    let first = items
        .with_min_len(least)
        .with_max_len(most)
        .map_init(init, f)
        .filter_map(Result::err)
        .min_by_key(|e| e.row().unwrap_or(0));
    first.map_or(Ok(()), Err)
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
    W: Send,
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

    #[test]
    fn a_task_gets_at_most_a_sixteenth_of_a_threads_share_but_its_floor() {
        // 128 chunks on two threads: tasks of at most 4, or the floor where it is more
        assert_eq!(max_items(3, 128, 2), 4);
        assert_eq!(max_items(1, 1024, 2), 32);
        assert_eq!(max_items(5, 128, 2), 5);
        assert_eq!(max_items(1, 1, 8), 1);
        // one thread has nothing to balance
        assert_eq!(max_items(3, 128, 1), usize::MAX);
        // the floor: 8 µs of estimated work (FK of 7 joints: 672 ns a chunk; ABA 3360)
        assert_eq!(min_capped_chunks(RowCost::fk(7)), 12);
        assert_eq!(min_capped_chunks(RowCost::aba(7)), 3);
        assert_eq!(min_capped_chunks(RowCost::PER_ROW), 1);
        for n in 1..=64 {
            for cost in [RowCost::fk(n), RowCost::rnea(n), RowCost::crba(n), RowCost::aba(n)] {
                assert!(min_capped_chunks(cost) >= min_chunks(cost), "{n}");
            }
        }
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn no_task_of_a_large_call_on_two_threads_is_larger_than_the_maximum() {
        use std::sync::Mutex;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let rows = 128 * CHUNK_ROWS;
        let most = max_items(min_capped_chunks(RowCost::fk(7)), 128, 2);
        assert_eq!(most, 12);
        for _ in 0..20 {
            // the chunks each task (each workspace) ran
            let (next, ran) = (AtomicUsize::new(0), Mutex::new(vec![0_usize; 128]));
            let mut out = vec![0.0; rows];
            pool.install(|| {
                drive1(
                    rows,
                    RowCost::fk(7),
                    &mut out,
                    1,
                    || next.fetch_add(1, Ordering::Relaxed),
                    |task, _, _| {
                        ran.lock().unwrap()[*task] += 1;
                        Ok(())
                    },
                )
            })
            .unwrap();
            let ran = ran.into_inner().unwrap();
            assert_eq!(ran.iter().sum::<usize>(), 128);
            // rayon alone gave the calling thread's first task 32 chunks
            assert!(ran.iter().all(|&k| k <= most), "{most}: {ran:?}");
        }
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn run_tasks_caps_every_task_and_returns_the_lowest_rows_error() {
        use rayon::prelude::*;
        use std::sync::Mutex;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        for _ in 0..20 {
            let (next, ran) = (AtomicUsize::new(0), Mutex::new(vec![0_usize; 1024]));
            let r = pool.install(|| {
                run_tasks(
                    (0..1024_usize).into_par_iter(),
                    (1, 1),
                    || next.fetch_add(1, Ordering::Relaxed),
                    |task, i| {
                        ran.lock().unwrap()[*task] += 1;
                        if i % 300 == 299 {
                            Err(BatchError::NonFinite { row: i, index: 0, value: f64::NAN, quantity: None })
                        } else {
                            Ok(())
                        }
                    },
                )
            });
            assert!(matches!(r, Err(BatchError::NonFinite { row: 299, .. })), "{r:?}");
            let ran = ran.into_inner().unwrap();
            assert_eq!(ran.iter().sum::<usize>(), 1024);
            assert!(ran.iter().all(|&k| k <= 32), "{ran:?}");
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

    /// The rayon thread (`None`: a thread outside any pool) each chunk of a `drive1` call of
    /// `chunks` chunks of cost `cost` ran on, from the test's own thread, outside any pool,
    /// every chunk taking `pause`; errors at `bad` rows.
    #[cfg(feature = "parallel")]
    fn outside_call(
        chunks: usize,
        cost: RowCost,
        pause: std::time::Duration,
        bad: &[usize],
    ) -> (Vec<Option<usize>>, Result<(), BatchError>) {
        use std::sync::Mutex;
        assert!(rayon::current_thread_index().is_none());
        let rows = chunks * CHUNK_ROWS - 5;
        let on = Mutex::new(vec![Some(usize::MAX); chunks]);
        let mut out = vec![0.0; rows];
        let r = drive1(
            rows,
            cost,
            &mut out,
            1,
            || (),
            |_, range, c| {
                std::thread::sleep(pause);
                on.lock().unwrap()[range.start / CHUNK_ROWS] = rayon::current_thread_index();
                for (x, row) in c.iter_mut().zip(range) {
                    *x = if bad.contains(&row) { f64::NAN } else { row as f64 };
                }
                Ok(())
            },
        );
        if r.is_ok() {
            assert!(out.iter().enumerate().all(|(i, &x)| x == i as f64));
        }
        (on.into_inner().unwrap(), r)
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn a_call_from_outside_the_pool_runs_on_the_calling_thread_beside_the_pool() {
        let (on, r) = outside_call(64, RowCost::PER_ROW, std::time::Duration::from_micros(300), &[]);
        r.unwrap();
        assert!(on.iter().all(|t| *t != Some(usize::MAX)), "a chunk did not run: {on:?}");
        // rayon alone ran every chunk on the pool while the caller slept
        assert!(on.contains(&None), "{on:?}");
        if rayon::current_num_threads() > 1 {
            assert!(on.iter().any(Option::is_some), "the pool took no chunk: {on:?}");
        }
        // less than the capped floor (8 µs: 12 chunks of FK) for each of two threads: all of
        // it on the caller, which would otherwise wait for a pool thread to wake up
        let (on, r) = outside_call(23, RowCost::fk(7), std::time::Duration::ZERO, &[]);
        r.unwrap();
        assert_eq!(on, [None; 23]);
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn a_call_from_outside_the_pool_returns_the_lowest_rows_error() {
        for _ in 0..20 {
            let (_, r) = outside_call(64, RowCost::PER_ROW, std::time::Duration::from_micros(20), &[1500, 700, 1900]);
            assert!(matches!(r, Err(BatchError::NonFinite { row: 700, .. })), "{r:?}");
        }
    }
}
