//! The derivative algorithms allocate nothing after their workspace is built: a counting
//! global allocator around the calls.
#![allow(unsafe_code)] // the counting allocator forwards to the system allocator

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use dh_model::{Convention, RandomRobotOptions, Robot, RotorModel, random_robot};
use rnea_dynamics::{
    DerivativesWorkspace, RneaOptions, forward_dynamics_derivatives, forward_dynamics_derivatives_unchecked, linearize,
    rnea_derivatives, rnea_derivatives_unchecked,
};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    /// Count only this thread's allocations (the test harness's threads allocate on their own).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn derivatives_do_not_allocate() {
    let full = |modified: bool| {
        random_robot(
            7,
            60, // above the dense backend's faer threshold
            RandomRobotOptions {
                convention: if modified { Convention::Modified } else { Convention::Standard },
                drives: true,
                rotor_model: RotorModel::Full,
                ..RandomRobotOptions::default()
            },
        )
    };
    let robots = [
        Robot::builtin("puma560").unwrap(),
        Robot::builtin("pendulum3").unwrap(),
        Robot::builtin("planar20").unwrap(),
        full(false),
        full(true),
    ];
    for r in &robots {
        let n = r.dof();
        let mut ws = DerivativesWorkspace::new(r);
        let q: Vec<f64> = (0..n).map(|i| 0.1 + 0.01 * i as f64).collect();
        let (qd, qdd) = (vec![0.3; n], vec![-0.2; n]);
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        COUNTING.with(|c| c.set(true));
        for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
            rnea_derivatives(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
            rnea_derivatives_unchecked(r, &mut ws, &q, &qd, &qdd, opts);
            forward_dynamics_derivatives(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
            forward_dynamics_derivatives_unchecked(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
            linearize(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
        }
        COUNTING.with(|c| c.set(false));
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after, before, "{}: {} allocations", r.name(), after - before);
    }
}
