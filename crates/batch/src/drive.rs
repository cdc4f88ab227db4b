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
        let mut w = init();
        for (k, (ca, cb)) in a.chunks_mut(CHUNK_ROWS * wa).zip(b.chunks_mut(CHUNK_ROWS * wb)).enumerate() {
            let r = f(&mut w, range(k, ca.len()), ca, cb);
            checked(r, k * CHUNK_ROWS, (ca, wa), (cb, wb))?;
        }
        Ok(())
    }
}

/// [`drive`] with one output buffer.
pub(crate) fn drive1<W, A, I, F>(rows: usize, a: &mut [A], wa: usize, init: I, f: F) -> Result<(), BatchError>
where
    A: Output,
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, Range<usize>, &mut [A]) -> Result<(), BatchError> + Sync + Send,
{
    // a Vec of a zero-sized type does not allocate
    let mut units = vec![(); rows];
    drive(rows, a, wa, &mut units, 1, init, |w, r, ca, _| f(w, r, ca))
}
