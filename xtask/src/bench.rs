//! `cargo xtask bench`: runs the criterion benchmarks of `benches/` and writes the reports.
//!
//! 1. `$CARGO bench -p serialink-benches --bench '*' -- [quick times] [FILTER]` (every bench
//!    target, not the library, whose libtest harness would reject criterion's options).
//! 2. Every `<criterion>/<group>/<robot>/new/estimates.json` written by that run (median point
//!    estimate and its confidence bounds) becomes a row of `target/bench/report.json`.
//! 3. `target/bench/report.md`: the table with the Pinocchio anchor
//!    (`benches/anchors/pinocchio_results_cpp.jsonl`) and the ratio, the `k` peer table, and
//!    the log-log plots `mass_matrix.svg` and `forward_dynamics.svg` of time against N; the
//!    batch sweeps (`batch_states/…/<robot>/<N>`, `batch_dof/…/planar<n>/<N>`) in tables of
//!    their own and the plots `batch_states.svg` (time per configuration against the states
//!    per call N) and `batch_dof.svg` (against the joint count n).

mod anchors;
mod criterion;
mod report;
mod svg;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

pub use anchors::{ANCHOR_BUILD, Anchor, default_anchor_path, pinocchio_algo};
pub use criterion::{BenchRow, GROUP_ORDER, builtin_dof, collect, read_benchmark};
pub use report::{
    BATCH_DOF, BATCH_DOF_SVG, BATCH_STATES, BATCH_STATES_SVG, FORWARD_DYNAMICS_SVG, MASS_MATRIX_SVG, PLOTS, Written,
    plots, to_json, to_markdown, write,
};
pub use svg::{Series, format_ns, loglog_svg};

use crate::XtaskError;
use crate::cli::BenchArgs;

/// The package whose benches are run.
pub const BENCH_PACKAGE: &str = "serialink-benches";

/// Criterion options of `--quick`: about 1 s per benchmark, so that the ~100 benchmarks of the
/// workspace finish in well under 3 minutes once built.
pub const QUICK_ARGS: &[&str] =
    &["--warm-up-time", "0.2", "--measurement-time", "0.6", "--sample-size", "10", "--nresamples", "10000"];

/// Where the results are read and the reports written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BenchPaths {
    /// Criterion's output directory (`$CRITERION_HOME`, else `<target>/criterion`).
    pub criterion_dir: PathBuf,
    /// Report directory (`<target>/bench`).
    pub out_dir: PathBuf,
    /// Pinocchio anchor file, if any.
    pub anchor: Option<PathBuf>,
}

impl BenchPaths {
    /// The paths of a workspace: target directory `$CARGO_TARGET_DIR` or `<root>/target`.
    #[must_use]
    pub fn for_workspace(root: &Path) -> Self {
        let target =
            std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), |t| root.join(PathBuf::from(t)));
        let criterion_dir = std::env::var_os("CRITERION_HOME").map_or_else(|| target.join("criterion"), PathBuf::from);
        Self { criterion_dir, out_dir: target.join("bench"), anchor: default_anchor_path(root) }
    }
}

/// The arguments after `cargo`: `bench -p serialink-benches --bench * -- [QUICK_ARGS] [FILTER]`
/// (`*` is cargo's own glob over the bench targets; no shell is involved).
#[must_use]
pub fn cargo_bench_args(quick: bool, filter: Option<&str>) -> Vec<String> {
    let mut args: Vec<String> = ["bench", "-p", BENCH_PACKAGE, "--bench", "*", "--"].map(String::from).to_vec();
    if quick {
        args.extend(QUICK_ARGS.iter().map(|s| (*s).to_string()));
    }
    if let Some(f) = filter {
        args.push(f.to_string());
    }
    args
}

/// Runs criterion through `$CARGO` in the workspace root, with `CRITERION_HOME` set to
/// `criterion_dir` (criterion otherwise asks `cargo metadata`, and falls back to a `target/`
/// under the bench package when that fails).
///
/// # Errors
/// [`XtaskError::Command`] if cargo cannot be started or exits non-zero.
pub fn run_criterion(root: &Path, criterion_dir: &Path, quick: bool, filter: Option<&str>) -> Result<(), XtaskError> {
    let cargo = crate::cargo();
    let args = cargo_bench_args(quick, filter);
    let command = format!("{cargo} {}", args.join(" "));
    eprintln!("running {command}");
    let status = Command::new(&cargo)
        .args(&args)
        .current_dir(root)
        .env("CRITERION_HOME", criterion_dir)
        .status()
        .map_err(|e| XtaskError::Command { command: command.clone(), message: format!("could not start: {e}") })?;
    if status.success() { Ok(()) } else { Err(XtaskError::Command { command, message: format!("failed ({status})") }) }
}

/// Collects the results (written at or after `since`, if given; matching `filter` as a
/// substring of `group/robot`, if given) and writes the reports.
///
/// # Errors
/// [`XtaskError::NoBenchResults`] when nothing is found; as [`collect`] and [`write`](fn@write); an
/// anchor file that exists but does not parse.
pub fn report_from(
    paths: &BenchPaths,
    since: Option<SystemTime>,
    filter: Option<&str>,
    quick: bool,
) -> Result<(Vec<BenchRow>, Written), XtaskError> {
    let rows = collect(&paths.criterion_dir, since, filter)?;
    if rows.is_empty() {
        return Err(XtaskError::NoBenchResults {
            dir: paths.criterion_dir.clone(),
            filter: filter.unwrap_or_default().to_string(),
        });
    }
    let anchor = paths.anchor.as_deref().map(|p| Anchor::load(p, ANCHOR_BUILD)).transpose()?;
    let written = write(&paths.out_dir, &rows, anchor.as_ref(), quick)?;
    Ok((rows, written))
}

/// `cargo xtask bench`.
///
/// # Errors
/// As [`run_criterion`] and [`report_from`].
pub fn run_cli(args: &BenchArgs) -> Result<bool, XtaskError> {
    let root = crate::workspace_root();
    let mut paths = BenchPaths::for_workspace(&root);
    if let Some(anchors) = &args.anchors {
        if !anchors.is_file() {
            return Err(XtaskError::Io { path: anchors.clone(), message: "no such file (--anchors)".into() });
        }
        paths.anchor = Some(anchors.clone());
    }
    let filter = args.filter.as_deref();
    let since = if args.report_only {
        None
    } else {
        // file times have a coarse resolution on some file systems: allow one second
        let start = SystemTime::now() - std::time::Duration::from_secs(1);
        run_criterion(&root, &paths.criterion_dir, args.quick, filter)?;
        Some(start)
    };
    // criterion applies its filter as a regex; results already on disk are matched as a substring
    let report_filter = if args.report_only { filter } else { None };
    let (rows, written) = report_from(&paths, since, report_filter, args.quick)?;
    println!("{} benchmarks", rows.len());
    println!("wrote {}", written.json.display());
    println!("wrote {}", written.markdown.display());
    for p in &written.plots {
        println!("wrote {}", p.display());
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_arguments() {
        assert_eq!(cargo_bench_args(false, None), ["bench", "-p", "serialink-benches", "--bench", "*", "--"]);
        let quick = cargo_bench_args(true, Some("mass_"));
        assert!(quick.contains(&"--measurement-time".to_string()));
        assert_eq!(quick.last().unwrap(), "mass_");
    }
}
