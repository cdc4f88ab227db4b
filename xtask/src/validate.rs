//! `cargo xtask validate`: reference data and cross-crate checks, one table.
//!
//! Rows are PASS, FAIL or MISSING. The run fails (non-zero exit) on any FAIL, which includes a
//! reference file that cannot be read or parsed (its row says why) and an empty reference
//! directory, and on any MISSING: a reference key the workspace has no computation for (a
//! quantity outside the reference format) would otherwise go unchecked, so it is never a pass.
//! `--allow-missing` reports MISSING rows without failing the run (for a reference file that
//! is ahead of the workspace). Every quantity of the format and every check is computed, so
//! the repository's data gives no MISSING row.

mod checks;
mod derivatives;
mod energy;
mod reference;
mod row;
mod urdf;

use std::path::{Path, PathBuf};

pub use checks::{
    CheckRobot, EXACT_TOLERANCE, FD_TOLERANCE, IK_TOLERANCE, JACOBIAN_FD_TOLERANCE, PLANAR3_ROBOTS, RK4_DURATION,
    RK4_ENERGY_TOLERANCE, STATES_PER_CHECK, State, check_robots, crba_vs_rnea_columns, fd_methods_agree,
    ik_fk_round_trip, jacobian_vs_finite_differences, kinetic_energy_vs_bodies, lagrangian_3link_vs_rnea,
    random_planar3, rk4_energy_conservation, rnea_fd_round_trip, run_checks, states,
};
pub use derivatives::{derivative_keys, validate_derivatives};
pub use energy::{kinetic_energy_by_bodies, potential_energy};
pub use reference::{REFERENCE_TOLERANCE, compare_file, quantity_keys, validate_file};
pub use row::{ErrorStats, Row, Status, table};
pub use test_kit::reference::KNOWN_QUANTITIES;
pub use urdf::{validate_urdf, validate_urdf_dir};

use crate::XtaskError;
use crate::cli::ValidateArgs;

/// What to validate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ValidateOptions {
    /// Directory whose `*.json` files are reference files.
    pub reference_dir: PathBuf,
    /// Run the URDF reference data (`tests/data/urdf`) and the cross-crate checks as well.
    pub checks: bool,
}

impl Default for ValidateOptions {
    /// The repository's copy of the reference data, with the checks.
    fn default() -> Self {
        Self { reference_dir: crate::workspace_root().join("tests/data/reference"), checks: true }
    }
}

/// Row counts by status.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// PASS rows.
    pub pass: usize,
    /// FAIL rows.
    pub fail: usize,
    /// MISSING rows.
    pub missing: usize,
}

/// The rows of one validation run.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Reference rows (file by file, sorted by name), then URDF reference rows, then check rows.
    pub rows: Vec<Row>,
}

impl Report {
    /// Rows by status.
    #[must_use]
    pub fn counts(&self) -> Counts {
        let mut c = Counts::default();
        for r in &self.rows {
            match r.status {
                Status::Pass => c.pass += 1,
                Status::Fail => c.fail += 1,
                Status::Missing => c.missing += 1,
            }
        }
        c
    }

    /// Whether the run passes: no FAIL, and no MISSING unless `allow_missing`.
    #[must_use]
    pub fn passed(&self, allow_missing: bool) -> bool {
        let c = self.counts();
        c.fail == 0 && (allow_missing || c.missing == 0)
    }

    /// The failing rows.
    pub fn failures(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| r.status == Status::Fail)
    }

    /// The rows as pretty JSON: `{"rows": [...], "pass": …, "fail": …, "missing": …}`.
    #[must_use]
    pub fn to_json(&self) -> String {
        let c = self.counts();
        let v = serde_json::json!({ "rows": self.rows, "pass": c.pass, "fail": c.fail, "missing": c.missing });
        serde_json::to_string_pretty(&v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

/// The `*.json` files of a directory, sorted.
///
/// # Errors
/// [`XtaskError::Io`] if the directory cannot be listed.
pub fn reference_files(dir: &Path) -> Result<Vec<PathBuf>, XtaskError> {
    test_kit::reference::json_files(dir).map_err(|e| XtaskError::io(dir, &e))
}

/// Runs the validation.
///
/// # Errors
/// [`XtaskError::Io`] if the reference directory cannot be listed. Files that cannot be read
/// are FAIL rows, not errors.
pub fn validate(opts: &ValidateOptions) -> Result<Report, XtaskError> {
    let files = reference_files(&opts.reference_dir)?;
    let mut rows = Vec::new();
    if files.is_empty() {
        rows.push(Row::failed(
            &opts.reference_dir.display().to_string(),
            "file",
            "no *.json reference file in the directory",
        ));
    }
    for path in &files {
        rows.extend(validate_file(path));
    }
    rows.extend(validate_derivatives(&opts.reference_dir.join("derivatives")));
    if opts.checks {
        rows.extend(validate_urdf());
        rows.extend(run_checks());
    }
    Ok(Report { rows })
}

/// `cargo xtask validate`: prints the table and the summary, writes `--json`; `Ok(false)` when
/// the run fails.
///
/// # Errors
/// As [`validate`], and [`XtaskError::Io`] if the JSON file cannot be written.
pub fn run_cli(args: &ValidateArgs) -> Result<bool, XtaskError> {
    let mut opts = ValidateOptions::default();
    if let Some(dir) = &args.reference {
        opts.reference_dir.clone_from(dir);
    }
    opts.checks = !args.no_checks;
    let started = std::time::Instant::now();
    let report = validate(&opts)?;
    print!("{}", table(&report.rows));
    if let Some(path) = &args.json {
        std::fs::write(path, report.to_json()).map_err(|e| XtaskError::io(path, &e))?;
    }
    let c = report.counts();
    let passed = report.passed(args.allow_missing);
    println!(
        "\nvalidate: {} rows, {} PASS, {} FAIL, {} MISSING ({:.1} s) — {}",
        report.rows.len(),
        c.pass,
        c.fail,
        c.missing,
        started.elapsed().as_secs_f64(),
        if passed { "ok" } else { "FAILED" }
    );
    if c.missing > 0 {
        println!(
            "note: MISSING rows are not passes; they {} the run{}",
            if args.allow_missing { "do not fail" } else { "fail" },
            if args.allow_missing { " (--allow-missing)" } else { " (--allow-missing reports them without failing)" }
        );
    }
    for r in report.failures() {
        eprintln!("FAIL {} {}: {}", r.robot, r.quantity, r.note);
    }
    for r in report.rows.iter().filter(|r| r.status == Status::Missing) {
        eprintln!("MISSING {} {}: {}", r.robot, r.quantity, r.note);
    }
    Ok(passed)
}
