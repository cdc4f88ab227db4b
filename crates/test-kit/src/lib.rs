//! The shared test kit of serialink: what every test needs, written once, so that a test file
//! holds what it checks and not the plumbing (rust-analyzer's `test-utils`).
//!
//! * Relative error ([`rel_err`], [`max_rel_err`], [`max_rel_err_mat`], [`max_abs_diff`]): the
//!   reference data's measure `max|got − want| / (1 + max|want|)`, whose floor of 1
//!   ([`SCALE_FLOOR`]) makes it absolute near zero and relative for large values; NaN and
//!   mismatched lengths never pass.
//! * [`reference`]: the reference files (`tests/data/reference/*.json`, read by dh-model's
//!   reader), every case of every file, and failure messages that name file, case and key.
//! * [`urdf`]: the URDF reference data (`tests/data/urdf/*.json`: each file's URDF, tip link
//!   and cases, read as reference cases for the same key map).
//! * [`quantity`] (feature `algorithms`): the map from a reference key (`T`, `J`, `tau`,
//!   `M_rigid`, `qdd_fd` …) to the call that computes it — one function,
//!   [`quantity::Evaluator::compute_via`], shared by the reference tests of the crates,
//!   `tests/integration` and `cargo xtask validate`.
//! * [`CountingAllocator`] and [`count_allocations`]: the proof that an algorithm does not
//!   allocate; a test binary installs the allocator in one line.
//! * [`random`]: seeded random robots, configurations and vectors ([`SplitMix64`]).
//! * [`mutate`]: the text edits of the loaders' fuzz-style property tests.
//!
//! # Layering
//!
//! Every crate of the workspace that has tests takes this crate as a dev-dependency, and
//! this crate depends on some of them: a dev-dependency cycle, which cargo allows. How far it
//! reaches depends on the kind of test:
//!
//! * An **integration test** (`tests/*.rs`, `examples/`) of, say, rnea-dynamics links the same
//!   `rnea_dynamics` library that this crate links: types are shared, everything here works.
//! * A **unit test** (`#[cfg(test)]` inside `src/`) is a second compilation of its crate, so
//!   a type of that crate seen through this one is a *different* type there.
//!
//! Hence two layers. The root — relative error, [`reference`] and [`urdf`] iteration, the
//! allocator, [`random`] — is built on linalg and dh-model only, which sit below every algorithm crate;
//! unit tests of kinematics, rnea-dynamics, ik-solver and fdyn-sim may use it (dh-model's and
//! linalg's own unit tests may use only the parts that carry none of their types).
//! [`quantity`] calls kinematics and rnea-dynamics; it exists only with the feature
//! `algorithms`, which those crates enable for their integration tests, and which no unit
//! test may use.
//!
//! # Example
//! ```
//! use test_kit::{SplitMix64, max_rel_err, random_configuration, random_robot, RandomRobotOptions};
//!
//! let robot = random_robot(7, 4, RandomRobotOptions::default());
//! let q = random_configuration(&robot, &mut SplitMix64::new(1));
//! assert_eq!(q.len(), 4);
//! assert_eq!(max_rel_err(&[2.0, 0.0], &[1.0, 0.0]), 0.5); // |2 − 1| / (1 + 1)
//! ```
#![warn(missing_docs)]

mod alloc;
pub mod mutate;
#[cfg(feature = "algorithms")]
pub mod quantity;
pub mod random;
pub mod reference;
mod rel;
pub mod urdf;

pub use alloc::{Allocations, CountingAllocator, count_allocations};
pub use random::{
    RandomRobotOptions, SplitMix64, random_configuration, random_robot, random_robot_spec, random_robots, random_vector,
};
pub use rel::{
    SCALE_FLOOR, max_abs, max_abs_diff, max_abs_mat, max_err_over_max, max_rel_err, max_rel_err_mat, rel_err, rows,
};
