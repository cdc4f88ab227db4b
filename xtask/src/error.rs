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
}

impl XtaskError {
    pub(crate) fn io(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        Self::Io { path: path.into(), message: e.to_string() }
    }
}
