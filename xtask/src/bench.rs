//! `cargo xtask bench`: runs the criterion benchmarks of `benches/` and writes the reports.
//!
//! 1. `cpu_calib` (`--cpu-calib FILE`, else `$SERIALINK_CPU_CALIB`, else
//!    `<repo>/../shared/anchors/pinocchio/cpu_calib.cpp`) is compiled into `target/bench/` with
//!    `$CXX` or `g++` (`-O2 -march=native -std=c++17`, the build line of its header) and run:
//!    the machine's effective clock and FMA rates right before criterion.
//! 2. `$CARGO bench -p serialink-benches --bench '*' -- [quick times] [FILTER]` (every bench
//!    target, not the library, whose libtest harness would reject criterion's options); then
//!    `cpu_calib` again, right after.
//! 3. Every `<criterion>/<group>/<robot>/new/estimates.json` written by that run (median point
//!    estimate and its confidence bounds) becomes a row of `target/bench/report.json`.
//! 4. `target/bench/report.md`: the run's date (UTC), machine (CPU model, logical CPUs, the
//!    SIMD width `batch` uses), command and both calibrations, then the table with the
//!    Pinocchio anchor (`benches/anchors/pinocchio_results_cpp.jsonl`) and the ratio, the `k`
//!    peer table, and the log-log plots `mass_matrix.svg` and `forward_dynamics.svg` of time
//!    against N; the batch sweeps (`batch_states/…/<robot>/<N>`, `batch_dof/…/planar<n>/<N>`)
//!    in tables of their own and the plots `batch_states.svg` (time per configuration against
//!    the states per call N) and `batch_dof.svg` (against the joint count n).
//! 5. A full run (none of `--quick`, `--filter`, `--report-only`) replaces the generated block
//!    of `benches/RESULTS.md` (between its `BEGIN`/`END` marker lines: the same header, then
//!    the scalar algorithms with the Pinocchio ratio, the `k` peer, the batch kernels per mode
//!    with the two-thread gain, the sweeps, the rest) and keeps every byte outside it. The
//!    other runs leave the file alone and say so: quick figures are smoke figures, a filtered
//!    run measures part of the table, and results on disk have no calibration of their run.
//!
//! Where the default `cpu_calib.cpp` or the compiler is missing, or `cpu_calib` fails, the
//! run goes on and the header says the calibration was not measured and why; a file named by
//! the flag or the variable that does not exist stops the run before criterion.

mod anchors;
mod calib;
mod criterion;
mod report;
mod results;
mod svg;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

pub use anchors::{ANCHOR_BUILD, Anchor, default_anchor_path, pinocchio_algo};
pub use calib::{
    CALIB_CXXFLAGS, CALIB_ENV, Calibration, calib_source, compile, compiler, default_calib_source, measure,
};
pub use criterion::{BenchRow, GROUP_ORDER, builtin_dof, collect, read_benchmark};
pub use report::{
    BATCH_DOF, BATCH_DOF_SVG, BATCH_STATES, BATCH_STATES_SVG, FORWARD_DYNAMICS_SVG, MASS_MATRIX_SVG, PLOTS, Written,
    plots, to_json, to_markdown, write,
};
pub use results::{
    BEGIN_MARKER, CalibReading, END_MARKER, Machine, RESULTS_FILE, ResultsUpdate, RunHeader, command_line, cpu_model,
    generated_block, new_results, render_header, render_tables, replace_generated, results_skip_reason, update_results,
    utc_date,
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
    /// The results file whose generated block a full run replaces (`<root>/benches/RESULTS.md`).
    pub results: PathBuf,
    /// The `cpu_calib.cpp` to build ([`calib_source`]).
    pub calib_source: PathBuf,
}

impl BenchPaths {
    /// The paths of a workspace: target directory `$CARGO_TARGET_DIR` or `<root>/target`;
    /// `cpu_calib.cpp` from `$SERIALINK_CPU_CALIB` or [`default_calib_source`].
    #[must_use]
    pub fn for_workspace(root: &Path) -> Self {
        let target =
            std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), |t| root.join(PathBuf::from(t)));
        let criterion_dir = std::env::var_os("CRITERION_HOME").map_or_else(|| target.join("criterion"), PathBuf::from);
        Self {
            criterion_dir,
            out_dir: target.join("bench"),
            anchor: default_anchor_path(root),
            results: root.join(RESULTS_FILE),
            calib_source: calib_source(root, None, calib_env().as_deref()),
        }
    }
}

/// `$SERIALINK_CPU_CALIB`, if set and not empty.
fn calib_env() -> Option<PathBuf> {
    std::env::var_os(CALIB_ENV).filter(|v| !v.is_empty()).map(PathBuf::from)
}

/// `cargo` and the arguments of [`cargo_bench_args`], as the report names the criterion run.
#[must_use]
pub fn criterion_command(quick: bool, filter: Option<&str>) -> String {
    format!("cargo {}", cargo_bench_args(quick, filter).join(" "))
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

/// What [`report_from`] read and wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The benchmarks, in the report's order.
    pub rows: Vec<BenchRow>,
    /// The Pinocchio anchor compared with, if any.
    pub anchor: Option<Anchor>,
    /// The files under the report directory.
    pub written: Written,
}

/// Collects the results (written at or after `since`, if given; matching `filter` as a
/// substring of `group/robot`, if given) and writes the reports of `target/bench`, with the
/// run's `header` ([`render_header`]) at the top of `report.md` if given.
///
/// # Errors
/// [`XtaskError::NoBenchResults`] when nothing is found; as [`collect`] and [`write`](fn@write); an
/// anchor file that exists but does not parse.
pub fn report_from(
    paths: &BenchPaths,
    since: Option<SystemTime>,
    filter: Option<&str>,
    quick: bool,
    header: Option<&RunHeader>,
) -> Result<Report, XtaskError> {
    let rows = collect(&paths.criterion_dir, since, filter)?;
    if rows.is_empty() {
        return Err(XtaskError::NoBenchResults {
            dir: paths.criterion_dir.clone(),
            filter: filter.unwrap_or_default().to_string(),
        });
    }
    let anchor = paths.anchor.as_deref().map(|p| Anchor::load(p, ANCHOR_BUILD)).transpose()?;
    let header = header.map(|h| render_header(h, anchor.as_ref())).unwrap_or_default();
    let written = write(&paths.out_dir, &rows, anchor.as_ref(), quick, &header)?;
    Ok(Report { rows, anchor, written })
}

/// One `cpu_calib` reading: [`measure`] of the binary `built`, or why there is none.
fn calib_reading(built: &Result<PathBuf, XtaskError>, when: &str) -> CalibReading {
    let reading = match built {
        Ok(binary) => measure(binary).map_or_else(|e| CalibReading::NotMeasured(e.to_string()), CalibReading::Measured),
        Err(e) => CalibReading::NotMeasured(e.to_string()),
    };
    if let CalibReading::NotMeasured(why) = &reading {
        eprintln!("warning: cpu_calib {when} criterion not measured: {why}");
    }
    reading
}

/// `cargo xtask bench` with the arguments `raw` as typed after `cargo xtask` (for the header)
/// and parsed as `args`.
///
/// # Errors
/// [`XtaskError::Io`] for an `--anchors` file that does not exist;
/// [`XtaskError::CalibSourceMissing`] for a `--cpu-calib` / `$SERIALINK_CPU_CALIB` file that
/// does not exist; as [`run_criterion`], [`report_from`] and [`update_results`].
pub fn run_cli(args: &BenchArgs, raw: &[String]) -> Result<bool, XtaskError> {
    let root = crate::workspace_root();
    let mut paths = BenchPaths::for_workspace(&root);
    if let Some(anchors) = &args.anchors {
        if !anchors.is_file() {
            return Err(XtaskError::Io { path: anchors.clone(), message: "no such file (--anchors)".into() });
        }
        paths.anchor = Some(anchors.clone());
    }
    let named = args.cpu_calib.clone().or_else(calib_env);
    if let Some(file) = &named {
        paths.calib_source = calib_source(&root, Some(file), None);
        if !paths.calib_source.is_file() {
            return Err(XtaskError::CalibSourceMissing { path: paths.calib_source.clone(), env: CALIB_ENV });
        }
    }
    let filter = args.filter.as_deref();
    let mut header = RunHeader {
        date: utc_date(SystemTime::now()),
        machine: Machine::detect(),
        command: command_line(raw),
        criterion_command: None,
        before: CalibReading::NotMeasured("a --report-only run: the results on disk come from an earlier run".into()),
        after: CalibReading::NotMeasured("a --report-only run: the results on disk come from an earlier run".into()),
    };
    let since = if args.report_only {
        None
    } else {
        let built = compile(&compiler(std::env::var("CXX").ok().as_deref()), &paths.calib_source, &paths.out_dir);
        header.before = calib_reading(&built, "before");
        // file times have a coarse resolution on some file systems: allow one second
        let start = SystemTime::now() - std::time::Duration::from_secs(1);
        run_criterion(&root, &paths.criterion_dir, args.quick, filter)?;
        header.after = calib_reading(&built, "after");
        header.criterion_command = Some(criterion_command(args.quick, filter));
        Some(start)
    };
    // criterion applies its filter as a regex; results already on disk are matched as a substring
    let report_filter = if args.report_only { filter } else { None };
    let report = report_from(&paths, since, report_filter, args.quick, Some(&header))?;
    println!("{} benchmarks", report.rows.len());
    println!("wrote {}", report.written.json.display());
    println!("wrote {}", report.written.markdown.display());
    for p in &report.written.plots {
        println!("wrote {}", p.display());
    }
    match update_results(&paths.results, args, &header, &report.rows, report.anchor.as_ref())? {
        ResultsUpdate::Written(p) => println!("wrote {} (generated block)", p.display()),
        ResultsUpdate::Skipped(why) => {
            println!("did not update {}: {why} (only a full run replaces its table)", paths.results.display());
        }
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
        assert_eq!(criterion_command(false, None), "cargo bench -p serialink-benches --bench * --");
        assert!(criterion_command(true, Some("fk/puma560")).ends_with("--nresamples 10000 fk/puma560"));
    }

    #[test]
    fn workspace_paths() {
        let p = BenchPaths::for_workspace(Path::new("/repo"));
        assert_eq!(p.results, Path::new("/repo/benches/RESULTS.md"));
        if std::env::var_os(CALIB_ENV).is_none() {
            assert_eq!(p.calib_source, Path::new("/repo/../shared/anchors/pinocchio/cpu_calib.cpp"));
        }
    }

    #[test]
    fn without_cpu_calib_the_reading_says_why() {
        let built = compile("g++", Path::new("/nonexistent/cpu_calib.cpp"), &std::env::temp_dir());
        let CalibReading::NotMeasured(why) = calib_reading(&built, "before") else { panic!("measured") };
        assert!(why.contains("/nonexistent/cpu_calib.cpp: no such file"), "{why}");
    }
}
