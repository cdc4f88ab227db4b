//! The one error type of the command line; each variant says what went wrong and where.

use dh_model::ModelError;
use thiserror::Error;

/// Everything a `serialink` command can fail with.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CliError {
    /// A robot file that does not parse or validate; `path` is the file, the model error names
    /// the line, column and field (parse errors) or the joint and field (validation errors).
    #[error("robot file `{path}`: {source}")]
    RobotFile {
        /// The file as given on the command line.
        path: String,
        /// What is wrong with it.
        source: ModelError,
    },
    /// An unknown built-in name (the message lists the known ones).
    #[error("{0}")]
    Robot(ModelError),
    /// A vector entry that is not a number.
    #[error("`--{flag}`: entry {index} (`{text}`) is not a number (write e.g. 0.5, -1e-3, pi/2, -3*pi/4)")]
    NotANumber {
        /// The flag without its dashes.
        flag: &'static str,
        /// 1-based entry.
        index: usize,
        /// The text of the entry.
        text: String,
    },
    /// A vector entry that is NaN or infinite.
    #[error("`--{flag}`: entry {index} is {value}; every value must be finite")]
    NonFinite {
        /// The flag without its dashes.
        flag: &'static str,
        /// 1-based entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A joint-space vector whose length is not the robot's number of joints.
    #[error("`--{flag}` has {got} values, but robot `{robot}` has {expected} joints")]
    WrongLength {
        /// The flag without its dashes.
        flag: &'static str,
        /// Number of values given.
        got: usize,
        /// The robot's number of joints.
        expected: usize,
        /// Robot name.
        robot: String,
    },
    /// A task-space vector of the wrong length (`--position`, `--rpy`, `--planar`).
    #[error("`--{flag}` takes {expected} values ({meaning}), got {got}")]
    WrongTaskLength {
        /// The flag without its dashes.
        flag: &'static str,
        /// Number of values required.
        expected: usize,
        /// What they are.
        meaning: &'static str,
        /// Number of values given.
        got: usize,
    },
    /// An argument value outside its range (e.g. a negative duration).
    #[error("`--{flag}` = {value}: {reason}")]
    InvalidValue {
        /// The flag without its dashes.
        flag: &'static str,
        /// The value as given.
        value: String,
        /// What is required of it.
        reason: String,
    },
    /// Inverse kinematics ended without reaching the target.
    #[error("inverse kinematics did not reach the target: {0}")]
    Unreachable(String),
    /// A computation failed on valid-looking input (the message of the algorithm crate).
    #[error("{what}: {message}")]
    Algorithm {
        /// Which computation.
        what: &'static str,
        /// Its error message.
        message: String,
    },
    /// A simulation stopped (diverged, or its model could not be integrated).
    #[error("simulation stopped: {0}")]
    Simulation(String),
    /// A file could not be written.
    #[error("cannot write `{path}`: {message}")]
    Write {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// A figure could not be drawn.
    #[error("cannot draw figure `{path}`: {message}")]
    Plot {
        /// The output path.
        path: String,
        /// The drawing error.
        message: String,
    },
    /// Standard output was closed by the reader (e.g. `| head`): not an error for the user.
    #[error("standard output closed")]
    BrokenPipe,
}

impl CliError {
    /// The process exit code: 2 for everything the user can fix, 1 for a figure that could not
    /// be drawn (an internal failure).
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Plot { .. } => 1,
            _ => 2,
        }
    }

    /// Wraps an algorithm crate's error.
    pub fn algorithm(what: &'static str, e: impl std::fmt::Display) -> Self {
        CliError::Algorithm { what, message: e.to_string() }
    }
}
