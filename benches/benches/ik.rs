//! `ik_dls/<robot>`: time per inverse-kinematics solve of a random reachable 6-D target
//! (FK of a random in-limit configuration) from a random in-limit start, tolerance 1e-6 m and
//! 1e-6 rad, joint limits respected (the default Levenberg–Marquardt solver), cycling through
//! a fixed set of targets. `ik_seed/planar20`: the seed's DLS iteration drawing the letter S
//! (about 70 iterations). The success rate is reported by
//! `cargo run --release -p ik-solver --example ik_success_rate`.

use std::f64::consts::FRAC_PI_4;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ik_solver::{IkOptions, IkSolver, Target};
use kinematics::end_effector_pose;
use serialink_benches::{STATES, robot};
use test_kit::{SplitMix64, random_configuration};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("ik_dls");
    for name in ["puma560", "panda"] {
        let r = robot(name);
        let mut rng = SplitMix64::new(7);
        let cases: Vec<(Target, Vec<f64>)> = (0..STATES)
            .map(|_| {
                let goal = end_effector_pose(&r, &random_configuration(&r, &mut rng)).expect("valid q");
                (Target::pose(goal), random_configuration(&r, &mut rng))
            })
            .collect();
        let mut solver = IkSolver::new(&r, IkOptions::default()).expect("valid options");
        let mut q = vec![0.0; r.dof()];
        let mut k = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % cases.len();
                let (target, start) = &cases[k];
                q.copy_from_slice(start);
                black_box(solver.solve_in_place(&r, black_box(target), &mut q, None).expect("valid input"));
            });
        });
    }
    group.finish();

    let mut group = c.benchmark_group("ik_seed");
    let r = robot("planar20");
    let mut solver = IkSolver::new(&r, IkOptions::seed().with_trajectory(false)).expect("valid options");
    let target = Target::planar(0.0, 10.0, -FRAC_PI_4);
    let q_des = vec![0.0; 20];
    let mut q = vec![0.0; 20];
    group.bench_function("planar20", |b| {
        b.iter(|| {
            q.fill(0.0);
            black_box(solver.solve_in_place(&r, &target, &mut q, Some(&q_des)).expect("valid input"));
        });
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
