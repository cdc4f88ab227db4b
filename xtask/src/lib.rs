//! Workspace tasks of serialink, run as `cargo xtask <command>` (alias in `.cargo/config.toml`).
//!
//! * [`validate`]: every reference file against the workspace's algorithms, then cross-crate
//!   checks on the built-in and seeded random robots; one table of PASS/FAIL/MISSING rows.
//! * [`bench`](mod@bench): runs the criterion benchmarks of `benches/` between two runs of
//!   `cpu_calib` (the machine's effective clock and FMA rates) and writes
//!   `target/bench/report.{json,md}` with the Pinocchio anchor and the `k` peer side by side,
//!   and log-log SVG plots of time against the number of joints; a full run also replaces the
//!   generated block of `benches/RESULTS.md`.
//!
//! The logic lives in this library so that it is tested like any other code; `main.rs` only
//! parses the command line ([`cli`]) and dispatches.
#![warn(missing_docs)]

pub mod bench;
pub mod cli;
mod error;
pub mod validate;

use std::path::{Path, PathBuf};

pub use error::XtaskError;

/// The workspace root: the parent of this crate's directory.
#[must_use]
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map_or_else(|| manifest.to_path_buf(), Path::to_path_buf)
}

/// The cargo to shell out to: `$CARGO` (set by cargo for `cargo run`), else `cargo`.
#[must_use]
pub fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string())
}
