//! `fk/<robot>` and `fk_jacobian/<robot>`.

use criterion::{Criterion, criterion_group, criterion_main};
use kinematics::{KinematicsWorkspace, forward_kinematics_unchecked, jacobian_unchecked};
use serialink_benches::{BENCH_ROBOTS, robot, states};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut fk = c.benchmark_group("fk");
    for name in BENCH_ROBOTS {
        let r = robot(name);
        let s = states(&r, 1);
        let mut ws = KinematicsWorkspace::new(&r);
        let mut k = 0;
        fk.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                forward_kinematics_unchecked(&r, &mut ws, black_box(&s.q[k]));
                black_box(ws.end_effector());
            });
        });
    }
    fk.finish();
    let mut fj = c.benchmark_group("fk_jacobian");
    for name in BENCH_ROBOTS {
        let r = robot(name);
        let s = states(&r, 1);
        let mut ws = KinematicsWorkspace::new(&r);
        let mut k = 0;
        fj.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                jacobian_unchecked(&r, &mut ws, black_box(&s.q[k]));
                black_box(ws.jacobian());
            });
        });
    }
    fj.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
