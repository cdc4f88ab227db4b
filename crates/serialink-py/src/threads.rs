//! The threads the batch kernels run on: rayon's global pool (one thread per core, or
//! `RAYON_NUM_THREADS`) until [`set_num_threads`] gives serialink a pool of its own size, e.g.
//! the CPUs a Ray task or a job scheduler granted the process.

use std::ops::Range;
use std::sync::{Arc, PoisonError, RwLock};

use pyo3::prelude::*;

use crate::error::value_error;

/// The most threads `set_num_threads` starts (more than any machine's cores: a typo such as
/// 10⁶ would otherwise try to start a million threads).
const MAX_THREADS: i64 = 4096;

/// serialink's own pool, when `set_num_threads` chose a size.
static POOL: RwLock<Option<Arc<rayon::ThreadPool>>> = RwLock::new(None);

fn own_pool() -> Option<Arc<rayon::ThreadPool>> {
    POOL.read().unwrap_or_else(PoisonError::into_inner).clone()
}

/// `f` on serialink's pool when one is set (the caller waits), else on the caller's thread,
/// whose parallel work goes to rayon's global pool.
pub(crate) fn on_pool<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    match own_pool() {
        Some(pool) => pool.install(f),
        None => f(),
    }
}

/// Sets the number of threads the batch calls of this process run on: ``n`` from 1 to 4096,
/// or ``None`` for the default, one per core (or ``RAYON_NUM_THREADS``). Calls already running
/// finish on the threads they started with.
#[pyfunction]
#[pyo3(signature = (n))]
pub(crate) fn set_num_threads(n: Option<i64>) -> PyResult<()> {
    let pool = match n {
        None => None,
        Some(k) if (1..=MAX_THREADS).contains(&k) => {
            let k = usize::try_from(k).map_err(|_| value_error(format!("n: {k} threads is too many")))?;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .thread_name(|i| format!("serialink-{i}"))
                .build()
                .map_err(|e| value_error(format!("n: cannot start {k} threads ({e})")))?;
            Some(Arc::new(pool))
        }
        Some(k) => {
            return Err(value_error(format!(
                "n: expected a number of threads from 1 to {MAX_THREADS} or None, got {k}"
            )));
        }
    };
    *POOL.write().unwrap_or_else(PoisonError::into_inner) = pool;
    Ok(())
}

/// The number of threads a batch call runs on now (see ``set_num_threads``).
#[pyfunction]
pub(crate) fn num_threads() -> usize {
    own_pool().map_or_else(rayon::current_num_threads, |p| p.current_num_threads())
}

/// Rows a batch call computes between two looks for Ctrl-C: a millisecond or two of the fastest
/// kernels on one core, a fraction of a second of the slowest.
pub(crate) const ROWS_PER_BLOCK: usize = 1 << 16;

/// `f` on the blocks of `rows` rows (`block` rows each, the last one shorter; one empty block
/// when `rows` is 0), each with the GIL released and on [`on_pool`]. Between blocks the calling
/// thread looks at Python's pending signals, so that Ctrl-C during a long call raises
/// ``KeyboardInterrupt`` within a block instead of after the whole call (the rows not reached
/// are left as they were).
pub(crate) fn in_blocks(
    py: Python<'_>,
    rows: usize,
    block: usize,
    mut f: impl FnMut(Range<usize>) -> Result<(), String> + Send,
) -> PyResult<()> {
    let mut start = 0;
    loop {
        let end = rows.min(start + block);
        py.detach(|| on_pool(|| f(start..end))).map_err(value_error)?;
        if end >= rows {
            return Ok(());
        }
        start = end;
        py.check_signals()?;
    }
}
