//! Steps after setup allocate nothing: a counting global allocator around `Simulator::step`.
#![allow(unsafe_code)] // the counting allocator forwards to the system allocator

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use dh_model::Robot;
use fdyn_sim::{Dopri5Options, FdMethod, Integrator, SimOptions, Simulator, ZeroTorque};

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
fn steps_do_not_allocate() {
    for (name, method) in
        [("puma560", FdMethod::Aba), ("puma560", FdMethod::RneaColumns), ("pendulum3", FdMethod::Crba)]
    {
        let robot = Robot::builtin(name).unwrap();
        let n = robot.dof();
        for integrator in [
            Integrator::ExplicitEuler,
            Integrator::SemiImplicitEuler,
            Integrator::Rk4,
            Integrator::Dopri5(Dopri5Options::default()),
        ] {
            let opts = SimOptions { integrator, dt: 1e-3, fd_method: method, ..SimOptions::default() };
            let mut sim = Simulator::new(&robot, opts).unwrap();
            let q0: Vec<f64> = (0..n).map(|i| 0.3 * i as f64).collect();
            sim.reset(&q0, &vec![0.5; n], &mut ZeroTorque).unwrap();
            let before = ALLOCATIONS.load(Ordering::SeqCst);
            COUNTING.with(|c| c.set(true));
            for _ in 0..300 {
                sim.step(&mut ZeroTorque).unwrap();
            }
            COUNTING.with(|c| c.set(false));
            let after = ALLOCATIONS.load(Ordering::SeqCst);
            assert_eq!(after, before, "{name} {method:?} {integrator:?}: {} allocations", after - before);
        }
    }
}
