//! `fk/<robot>` and `fk_jacobian/<robot>` for the robots of the Pinocchio anchor, and
//! `sin_cos/{std,fast}`: one joint angle's sine and cosine, the largest share of FK.

use criterion::{Criterion, criterion_group, criterion_main};
use kinematics::{KinematicsWorkspace, dh_compose, forward_kinematics_unchecked, jacobian_unchecked};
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

    // yardstick for the same run: the plain DH loop with libm's sin/cos (the FK before
    // `fast_sin_cos_slice`), so that before/after ratios are measured side by side
    let mut naive = c.benchmark_group("fk_libm");
    for name in ["puma560", "panda"] {
        let r = robot(name);
        let s = states(&r, 1);
        let mut frames = vec![*r.base(); r.dof() + 1];
        let mut k = 0;
        naive.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                let q = black_box(&s.q[k]);
                let mut t = *r.base();
                for (i, j) in r.joints().iter().enumerate() {
                    let (theta, d) = j.dh_variables(q[i]);
                    t = dh_compose(&t, r.convention(), theta.sin_cos(), d, j.a(), (j.sin_alpha(), j.cos_alpha()));
                    frames[i + 1] = t;
                }
                black_box(t * *r.tool());
                black_box(&frames);
            });
        });
    }
    naive.finish();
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

    // 1000 joint angles per iteration: time per call = reported time / 1000
    let mut rng = test_kit::SplitMix64::new(7);
    let angles: Vec<f64> = (0..1000).map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)).collect();
    let mut sc = c.benchmark_group("sin_cos");
    sc.bench_function("std_x1000", |b| {
        b.iter(|| {
            black_box(&angles).iter().fold(0.0, |acc, &x| {
                let (s, c) = x.sin_cos();
                acc + s * c
            })
        });
    });
    sc.bench_function("fast_x1000", |b| {
        b.iter(|| {
            black_box(&angles).iter().fold(0.0, |acc, &x| {
                let (s, c) = linalg::fast_sin_cos(x);
                acc + s * c
            })
        });
    });
    let (mut sines, mut cosines) = (vec![0.0; 1000], vec![0.0; 1000]);
    sc.bench_function("fast_slice_x1000", |b| {
        b.iter(|| {
            linalg::fast_sin_cos_slice(black_box(&angles), &mut sines, &mut cosines);
            black_box((&sines, &cosines));
        });
    });
    sc.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
