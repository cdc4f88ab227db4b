//! `rnea_derivatives/<robot>` and `fd_derivatives/<robot>`: the analytic derivatives of the
//! inverse dynamics (∂τ/∂q, ∂τ/∂q̇) and of the forward dynamics (∂q̈/∂q, ∂q̈/∂q̇, M⁻¹) with
//! gravity, friction and rotors (`RneaOptions::FULL`), on the robots of Pinocchio's
//! `computeRNEADerivatives` / `computeABADerivatives` comparison (issue 13).

use criterion::{Criterion, criterion_group, criterion_main};
use dh_model::Robot;
use rnea_dynamics::{
    DerivativesWorkspace, RneaOptions, forward_dynamics_derivatives_unchecked, rnea_derivatives_unchecked,
};
use serialink_benches::{States, state_group};
use std::hint::black_box;

const ROBOTS: &[&str] = &["puma560", "panda", "planar20"];

fn group(c: &mut Criterion, group: &str, call: impl FnMut(&Robot, &mut DerivativesWorkspace, &States, usize)) {
    state_group(c, group, ROBOTS, DerivativesWorkspace::new, call);
}

fn bench(c: &mut Criterion) {
    group(c, "rnea_derivatives", |r, ws, s, k| {
        black_box(rnea_derivatives_unchecked(
            r,
            ws,
            black_box(&s.q[k]),
            black_box(&s.qd[k]),
            black_box(&s.qdd[k]),
            RneaOptions::FULL,
        ));
    });
    // the states' third vector as τ, as the forward-dynamics benches do
    group(c, "fd_derivatives", |r, ws, s, k| {
        black_box(
            forward_dynamics_derivatives_unchecked(
                r,
                ws,
                black_box(&s.q[k]),
                black_box(&s.qd[k]),
                black_box(&s.qdd[k]),
                RneaOptions::FULL,
            )
            .unwrap(),
        );
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
