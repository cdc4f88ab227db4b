//! `batch/<algo>/<robot>`: the batch kernels over N = 4096 random states, **time per
//! configuration** (each iteration evaluates all N states; `iter_custom` divides its time by
//! N, so the reported estimate is ns per configuration, like Pinocchio's `*_batch_t*`).
//!
//! `<algo>_t1`: one thread (a local rayon pool of 1); `<algo>_t2`: a local pool of 2 (the
//! machine's cores here); `<algo>_scalar`: the scalar kernel of the crate below, one call per
//! state in a loop, in the same run. Algorithms: `fk`, `fk_jacobian`, `rnea` (full model),
//! `mass_matrix` (CRBA, full model), `fd` (forward dynamics, full model: ABA).

use std::hint::black_box;
use std::time::{Duration, Instant};

use batch::BatchModel;
use criterion::{Criterion, criterion_group, criterion_main};
use fdyn_sim::{FdMethod, FdWorkspace, forward_dynamics_unchecked};
use kinematics::{KinematicsWorkspace, forward_kinematics_unchecked, jacobian_unchecked};
use rnea_dynamics::{DynamicsWorkspace, Motors, RneaOptions, crba_unchecked, rnea_unchecked};
use serialink_benches::robot;
use test_kit::{SplitMix64, random_configuration, random_vector};

/// States per call.
const N: usize = 4096;
const ROBOTS: &[&str] = &["puma560", "panda", "planar7", "planar20"];

struct Flat {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

fn flat(r: &dh_model::Robot) -> Flat {
    let mut rng = SplitMix64::new(1);
    let n = r.dof();
    let q = (0..N).flat_map(|_| random_configuration(r, &mut rng)).collect();
    Flat { q, qd: random_vector(N * n, -2.0, 2.0, &mut rng), qdd: random_vector(N * n, -2.0, 2.0, &mut rng) }
}

/// Times `iters` calls of `f` (each N configurations), per configuration.
fn per_config(iters: u64, mut f: impl FnMut()) -> Duration {
    let start = Instant::now();
    for _ in 0..iters {
        f();
    }
    start.elapsed() / u32::try_from(N).unwrap_or(u32::MAX)
}

fn bench(c: &mut Criterion) {
    let pools: Vec<(&str, rayon::ThreadPool)> = [("t1", 1), ("t2", 2)]
        .into_iter()
        .map(|(name, k)| (name, rayon::ThreadPoolBuilder::new().num_threads(k).build().unwrap()))
        .collect();
    for algo in ["fk", "fk_jacobian", "rnea", "mass_matrix", "fd"] {
        let mut g = c.benchmark_group(format!("batch/{algo}_scalar"));
        for name in ROBOTS {
            let r = robot(name);
            let s = flat(&r);
            let n = r.dof();
            let mut kin = KinematicsWorkspace::new(&r);
            let mut dynw = DynamicsWorkspace::new(&r);
            let mut fdw = FdWorkspace::new(&r);
            g.bench_function(*name, |b| {
                b.iter_custom(|iters| {
                    per_config(iters, || {
                        for k in 0..N {
                            let i = k * n..(k + 1) * n;
                            let (q, qd, qdd) = (&s.q[i.clone()], &s.qd[i.clone()], &s.qdd[i]);
                            match algo {
                                "fk" => _ = black_box(forward_kinematics_unchecked(&r, &mut kin, q)),
                                "fk_jacobian" => _ = black_box(jacobian_unchecked(&r, &mut kin, q)),
                                "rnea" => _ = black_box(rnea_unchecked(&r, &mut dynw, q, qd, qdd, RneaOptions::FULL)),
                                "mass_matrix" => _ = black_box(crba_unchecked(&r, &mut dynw, q, Motors::Model)),
                                _ => {
                                    _ = black_box(forward_dynamics_unchecked(
                                        &r,
                                        &mut fdw,
                                        FdMethod::Auto,
                                        q,
                                        qd,
                                        qdd,
                                        RneaOptions::FULL,
                                    ))
                                }
                            }
                        }
                    })
                });
            });
        }
        g.finish();
        for (threads, pool) in &pools {
            let mut g = c.benchmark_group(format!("batch/{algo}_{threads}"));
            for name in ROBOTS {
                let r = robot(name);
                let m = BatchModel::new(&r).unwrap();
                let s = flat(&r);
                let n = r.dof();
                let mut out = vec![0.0; N * 16.max(6 * n).max(n * n)];
                let mut jac = vec![0.0; N * 6 * n];
                g.bench_function(*name, |b| {
                    b.iter_custom(|iters| {
                        pool.install(|| {
                            per_config(iters, || {
                                let r = match algo {
                                    "fk" => batch::fk(&m, &s.q, &mut out[..N * 16]),
                                    "fk_jacobian" => batch::fk_jacobian(&m, &s.q, &mut out[..N * 16], &mut jac),
                                    "rnea" => batch::rnea(&m, &s.q, &s.qd, &s.qdd, &mut out[..N * n]),
                                    "mass_matrix" => batch::mass_matrix(&m, &s.q, &mut out[..N * n * n]),
                                    _ => batch::forward_dynamics(&m, &s.q, &s.qd, &s.qdd, &mut out[..N * n]),
                                };
                                black_box(r).unwrap();
                                black_box(&out);
                            })
                        })
                    });
                });
            }
            g.finish();
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
