//! The robots and states every test runs on, and the one comparison.

use batch::Lanes;
use dh_model::{Convention, Robot, RotorModel};
use test_kit::random::{RandomRobotOptions, SplitMix64, random_configuration, random_robot, random_vector};

/// Every reference robot and random robots of every kind (both conventions, prismatic
/// joints, base and tool, rotors of both models with friction), with a label.
pub fn robots() -> Vec<(String, Robot)> {
    let mut out: Vec<(String, Robot)> =
        test_kit::reference::reference_data().into_iter().map(|r| (r.name.clone(), r.robot().clone())).collect();
    let mut seed = 100;
    for convention in [Convention::Standard, Convention::Modified] {
        for (drives, rotor_model) in
            [(false, RotorModel::Reflected), (true, RotorModel::Reflected), (true, RotorModel::Full)]
        {
            // 10 joints: rows wider than the fixed-size transpositions of 1–8
            for n in [1, 3, 7, 10] {
                seed += 1;
                let opts = RandomRobotOptions {
                    convention,
                    prismatic_probability: 0.3,
                    drives,
                    rotor_model,
                    base_and_tool: true,
                };
                out.push((
                    format!("random seed {seed} n {n} {convention:?} {rotor_model:?} drives {drives}"),
                    random_robot(seed, n, opts),
                ));
            }
        }
    }
    out
}

/// N random states of `robot`, row-major: q inside the limits, q̇, q̈, τ in [−2, 2].
pub struct States {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub tau: Vec<f64>,
}

pub fn states(robot: &Robot, rows: usize, seed: u64) -> States {
    let n = robot.dof();
    let mut rng = SplitMix64::new(seed);
    let mut q = Vec::with_capacity(rows * n);
    for _ in 0..rows {
        q.extend(random_configuration(robot, &mut rng));
    }
    let qd = random_vector(rows * n, -2.0, 2.0, &mut rng);
    let qdd = random_vector(rows * n, -2.0, 2.0, &mut rng);
    let tau = random_vector(rows * n, -2.0, 2.0, &mut rng);
    States { q, qd, qdd, tau }
}

/// The SIMD widths this CPU runs: [`Lanes::Auto`], [`Lanes::One`], and [`Lanes::Avx2`] and
/// [`Lanes::Sse42`] where they are narrower than Auto's, so that every kernel width the CPU has
/// is tested.
pub fn simd_lanes() -> Vec<Lanes> {
    let mut lanes = vec![Lanes::Auto, Lanes::One];
    for narrower in [Lanes::Avx2, Lanes::Sse42] {
        if narrower.width() < Lanes::Auto.width() {
            lanes.push(narrower);
        }
    }
    lanes
}

/// [`simd_lanes`] and the scalar path, [`Lanes::PerRow`].
pub fn all_lanes() -> Vec<Lanes> {
    let mut lanes = simd_lanes();
    lanes.push(Lanes::PerRow);
    lanes
}

/// Row counts: none, one, not a multiple of any lane width (2, 4, 8), and more than one
/// chunk of rows (`CHUNK_ROWS` = 32), so that several threads share the work.
pub const ROWS: &[usize] = &[0, 1, 2, 3, 5, 9, 13, 17, 203];

/// The batch result equals the scalar one: relative error (floor 1) at most 1e-14 per row.
#[track_caller]
pub fn assert_rows_close(what: &str, got: &[f64], want: &[f64], width: usize) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (row, (g, w)) in got.chunks(width).zip(want.chunks(width)).enumerate() {
        let e = test_kit::max_rel_err(g, w);
        assert!(e <= 1e-14, "{what}: row {row} differs by {e:e}\n got {g:?}\nwant {w:?}");
    }
}
