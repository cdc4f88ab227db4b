//! The counting allocator counts this thread's allocations and reallocations, and every
//! thread's in the total.

#[global_allocator]
static ALLOCATOR: test_kit::CountingAllocator = test_kit::CountingAllocator;

use test_kit::count_allocations;

#[test]
fn counts_allocations_and_reallocations_per_thread_and_in_total() {
    let ((), n) = count_allocations(|| {
        let mut v: Vec<u64> = Vec::with_capacity(1);
        v.extend(0..100); // one allocation, at least one reallocation
        std::hint::black_box(&v);
    });
    assert!(n.this_thread >= 2, "{n:?}");
    assert!(n.all_threads >= n.this_thread, "{n:?}");
    let (sum, n) = count_allocations(|| (0..100u64).sum::<u64>());
    assert_eq!((sum, n.this_thread), (4950, 0));
    let ((), n) = count_allocations(|| {
        std::thread::spawn(|| std::hint::black_box(vec![1u8; 16]).len()).join().unwrap();
    });
    assert!(n.all_threads > n.this_thread, "another thread's allocations count in the total: {n:?}");
}
