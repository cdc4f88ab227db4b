//! `fd_rnea_columns/<robot>`, `fd_crba/<robot>`, `fd_aba/<robot>`: forward dynamics q̈(q, q̇, τ)
//! three ways, with gravity and the rotors' reflected inertia (Pinocchio's armature), no
//! friction — what Pinocchio's `aba` and `fd_crba_chol` compute in the anchor
//! (`shared/anchors/pinocchio`). `simulate_rk4_1s_1khz/<robot>`: one simulated second of RK4 at
//! Δt = 1 ms (1000 steps, 4000 forward-dynamics calls) with the full model (friction and
//! stick–slip included), from a random state.

use criterion::{Criterion, criterion_group, criterion_main};
use fdyn_sim::{Integrator, Motors, RneaOptions, SimOptions, Simulator, ZeroTorque};
use rnea_dynamics::{DynamicsWorkspace, FdMethod, FdWorkspace, aba_unchecked, forward_dynamics_unchecked};
use serialink_benches::{BENCH_ROBOTS, robot, state_group, states};
use std::hint::black_box;

/// Gravity and reflected rotor inertia, no friction: the model of Pinocchio's `aba`.
const OPTS: RneaOptions = RneaOptions { gravity: true, friction: false, motors: Motors::Model };

fn bench(c: &mut Criterion) {
    state_group(c, "fd_rnea_columns", BENCH_ROBOTS, FdWorkspace::new, |r, ws, s, k| {
        black_box(forward_dynamics_unchecked(
            r,
            ws,
            FdMethod::RneaColumns,
            black_box(&s.q[k]),
            black_box(&s.qd[k]),
            &s.qdd[k],
            OPTS,
        ));
    });
    state_group(c, "fd_crba", BENCH_ROBOTS, FdWorkspace::new, |r, ws, s, k| {
        black_box(forward_dynamics_unchecked(
            r,
            ws,
            FdMethod::Crba,
            black_box(&s.q[k]),
            black_box(&s.qd[k]),
            &s.qdd[k],
            OPTS,
        ));
    });
    state_group(c, "fd_aba", BENCH_ROBOTS, DynamicsWorkspace::new, |r, ws, s, k| {
        black_box(aba_unchecked(r, ws, black_box(&s.q[k]), black_box(&s.qd[k]), &s.qdd[k], OPTS));
    });

    let mut g = c.benchmark_group("simulate_rk4_1s_1khz");
    g.sample_size(10);
    for name in ["puma560", "panda", "planar3", "planar20"] {
        let r = robot(name);
        let s = states(&r, 2);
        let opts = SimOptions {
            integrator: Integrator::Rk4,
            dt: 1e-3,
            duration: 1.0,
            record_every: 1000,
            ..SimOptions::default()
        };
        let mut sim = Simulator::new(&r, opts).unwrap();
        let mut k = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % s.q.len();
                black_box(sim.simulate(&s.q[k], &s.qd[k], &mut ZeroTorque).unwrap());
            });
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
