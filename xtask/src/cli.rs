//! The command line, parsed by hand (two subcommands and a handful of flags need no parser
//! crate).

use std::path::PathBuf;

use crate::XtaskError;

/// Usage text of `cargo xtask`.
pub const USAGE: &str = "\
usage: cargo xtask <command> [options]

commands:
  validate [--reference DIR] [--json FILE] [--allow-missing] [--no-checks]
      Compares every quantity of every reference file (*.json in DIR, default
      tests/data/reference/) with the workspace's algorithms, then every quantity of the
      URDF reference data (tests/data/urdf: each URDF and the DH file exported from it),
      then runs the cross-crate checks on the built-in and seeded random robots. Prints
      one table; exits non-zero
      on any FAIL, unreadable file or MISSING row (a reference key the workspace cannot
      compute: never a pass). --allow-missing: MISSING rows are reported but do not fail
      the run. --no-checks: the reference files of DIR only. --json FILE writes the same rows as JSON.
  bench [--quick] [--filter PATTERN] [--report-only] [--anchors FILE] [--cpu-calib FILE]
      Runs the criterion benchmarks of benches/ (`cargo bench -p serialink-benches`), with
      cpu_calib (the machine's effective clock and FMA rates) built and run right before and
      right after, and writes target/bench/report.json, report.md and SVG plots; a full run
      (none of --quick, --filter, --report-only) also replaces the generated block of
      benches/RESULTS.md (date, machine, command, calibration, tables), which the other runs
      leave alone. --quick: short warm-up and measurement times (smoke run, < 3 min once
      built). --filter: criterion's regex on `group/robot`; the report holds what this run
      measured. --report-only: skip the run and report the criterion results already on disk
      (--filter: a substring of the id). --anchors FILE: Pinocchio results (JSON lines of
      anchors/pinocchio) for the comparison column instead of
      benches/anchors/pinocchio_results_cpp.jsonl, e.g. a run made side by side.
      --cpu-calib FILE: the cpu_calib.cpp to build (else $SERIALINK_CPU_CALIB, else
      ../shared/anchors/pinocchio/cpu_calib.cpp beside the repository); built with $CXX or
      g++. Where the default file or the compiler is missing, the report says the calibration
      was not measured and why; a FILE given that does not exist is an error.
  help
      This text.";

/// Options of `cargo xtask validate`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ValidateArgs {
    /// Directory of reference files; `None`: `tests/data/reference/` of the workspace.
    pub reference: Option<PathBuf>,
    /// Where to write the rows as JSON.
    pub json: Option<PathBuf>,
    /// Do not fail the run on MISSING rows (they are still reported).
    pub allow_missing: bool,
    /// Skip the cross-crate checks (reference files only).
    pub no_checks: bool,
}

/// Options of `cargo xtask bench`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BenchArgs {
    /// Short warm-up and measurement times.
    pub quick: bool,
    /// Criterion filter (regex on the benchmark id `group/robot`).
    pub filter: Option<String>,
    /// Do not run criterion; report what is on disk.
    pub report_only: bool,
    /// Pinocchio anchor file to compare with (default: the committed copy).
    pub anchors: Option<PathBuf>,
    /// The `cpu_calib.cpp` to build (default: `$SERIALINK_CPU_CALIB`, else the shared folder's).
    pub cpu_calib: Option<PathBuf>,
}

/// A parsed command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Command {
    /// `validate`.
    Validate(ValidateArgs),
    /// `bench`.
    Bench(BenchArgs),
    /// `help`, `--help`, `-h` or nothing.
    Help,
}

fn usage(message: impl Into<String>) -> XtaskError {
    XtaskError::Usage { message: message.into(), usage: USAGE }
}

fn value<'a>(flag: &str, it: &mut impl Iterator<Item = &'a String>) -> Result<&'a String, XtaskError> {
    it.next().ok_or_else(|| usage(format!("{flag} needs a value")))
}

/// Parses the arguments after `cargo xtask`.
///
/// # Errors
/// [`XtaskError::Usage`] for an unknown command or flag, or a flag without its value.
pub fn parse(args: &[String]) -> Result<Command, XtaskError> {
    let mut it = args.iter();
    let Some(command) = it.next() else { return Ok(Command::Help) };
    match command.as_str() {
        "help" | "--help" | "-h" => Ok(Command::Help),
        "validate" => {
            let mut a = ValidateArgs::default();
            while let Some(flag) = it.next() {
                match flag.as_str() {
                    "--reference" => a.reference = Some(PathBuf::from(value(flag, &mut it)?)),
                    "--json" => a.json = Some(PathBuf::from(value(flag, &mut it)?)),
                    "--allow-missing" => a.allow_missing = true,
                    "--no-checks" => a.no_checks = true,
                    other => return Err(usage(format!("unknown option `{other}` of `validate`"))),
                }
            }
            Ok(Command::Validate(a))
        }
        "bench" => {
            let mut a = BenchArgs::default();
            while let Some(flag) = it.next() {
                match flag.as_str() {
                    "--quick" => a.quick = true,
                    "--filter" => a.filter = Some(value(flag, &mut it)?.clone()),
                    "--report-only" => a.report_only = true,
                    "--anchors" => a.anchors = Some(PathBuf::from(value(flag, &mut it)?)),
                    "--cpu-calib" => a.cpu_calib = Some(PathBuf::from(value(flag, &mut it)?)),
                    other => return Err(usage(format!("unknown option `{other}` of `bench`"))),
                }
            }
            Ok(Command::Bench(a))
        }
        other => Err(usage(format!("unknown command `{other}`"))),
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn parses_validate_options() {
        let c = parse(&args("validate --reference /tmp/r --json out.json --allow-missing")).unwrap();
        assert_eq!(
            c,
            Command::Validate(ValidateArgs {
                reference: Some("/tmp/r".into()),
                json: Some("out.json".into()),
                allow_missing: true,
                no_checks: false,
            })
        );
    }

    #[test]
    fn parses_bench_options() {
        let c = parse(&args("bench --report-only --anchors /tmp/pin.jsonl")).unwrap();
        assert!(matches!(c, Command::Bench(BenchArgs { report_only: true, anchors: Some(_), .. })));
        let c = parse(&args("bench --quick --filter fk/puma")).unwrap();
        assert_eq!(
            c,
            Command::Bench(BenchArgs {
                quick: true,
                filter: Some("fk/puma".into()),
                report_only: false,
                anchors: None,
                cpu_calib: None,
            })
        );
        let c = parse(&args("bench --cpu-calib /s/cpu_calib.cpp")).unwrap();
        assert!(
            matches!(c, Command::Bench(BenchArgs { cpu_calib: Some(p), .. }) if p == Path::new("/s/cpu_calib.cpp"))
        );
        assert!(parse(&args("bench --cpu-calib")).unwrap_err().to_string().contains("needs a value"));
        assert_eq!(parse(&[]).unwrap(), Command::Help);
    }

    #[test]
    fn rejects_unknown_flags_and_missing_values() {
        assert!(parse(&args("validate --frobnicate")).unwrap_err().to_string().contains("--frobnicate"));
        assert!(parse(&args("validate --json")).unwrap_err().to_string().contains("needs a value"));
        assert!(parse(&args("deploy")).unwrap_err().to_string().contains("unknown command"));
    }
}
