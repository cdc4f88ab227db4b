//! A counting global allocator, for the tests that prove an algorithm does not allocate.
#![allow(unsafe_code)] // a `GlobalAlloc` impl is unsafe by definition; it only forwards and counts

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting every allocation and reallocation (deallocations are not
/// counted), in total and per thread.
///
/// A test binary installs it in one line and measures a closure:
///
/// ```
/// #[global_allocator]
/// static ALLOCATOR: test_kit::CountingAllocator = test_kit::CountingAllocator;
///
/// fn main() {
///     let mut buffer = Vec::with_capacity(8);
///     let ((), n) = test_kit::count_allocations(|| buffer.extend([1.0, 2.0]));
///     assert_eq!(n.this_thread, 0); // within capacity
///     let (v, n) = test_kit::count_allocations(|| vec![0.0; 3]);
///     assert_eq!((v.len(), n.this_thread), (3, 1));
/// }
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct CountingAllocator;

static ALL_THREADS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // const-initialised and without a destructor: reading it never allocates
    static THIS_THREAD: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALL_THREADS.fetch_add(1, Ordering::SeqCst);
    // a thread being torn down has no slot left: its allocations still count in the total
    let _ = THIS_THREAD.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to the system allocator, under the caller's
// contract; counting touches only an atomic and a const-initialised thread-local cell.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: the caller's contract
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations counted while a closure ran.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Allocations {
    /// By the thread that ran the closure.
    pub this_thread: usize,
    /// By every thread of the process (the test harness's threads included: exact only in a
    /// binary that runs one test).
    pub all_threads: usize,
}

fn snapshot() -> Allocations {
    Allocations { this_thread: THIS_THREAD.with(Cell::get), all_threads: ALL_THREADS.load(Ordering::SeqCst) }
}

/// Runs `f` and returns its result with the allocations made meanwhile.
///
/// # Panics
/// If [`CountingAllocator`] is not the binary's `#[global_allocator]` (a test that forgot it
/// would pass whatever it measures).
pub fn count_allocations<R>(f: impl FnOnce() -> R) -> (R, Allocations) {
    let before = snapshot();
    std::hint::black_box(Box::new(0u8));
    assert!(
        snapshot().this_thread > before.this_thread,
        "test_kit::CountingAllocator is not the #[global_allocator] of this binary"
    );
    let before = snapshot();
    let result = f();
    let after = snapshot();
    (
        result,
        Allocations {
            this_thread: after.this_thread - before.this_thread,
            all_threads: after.all_threads - before.all_threads,
        },
    )
}
