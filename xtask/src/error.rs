//! The error type of the xtask commands.

use std::path::PathBuf;

use thiserror::Error;

/// Why an xtask command could not run to its end (failing checks are not errors: they are
/// rows of the report with status FAIL).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum XtaskError {
    /// The command line could not be understood.
    #[error("{message}\n\n{usage}")]
    Usage {
        /// What was wrong.
        message: String,
        /// The usage text of the command.
        usage: &'static str,
    },
    /// A file or directory could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A file that should hold JSON did not parse.
    #[error("{}: {message}", path.display())]
    Json {
        /// The path.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A child process (cargo) could not be started or failed.
    #[error("`{command}` {message}")]
    Command {
        /// The command line.
        command: String,
        /// How it failed.
        message: String,
    },
    /// `cargo xtask bench` found no criterion results to report.
    #[error("no criterion results under {}{}", dir.display(), if filter.is_empty() { String::new() } else { format!(" matching `{filter}`") })]
    NoBenchResults {
        /// The criterion directory searched.
        dir: PathBuf,
        /// The filter given, if any.
        filter: String,
    },
    /// The source of `cpu_calib` is not where it was looked for.
    #[error("{}: no such file (cpu_calib source; set --cpu-calib FILE or ${env})", path.display())]
    CalibSourceMissing {
        /// Where it was looked for.
        path: PathBuf,
        /// The environment variable that overrides the default place.
        env: &'static str,
    },
    /// `cpu_calib` ran but its output is not the JSON lines it prints.
    #[error("`{command}` printed {message}")]
    CalibOutput {
        /// The calibration binary.
        command: String,
        /// What was wrong with the output.
        message: String,
    },
    /// `benches/RESULTS.md` lacks a marker of its generated block.
    #[error("{}: no line `{marker}` (the generated block's marker)", path.display())]
    ResultsMarkerMissing {
        /// The results file.
        path: PathBuf,
        /// The missing marker line.
        marker: &'static str,
    },
    /// `benches/RESULTS.md` has a marker of its generated block more than once.
    #[error("{}: `{marker}` on lines {lines:?}: the generated block's markers must appear once each", path.display())]
    ResultsMarkerDuplicated {
        /// The results file.
        path: PathBuf,
        /// The repeated marker line.
        marker: &'static str,
        /// The lines it is on (1-based).
        lines: Vec<usize>,
    },
    /// `benches/RESULTS.md` has the end marker of its generated block before the begin marker.
    #[error("{}: the end marker (line {end}) comes before the begin marker (line {begin})", path.display())]
    ResultsMarkersOutOfOrder {
        /// The results file.
        path: PathBuf,
        /// Line of the begin marker (1-based).
        begin: usize,
        /// Line of the end marker (1-based).
        end: usize,
    },
}

impl XtaskError {
    pub(crate) fn io(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        Self::Io { path: path.into(), message: e.to_string() }
    }
}
