//! The threads the batch kernels run on: rayon's global pool (one thread per core, or
//! `RAYON_NUM_THREADS`) until [`set_num_threads`] gives serialink a pool of its own size, e.g.
//! the CPUs a Ray task or a job scheduler granted the process.
//!
//! A pool belongs to the process that started it: `fork` copies a pool's bookkeeping into the
//! child but none of its threads, so work handed to it there would wait forever. Each pool is
//! therefore kept with the id of the process it was started in, and a process that finds a
//! pool of another (a forked child, its children) starts one of its own of the same size on
//! its first batch call; rayon's global pool, which cannot be started again, is used only by
//! the process that first ran serialink's batches on it.

use std::ops::Range;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, PoisonError, RwLock};

use pyo3::prelude::*;
use pyo3::types::PyBool;

use crate::error::{Error, type_error, value_error};

/// The most threads `set_num_threads` starts ([`batch::MAX_THREADS`]).
const MAX_THREADS: i64 = batch::MAX_THREADS as i64;

/// serialink's own pool and the process it was started in.
#[derive(Clone)]
struct Owned {
    pid: u32,
    pool: Arc<rayon::ThreadPool>,
}

/// What `set_num_threads` chose, and the pool of that choice when one is started.
struct Choice {
    /// The threads `set_num_threads` asked for (`None`: the default).
    threads: Option<usize>,
    /// serialink's own pool: of `threads` threads, or, with the default, of the default size
    /// in a process that may not use rayon's global pool.
    pool: Option<Owned>,
}

static CHOICE: RwLock<Choice> = RwLock::new(Choice { threads: None, pool: None });

/// The process whose batches run on rayon's global pool (0: none yet).
static GLOBAL_PID: AtomicU32 = AtomicU32::new(0);

/// Calls handed to a pool so far (see [`_pool_entries`]).
static ENTRIES: AtomicU64 = AtomicU64::new(0);

/// A pool of `threads` threads (`None`: rayon's default size, `RAYON_NUM_THREADS` or one per
/// core).
fn build(threads: Option<usize>) -> PyResult<Arc<rayon::ThreadPool>> {
    let mut b = rayon::ThreadPoolBuilder::new().thread_name(|i| format!("serialink-{i}"));
    if let Some(k) = threads {
        b = b.num_threads(k);
    }
    let pool = b.build().map_err(|e| {
        let what = threads.map_or_else(|| "the default number of".to_string(), |k| k.to_string());
        pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start {what} threads ({e})"))
    })?;
    Ok(Arc::new(pool))
}

/// Whether this process (`pid`) may run on rayon's global pool: it started it, or nobody did.
/// Claims it for `pid` in the second case.
fn global_is_ours(pid: u32) -> bool {
    match GLOBAL_PID.compare_exchange(0, pid, Ordering::AcqRel, Ordering::Acquire) {
        Ok(_) => true,
        Err(owner) => owner == pid,
    }
}

/// The pool this process's batch calls run on: `None` for rayon's global pool (the caller's
/// thread works beside it), else serialink's own, started here first where the one kept was
/// started in another process (after `fork`).
///
/// # Errors
/// `RuntimeError` when this process needs a pool and cannot start its threads.
pub(crate) fn pool() -> PyResult<Option<Arc<rayon::ThreadPool>>> {
    let pid = std::process::id();
    {
        let c = CHOICE.read().unwrap_or_else(PoisonError::into_inner);
        match &c.pool {
            Some(o) if o.pid == pid => return Ok(Some(o.pool.clone())),
            None if c.threads.is_none() && global_is_ours(pid) => return Ok(None),
            _ => {}
        }
    }
    let mut c = CHOICE.write().unwrap_or_else(PoisonError::into_inner);
    if let Some(o) = &c.pool
        && o.pid == pid
    {
        return Ok(Some(o.pool.clone()));
    }
    let pool = build(c.threads)?;
    // a pool of the parent has no threads here: forgotten, not dropped (its drop would signal
    // threads that do not exist)
    if let Some(stale) = c.pool.replace(Owned { pid, pool: pool.clone() }) {
        std::mem::forget(stale);
    }
    Ok(Some(pool))
}

/// `f` on `pool` (the caller waits), or, for rayon's global pool (`None`), on the caller's
/// thread, whose parallel work goes to the global pool. Counted in [`_pool_entries`].
pub(crate) fn run_on<T: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> T + Send) -> T {
    ENTRIES.fetch_add(1, Ordering::Relaxed);
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Sets the number of threads the batch calls of this process run on: ``n`` from 1 to 4096,
/// or ``None`` for the default, one per core (or ``RAYON_NUM_THREADS``). Calls already running
/// finish on the threads they started with. A forked child starts a pool of the same size on
/// its first batch call. Raises ``TypeError`` for anything but an integer or ``None`` (a bool
/// included), ``ValueError`` for an integer out of range.
#[pyfunction]
#[pyo3(signature = (n))]
pub(crate) fn set_num_threads(n: &Bound<'_, PyAny>) -> PyResult<()> {
    let threads = if n.is_none() {
        None
    } else {
        if n.is_instance_of::<PyBool>() {
            return Err(type_error("n: expected an integer number of threads or None, got a bool"));
        }
        let k: i64 = n.extract().map_err(|_| {
            let t = n.get_type().name().map(|s| s.to_string()).unwrap_or_default();
            type_error(format!("n: expected an integer number of threads or None, got a {t}"))
        })?;
        if !(1..=MAX_THREADS).contains(&k) {
            return Err(value_error(format!(
                "n: expected a number of threads from 1 to {MAX_THREADS} or None, got {k}"
            )));
        }
        Some(usize::try_from(k).map_err(|_| value_error(format!("n: {k} threads is too many")))?)
    };
    let pool = match threads {
        Some(k) => Some(Owned { pid: std::process::id(), pool: build(Some(k))? }),
        None => None,
    };
    let mut c = CHOICE.write().unwrap_or_else(PoisonError::into_inner);
    c.threads = threads;
    if let Some(old) = std::mem::replace(&mut c.pool, pool)
        && old.pid != std::process::id()
    {
        std::mem::forget(old);
    }
    Ok(())
}

/// The number of threads a batch call runs on now (see ``set_num_threads``).
#[pyfunction]
pub(crate) fn num_threads() -> PyResult<usize> {
    Ok(pool()?.map_or_else(rayon::current_num_threads, |p| p.current_num_threads()))
}

/// The number of calls handed to a thread pool in this process so far, for the tests: a
/// one-state call hands none.
#[pyfunction]
pub(crate) fn _pool_entries() -> u64 {
    ENTRIES.load(Ordering::Relaxed)
}

/// Rows a batch call computes between two looks for Ctrl-C: a millisecond or two of the fastest
/// kernels on one core, a fraction of a second of the slowest.
pub(crate) const ROWS_PER_BLOCK: usize = 1 << 16;

/// `f` on the blocks of `rows` rows (`block` rows each, the last one shorter; one empty block
/// when `rows` is 0), each with the GIL released and on [`pool`]. Between blocks the calling
/// thread looks at Python's pending signals, so that Ctrl-C during a long call raises
/// ``KeyboardInterrupt`` within a block instead of after the whole call (the rows not reached
/// are left as they were).
pub(crate) fn in_blocks(
    py: Python<'_>,
    rows: usize,
    block: usize,
    mut f: impl FnMut(Range<usize>) -> Result<(), Error> + Send,
) -> PyResult<()> {
    let pool = pool()?;
    let mut start = 0;
    loop {
        let end = rows.min(start + block);
        py.detach(|| run_on(pool.as_deref(), || f(start..end)))?;
        if end >= rows {
            return Ok(());
        }
        start = end;
        py.check_signals()?;
    }
}
