//! Steps after setup allocate nothing: a counting global allocator around `Simulator::step`.

use dh_model::Robot;
use fdyn_sim::{Dopri5Options, FdMethod, Integrator, SimOptions, Simulator, ZeroTorque};
use test_kit::{CountingAllocator, count_allocations};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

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
            // this thread's allocations only: the test harness's threads allocate on their own
            let ((), n) = count_allocations(|| {
                for _ in 0..300 {
                    sim.step(&mut ZeroTorque).unwrap();
                }
            });
            assert_eq!(n.this_thread, 0, "{name} {method:?} {integrator:?}: {n:?}");
        }
    }
}
