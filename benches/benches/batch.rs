//! `batch/<algo>/<robot>`: the batch kernels over N = 4096 random states, **time per
//! configuration** (each iteration evaluates all N states; `iter_custom` divides its time by
//! N, so the reported estimate is ns per configuration, like Pinocchio's `*_batch_t*`).
//!
//! `<algo>_t1`: one thread (a local rayon pool of 1); `<algo>_t2`: a local pool of 2 (the
//! machine's cores here); `<algo>_one_lane`: one thread, the same SIMD-kernel source at one
//! lane (`Lanes::One`: what the lane width gives, on puma560 and panda); `<algo>_scalar`: the
//! scalar kernel of the crate below, one call per state in a loop, in the same run. Algorithms: `fk`, `fk_jacobian`, `rnea` (full model),
//! `mass_matrix` (CRBA, full model), `fd` (forward dynamics, full model: ABA; also on
//! `puma560_rotor`, the reference Puma with Siciliano's full rotor model, whose forward
//! dynamics is CRBA + Cholesky).
//!
//! `batch/<fk|rnea|fd>_outside/<puma560|panda>`: the batch call from criterion's thread,
//! outside any pool, on rayon's global pool (`RAYON_NUM_THREADS`, by default one thread per
//! core) beside the calling thread, as a program calls it from `main`.
//!
//! `batch/<rnea|fd>_derivatives_<scalar|t1|t2>/<puma560|panda>`: the analytic derivatives of
//! the inverse and forward dynamics (full model), the scalar kernel in a loop beside the batch
//! call on one and two threads.
//!
//! Two sweeps, for the plots of `cargo xtask bench` (criterion ids `group/robot/N`, N the
//! states per call, criterion's parameter):
//! - `batch_states/<algo>_<t1|t2>/panda/<N>`: time per configuration against N
//!   ([`SWEEP_STATES`]), fk and rnea;
//! - `batch_dof/<algo>_<scalar|t1>/planar<n>/4096`: time per configuration against the
//!   joint count n ([`SWEEP_DOF`]), fk, rnea and mass_matrix, the scalar loop beside the
//!   batch kernel.

use std::hint::black_box;
use std::time::{Duration, Instant};

use batch::{BatchModel, Lanes};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kinematics::{KinematicsWorkspace, forward_kinematics_unchecked, jacobian_unchecked};
use rnea_dynamics::{
    DerivativesWorkspace, DynamicsWorkspace, FdMethod, FdWorkspace, Motors, RneaOptions, crba_unchecked,
    forward_dynamics_derivatives_unchecked, forward_dynamics_unchecked, rnea_derivatives_unchecked, rnea_unchecked,
};
use serialink_benches::robot;
use test_kit::{SplitMix64, random_configuration, random_vector};

/// States per call.
const N: usize = 4096;
const ROBOTS: &[&str] = &["puma560", "panda", "planar7", "planar20"];
/// The robots of the `<algo>_one_lane` groups.
const LANE_ROBOTS: &[&str] = &["puma560", "panda"];
/// The extra robot of the `fd` groups: Siciliano's full rotor model (CRBA + Cholesky).
const FULL_ROTOR: &str = "puma560_rotor";

/// A built-in robot, or [`FULL_ROTOR`] from the reference data.
fn bench_robot(name: &str) -> dh_model::Robot {
    if name == FULL_ROTOR {
        let r = test_kit::reference::reference_data().into_iter().find(|r| r.name == FULL_ROTOR);
        return r.unwrap_or_else(|| panic!("no reference robot {FULL_ROTOR}")).robot().clone();
    }
    robot(name)
}
/// States per call of the `batch_states` sweep.
const SWEEP_STATES: &[usize] = &[1, 8, 64, 512, 4096, 32768];
/// The robot of the `batch_states` sweep.
const SWEEP_STATES_ROBOT: &str = "panda";
/// Joint counts of the `batch_dof` sweep (planar chains, N states per call).
const SWEEP_DOF: &[usize] = &[2, 4, 7, 10, 14, 20];
/// Algorithms of both sweeps.
const SWEEP_ALGOS: &[&str] = &["fk", "rnea"];
/// Algorithms of the `batch_dof` sweep alone: the mass matrix's two lane variants (joint frame
/// by joint frame below 10 joints, base-frame projections from 10 on).
const SWEEP_DOF_ALGOS: &[&str] = &["fk", "rnea", "mass_matrix"];

struct Flat {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

/// `rows` random states of `r` (seed 1), flat row-major.
fn flat(r: &dh_model::Robot, rows: usize) -> Flat {
    let mut rng = SplitMix64::new(1);
    let n = r.dof();
    let q = (0..rows).flat_map(|_| random_configuration(r, &mut rng)).collect();
    Flat { q, qd: random_vector(rows * n, -2.0, 2.0, &mut rng), qdd: random_vector(rows * n, -2.0, 2.0, &mut rng) }
}

/// Times `iters` calls of `f` (each `rows` configurations), per configuration.
fn per_config(iters: u64, rows: usize, mut f: impl FnMut()) -> Duration {
    let start = Instant::now();
    for _ in 0..iters {
        f();
    }
    start.elapsed() / u32::try_from(rows).unwrap_or(u32::MAX)
}

/// The scalar workspaces of one robot.
struct Scalar {
    kin: KinematicsWorkspace,
    dynw: DynamicsWorkspace,
    fdw: FdWorkspace,
}

impl Scalar {
    fn new(r: &dh_model::Robot) -> Self {
        Self { kin: KinematicsWorkspace::new(r), dynw: DynamicsWorkspace::new(r), fdw: FdWorkspace::new(r) }
    }

    /// `algo` on every state of `s` (`rows` of them), one scalar call per state.
    fn run(&mut self, r: &dh_model::Robot, algo: &str, s: &Flat, rows: usize) {
        let n = r.dof();
        for k in 0..rows {
            let i = k * n..(k + 1) * n;
            let (q, qd, qdd) = (&s.q[i.clone()], &s.qd[i.clone()], &s.qdd[i]);
            match algo {
                "fk" => _ = black_box(forward_kinematics_unchecked(r, &mut self.kin, q)),
                "fk_jacobian" => _ = black_box(jacobian_unchecked(r, &mut self.kin, q)),
                "rnea" => _ = black_box(rnea_unchecked(r, &mut self.dynw, q, qd, qdd, RneaOptions::FULL)),
                "mass_matrix" => _ = black_box(crba_unchecked(r, &mut self.dynw, q, Motors::Model)),
                _ => {
                    _ = black_box(forward_dynamics_unchecked(
                        r,
                        &mut self.fdw,
                        FdMethod::Auto,
                        q,
                        qd,
                        qdd,
                        RneaOptions::FULL,
                    ))
                }
            }
        }
    }
}

/// The output buffers of the batch kernels for `rows` states of `n` joints.
struct Outputs {
    out: Vec<f64>,
    jac: Vec<f64>,
}

impl Outputs {
    fn new(rows: usize, n: usize) -> Self {
        Self { out: vec![0.0; rows * 16.max(6 * n).max(n * n)], jac: vec![0.0; rows * 6 * n] }
    }

    /// `algo` on the `rows` states of `s` by the batch kernel (threads: the caller's pool).
    fn run(&mut self, m: &BatchModel, algo: &str, s: &Flat, rows: usize) {
        let n = m.robot().dof();
        let out = &mut self.out;
        let r = match algo {
            "fk" => batch::fk(m, &s.q, &mut out[..rows * 16]),
            "fk_jacobian" => batch::fk_jacobian(m, &s.q, &mut out[..rows * 16], &mut self.jac),
            "rnea" => batch::rnea(m, &s.q, &s.qd, &s.qdd, &mut out[..rows * n]),
            "mass_matrix" => batch::mass_matrix(m, &s.q, &mut out[..rows * n * n]),
            _ => batch::forward_dynamics(m, &s.q, &s.qd, &s.qdd, &mut out[..rows * n]),
        };
        black_box(r).unwrap();
        black_box(&out);
    }
}

fn bench(c: &mut Criterion) {
    let pools: Vec<(&str, rayon::ThreadPool)> = [("t1", 1), ("t2", 2)]
        .into_iter()
        .map(|(name, k)| (name, rayon::ThreadPoolBuilder::new().num_threads(k).build().unwrap()))
        .collect();
    for algo in ["fk", "fk_jacobian", "rnea", "mass_matrix", "fd"] {
        let robots: Vec<&str> = ROBOTS.iter().copied().chain((algo == "fd").then_some(FULL_ROTOR)).collect();
        let mut g = c.benchmark_group(format!("batch/{algo}_scalar"));
        for name in &robots {
            let r = bench_robot(name);
            let s = flat(&r, N);
            let mut ws = Scalar::new(&r);
            g.bench_function(*name, |b| b.iter_custom(|iters| per_config(iters, N, || ws.run(&r, algo, &s, N))));
        }
        g.finish();
        for (threads, pool) in &pools {
            let mut g = c.benchmark_group(format!("batch/{algo}_{threads}"));
            for name in &robots {
                let r = bench_robot(name);
                let m = BatchModel::new(&r).unwrap();
                let s = flat(&r, N);
                let mut o = Outputs::new(N, r.dof());
                g.bench_function(*name, |b| {
                    b.iter_custom(|iters| pool.install(|| per_config(iters, N, || o.run(&m, algo, &s, N))));
                });
            }
            g.finish();
        }
        let mut g = c.benchmark_group(format!("batch/{algo}_one_lane"));
        for name in LANE_ROBOTS {
            let r = bench_robot(name);
            let m = BatchModel::new(&r).unwrap().with_lanes(Lanes::One);
            let s = flat(&r, N);
            let mut o = Outputs::new(N, r.dof());
            let (_, pool) = &pools[0];
            g.bench_function(*name, |b| {
                b.iter_custom(|iters| pool.install(|| per_config(iters, N, || o.run(&m, algo, &s, N))));
            });
        }
        g.finish();
    }
    outside(c);
    derivatives(c, &pools);
    sweeps(c, &pools);
}

/// The `batch/<algo>_outside/<robot>` groups: the batch call from criterion's own thread,
/// outside any rayon pool, as a program calls it from `main`: the call runs on rayon's global
/// pool (`RAYON_NUM_THREADS` threads, by default one per core) and the calling thread.
fn outside(c: &mut Criterion) {
    for algo in ["fk", "rnea", "fd"] {
        let mut g = c.benchmark_group(format!("batch/{algo}_outside"));
        for name in LANE_ROBOTS {
            let r = bench_robot(name);
            let m = BatchModel::new(&r).unwrap();
            let s = flat(&r, N);
            let mut o = Outputs::new(N, r.dof());
            g.bench_function(*name, |b| b.iter_custom(|iters| per_config(iters, N, || o.run(&m, algo, &s, N))));
        }
        g.finish();
    }
}

/// The robots of the derivative groups.
const DERIVATIVE_ROBOTS: &[&str] = &["puma560", "panda"];

/// The `batch/<rnea|fd>_derivatives_*` groups (see the file's doc).
fn derivatives(c: &mut Criterion, pools: &[(&str, rayon::ThreadPool)]) {
    for algo in ["rnea_derivatives", "fd_derivatives"] {
        let mut g = c.benchmark_group(format!("batch/{algo}_scalar"));
        for name in DERIVATIVE_ROBOTS {
            let r = robot(name);
            let n = r.dof();
            let s = flat(&r, N);
            let mut ws = DerivativesWorkspace::new(&r);
            g.bench_function(*name, |b| {
                b.iter_custom(|iters| {
                    per_config(iters, N, || {
                        for k in 0..N {
                            let i = k * n..(k + 1) * n;
                            let (q, qd, x) = (&s.q[i.clone()], &s.qd[i.clone()], &s.qdd[i]);
                            if algo == "rnea_derivatives" {
                                _ = black_box(rnea_derivatives_unchecked(&r, &mut ws, q, qd, x, RneaOptions::FULL));
                            } else {
                                _ = black_box(forward_dynamics_derivatives_unchecked(
                                    &r,
                                    &mut ws,
                                    q,
                                    qd,
                                    x,
                                    RneaOptions::FULL,
                                ));
                            }
                        }
                    })
                });
            });
        }
        g.finish();
        for (threads, pool) in pools {
            let mut g = c.benchmark_group(format!("batch/{algo}_{threads}"));
            for name in DERIVATIVE_ROBOTS {
                let r = robot(name);
                let m = BatchModel::new(&r).unwrap();
                let n = r.dof();
                let s = flat(&r, N);
                let (mut v, mut kink) = (vec![0.0; N * n], vec![false; N * n]);
                let mut mats = vec![vec![0.0; N * n * n]; 3];
                g.bench_function(*name, |b| {
                    b.iter_custom(|iters| {
                        pool.install(|| {
                            per_config(iters, N, || {
                                let [a, b2, c2] = &mut mats[..] else { unreachable!() };
                                let r = if algo == "rnea_derivatives" {
                                    let out = batch::RneaDerivativesOut {
                                        tau: &mut v,
                                        dtau_dq: a,
                                        dtau_dqd: b2,
                                        coulomb_kink: &mut kink,
                                    };
                                    batch::rnea_derivatives(&m, &s.q, &s.qd, &s.qdd, RneaOptions::FULL, out)
                                } else {
                                    let out = batch::ForwardDynamicsDerivativesOut {
                                        qdd: &mut v,
                                        dqdd_dq: a,
                                        dqdd_dqd: b2,
                                        dqdd_dtau: c2,
                                        coulomb_kink: &mut kink,
                                    };
                                    batch::forward_dynamics_derivatives(&m, &s.q, &s.qd, &s.qdd, RneaOptions::FULL, out)
                                };
                                black_box(r).unwrap();
                            })
                        })
                    });
                });
            }
            g.finish();
        }
    }
}

/// The `batch_states` and `batch_dof` sweeps (see the file's doc).
fn sweeps(c: &mut Criterion, pools: &[(&str, rayon::ThreadPool)]) {
    for algo in SWEEP_ALGOS {
        for (threads, pool) in pools {
            let mut g = c.benchmark_group(format!("batch_states/{algo}_{threads}"));
            let r = robot(SWEEP_STATES_ROBOT);
            let m = BatchModel::new(&r).unwrap();
            for &rows in SWEEP_STATES {
                let s = flat(&r, rows);
                let mut o = Outputs::new(rows, r.dof());
                g.bench_function(BenchmarkId::new(SWEEP_STATES_ROBOT, rows), |b| {
                    b.iter_custom(|iters| pool.install(|| per_config(iters, rows, || o.run(&m, algo, &s, rows))));
                });
            }
            g.finish();
        }
    }
    for algo in SWEEP_DOF_ALGOS {
        let mut g = c.benchmark_group(format!("batch_dof/{algo}_scalar"));
        for &n in SWEEP_DOF {
            let name = format!("planar{n}");
            let r = robot(&name);
            let s = flat(&r, N);
            let mut ws = Scalar::new(&r);
            g.bench_function(BenchmarkId::new(&name, N), |b| {
                b.iter_custom(|iters| per_config(iters, N, || ws.run(&r, algo, &s, N)));
            });
        }
        g.finish();
        let (_, pool) = &pools[0];
        let mut g = c.benchmark_group(format!("batch_dof/{algo}_t1"));
        for &n in SWEEP_DOF {
            let name = format!("planar{n}");
            let r = robot(&name);
            let m = BatchModel::new(&r).unwrap();
            let s = flat(&r, N);
            let mut o = Outputs::new(N, n);
            g.bench_function(BenchmarkId::new(&name, N), |b| {
                b.iter_custom(|iters| pool.install(|| per_config(iters, N, || o.run(&m, algo, &s, N))));
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
