//! The iterations allocate nothing: `solve_in_place` on a built solver makes no heap
//! allocation (counted by a global allocator, on the test's own thread only: the harness's
//! main thread may allocate meanwhile on a loaded machine).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use dh_model::{Robot, SplitMix64, random_configuration};
use ik_solver::{IkOptions, IkSolver, Target};
use kinematics::end_effector_pose;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    /// Count only this thread's allocations.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

#[allow(unsafe_code)]
// SAFETY: forwards to the system allocator unchanged, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solve_in_place_does_not_allocate() {
    for (name, options) in [
        ("puma560", IkOptions::default()),
        ("panda", IkOptions::precise()),
        ("planar20", IkOptions::seed().with_trajectory(false)),
    ] {
        let robot = Robot::builtin(name).unwrap();
        let mut rng = SplitMix64::new(3);
        let cases: Vec<(Target, Vec<f64>, Vec<f64>)> = (0..50)
            .map(|_| {
                let goal = end_effector_pose(&robot, &random_configuration(&robot, &mut rng)).unwrap();
                let start = random_configuration(&robot, &mut rng);
                let q_des = random_configuration(&robot, &mut rng);
                let target = if name == "planar20" {
                    Target::planar(goal.translation.x, goal.translation.y, 0.3)
                } else {
                    Target::pose(goal)
                };
                (target, start, q_des)
            })
            .collect();
        let mut solver = IkSolver::new(&robot, options).unwrap();
        let mut q = vec![0.0; robot.dof()];
        let mut converged = 0;
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        COUNTING.with(|c| c.set(true));
        for (target, start, q_des) in &cases {
            q.copy_from_slice(start);
            let out = solver.solve_in_place(&robot, target, &mut q, Some(q_des)).unwrap();
            converged += usize::from(out.converged());
        }
        COUNTING.with(|c| c.set(false));
        let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert_eq!(allocations, 0, "{name}: {allocations} allocations in 50 solves");
        assert!(converged > 40, "{name}: only {converged} of 50 converged");
    }
}
