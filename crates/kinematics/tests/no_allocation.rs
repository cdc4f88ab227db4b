//! FK and the Jacobians never allocate once the workspace is built: a counting global
//! allocator (this test binary holds a single test, so no other thread allocates meanwhile).
#![allow(unsafe_code)] // the GlobalAlloc impl

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use dh_model::{Convention, RandomRobotOptions, Robot, random_robot};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian, jacobian_ee};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call to the system allocator unchanged, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn fk_and_jacobians_do_not_allocate() {
    let mut robots: Vec<Robot> =
        ["puma560", "panda", "stanford", "planar100"].map(|n| Robot::builtin(n).unwrap()).into();
    robots.push(random_robot(3, 9, RandomRobotOptions { convention: Convention::Modified, ..Default::default() }));
    for robot in &robots {
        let mut ws = KinematicsWorkspace::new(robot);
        // angles near multiples of π/2 take the exact path of the sine/cosine too
        let qs: Vec<Vec<f64>> = [0.3, std::f64::consts::FRAC_PI_2, -3.0, 1e6]
            .iter()
            .map(|&x| (0..robot.dof()).map(|i| x + 0.01 * i as f64).collect())
            .collect();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for q in &qs {
            forward_kinematics(robot, &mut ws, q).unwrap();
            jacobian(robot, &mut ws, q).unwrap();
            jacobian_ee(robot, &mut ws, q).unwrap();
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after, before, "{}: {} allocations", robot.name(), after - before);
    }
    // the counter works
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let v = std::hint::black_box(vec![1u8; 3]);
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before && v.len() == 3);
}
