//! `rnea/<robot>`, `mass_rnea_columns/<robot>`, `mass_crba/<robot>` and `bias/<robot>`:
//! inverse dynamics with gravity, friction and rotors (`RneaOptions::FULL`), the mass
//! matrix from n RNEA columns and by CRBA, and the bias torques (q̈ = 0), on the robots of
//! the Pinocchio anchor plus the one-link arm.

use criterion::{Criterion, criterion_group, criterion_main};
use rnea_dynamics::{
    DynamicsWorkspace, Motors, RneaOptions, bias_torques_unchecked, crba_unchecked, mass_matrix_rnea_unchecked,
    rnea_unchecked,
};
use serialink_benches::{robot, states};
use std::hint::black_box;

const ROBOTS: &[&str] = &["puma560", "panda", "planar1", "planar3", "planar7", "planar20", "planar50", "planar100"];

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("rnea");
    for name in ROBOTS {
        let r = robot(name);
        let s = states(&r, 1);
        let mut ws = DynamicsWorkspace::new(&r);
        let mut k = 0;
        g.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                black_box(rnea_unchecked(
                    &r,
                    &mut ws,
                    black_box(&s.q[k]),
                    black_box(&s.qd[k]),
                    black_box(&s.qdd[k]),
                    RneaOptions::FULL,
                ));
            });
        });
    }
    g.finish();

    let mut g = c.benchmark_group("mass_rnea_columns");
    for name in ROBOTS {
        let r = robot(name);
        let s = states(&r, 1);
        let mut ws = DynamicsWorkspace::new(&r);
        let mut k = 0;
        g.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                black_box(mass_matrix_rnea_unchecked(&r, &mut ws, black_box(&s.q[k]), Motors::Model));
            });
        });
    }
    g.finish();

    let mut g = c.benchmark_group("mass_crba");
    for name in ROBOTS {
        let r = robot(name);
        let s = states(&r, 1);
        let mut ws = DynamicsWorkspace::new(&r);
        let mut k = 0;
        g.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                black_box(crba_unchecked(&r, &mut ws, black_box(&s.q[k]), Motors::Model));
            });
        });
    }
    g.finish();

    let mut g = c.benchmark_group("bias");
    for name in ROBOTS {
        let r = robot(name);
        let s = states(&r, 1);
        let mut ws = DynamicsWorkspace::new(&r);
        let mut k = 0;
        g.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                black_box(bias_torques_unchecked(
                    &r,
                    &mut ws,
                    black_box(&s.q[k]),
                    black_box(&s.qd[k]),
                    RneaOptions::FULL,
                ));
            });
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
