//! The derivative algorithms allocate nothing after their workspace is built: a counting
//! global allocator around the calls.

use dh_model::{Convention, Robot, RotorModel};
use rnea_dynamics::{
    DerivativesWorkspace, RneaOptions, forward_dynamics_derivatives, forward_dynamics_derivatives_unchecked, linearize,
    rnea_derivatives, rnea_derivatives_unchecked,
};
use test_kit::{CountingAllocator, RandomRobotOptions, count_allocations, random_robot};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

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
        let ((), allocations) = count_allocations(|| {
            for opts in [RneaOptions::FULL, RneaOptions::RIGID] {
                rnea_derivatives(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
                rnea_derivatives_unchecked(r, &mut ws, &q, &qd, &qdd, opts);
                forward_dynamics_derivatives(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
                forward_dynamics_derivatives_unchecked(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
                linearize(r, &mut ws, &q, &qd, &qdd, opts).unwrap();
            }
        });
        assert_eq!(allocations.this_thread, 0, "{}: {allocations:?}", r.name());
    }
}
