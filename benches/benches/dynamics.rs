//! `rnea/<robot>`, `mass_rnea_columns/<robot>`, `mass_crba/<robot>` and `bias/<robot>`:
//! inverse dynamics with gravity, friction and rotors (`RneaOptions::FULL`), the mass
//! matrix from n RNEA columns and by CRBA, and the bias torques (q̈ = 0), on the robots of
//! the Pinocchio anchor plus the one-link arm.

use criterion::{Criterion, criterion_group, criterion_main};
use dh_model::Robot;
use rnea_dynamics::{
    DynamicsWorkspace, Motors, RneaOptions, bias_torques_unchecked, crba_unchecked, mass_matrix_rnea_unchecked,
    rnea_unchecked,
};
use serialink_benches::{States, state_group};
use std::hint::black_box;

const ROBOTS: &[&str] = &["puma560", "panda", "planar1", "planar3", "planar7", "planar20", "planar50", "planar100"];

fn group(c: &mut Criterion, group: &str, call: impl FnMut(&Robot, &mut DynamicsWorkspace, &States, usize)) {
    state_group(c, group, ROBOTS, DynamicsWorkspace::new, call);
}

fn bench(c: &mut Criterion) {
    group(c, "rnea", |r, ws, s, k| {
        black_box(rnea_unchecked(
            r,
            ws,
            black_box(&s.q[k]),
            black_box(&s.qd[k]),
            black_box(&s.qdd[k]),
            RneaOptions::FULL,
        ));
    });
    group(c, "mass_rnea_columns", |r, ws, s, k| {
        black_box(mass_matrix_rnea_unchecked(r, ws, black_box(&s.q[k]), Motors::Model));
    });
    group(c, "mass_crba", |r, ws, s, k| {
        black_box(crba_unchecked(r, ws, black_box(&s.q[k]), Motors::Model));
    });
    group(c, "bias", |r, ws, s, k| {
        black_box(bias_torques_unchecked(r, ws, black_box(&s.q[k]), black_box(&s.qd[k]), RneaOptions::FULL));
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
