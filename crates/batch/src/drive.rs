//! The row-chunk driver every batch kernel runs on: the rows are cut into chunks of
//! [`CHUNK_ROWS`] configurations; with the `parallel` feature the chunks run on rayon's global
//! pool (`map_init`: one workspace per rayon task, reused for all of its chunks), without it
//! one after the other with one workspace. A chunk's function gets the row range and the
//! chunk's slices of the two output buffers.

use std::ops::Range;

use crate::BatchError;

/// Configurations per chunk: large enough to amortise a task, small enough that a chunk's
/// transposed inputs and outputs stay in L1/L2 and that N = 4096 gives every thread work.
pub(crate) const CHUNK_ROWS: usize = 64;

/// Runs `f` over the chunks of `rows` rows. `a` and `b` are output buffers of `wa` and `wb`
/// values per row (`a.len() = rows·wa`, `b.len() = rows·wb`, both checked by the caller;
/// pass `&mut units` of `vec![(); rows]` and width 1 when there is a single output). `init`
/// builds a workspace. Returns the error of the lowest failing row.
pub(crate) fn drive<W, A, B, I, F>(
    rows: usize,
    a: &mut [A],
    wa: usize,
    b: &mut [B],
    wb: usize,
    init: I,
    f: F,
) -> Result<(), BatchError>
where
    A: Send,
    B: Send,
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
            .map_init(&init, |w, (k, (ca, cb))| f(w, range(k, ca.len()), ca, cb))
            .filter_map(Result::err)
            .min_by_key(|e| e.row().unwrap_or(0));
        first.map_or(Ok(()), Err)
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut w = init();
        for (k, (ca, cb)) in a.chunks_mut(CHUNK_ROWS * wa).zip(b.chunks_mut(CHUNK_ROWS * wb)).enumerate() {
            f(&mut w, range(k, ca.len()), ca, cb)?;
        }
        Ok(())
    }
}

/// [`drive`] with one output buffer.
pub(crate) fn drive1<W, A, I, F>(rows: usize, a: &mut [A], wa: usize, init: I, f: F) -> Result<(), BatchError>
where
    A: Send,
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, Range<usize>, &mut [A]) -> Result<(), BatchError> + Sync + Send,
{
    // a Vec of a zero-sized type does not allocate
    let mut units = vec![(); rows];
    drive(rows, a, wa, &mut units, 1, init, |w, r, ca, _| f(w, r, ca))
}
