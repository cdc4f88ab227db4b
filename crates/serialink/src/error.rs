//! The one error type of the command line; each variant says what went wrong and where.

use dh_model::{ModelError, UrdfError};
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
    /// A URDF file that does not load as the chain asked for; `path` is the file, the URDF
    /// error names the element (link, joint, attribute) or lists the links to choose from.
    #[error("URDF file `{path}`: {source}")]
    UrdfFile {
        /// The file as given on the command line.
        path: String,
        /// What is wrong with it.
        source: UrdfError,
    },
    /// A URDF file that cannot be read (the message names the path).
    #[error("{0}")]
    Urdf(UrdfError),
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
    #[error(
        "`--{flag}` has {got} value{}, but robot `{robot}` has {expected} joint{}",
        plural(*got),
        plural(*expected)
    )]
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
    /// Two options that do not go together, or an option that does not apply.
    #[error("{0}")]
    Usage(String),
    /// A robot too large for a command that builds n×n matrices.
    #[error(
        "robot `{robot}` has {joints} joints; `{command}` builds {joints}×{joints} matrices and takes robots of at most \
         {max} joints"
    )]
    TooManyJoints {
        /// The subcommand.
        command: &'static str,
        /// Robot name.
        robot: String,
        /// Its number of joints.
        joints: usize,
        /// The most the command takes.
        max: usize,
    },
    /// Inverse kinematics ended without reaching the target (exit code 1: the best iterate is
    /// printed).
    #[error("inverse kinematics did not reach the target: {0}")]
    Unreachable(String),
    /// A simulation that diverged after it started (exit code 1: the last sample is printed).
    #[error("simulation diverged: {0}")]
    Diverged(String),
    /// A result that is not a finite number: finite inputs so large that the arithmetic
    /// overflows.
    #[error(
        "{quantity} is {value}, not a finite number: the inputs overflow ({inputs} too large for \
         floating-point arithmetic)"
    )]
    Overflow {
        /// The quantity and entry, e.g. `M[2][3]` (1-based).
        quantity: String,
        /// The value (NaN or ±∞).
        value: f64,
        /// Which inputs, in words.
        inputs: &'static str,
    },
    /// The memory for a result could not be had (an allocation that failed): reported, not
    /// an abort.
    #[error("not enough memory for {what}: {bytes} bytes could not be allocated")]
    OutOfMemory {
        /// The result, with its size (`dtau_dq (2000×2000)`).
        what: String,
        /// The bytes asked for.
        bytes: u128,
    },
    /// A computation failed on valid-looking input (the message of the algorithm crate).
    #[error("{what}: {message}")]
    Algorithm {
        /// Which computation.
        what: &'static str,
        /// Its error message.
        message: String,
    },
    /// A simulation that could not start or go on for a reason other than divergence (e.g. a
    /// mass matrix that is singular: a joint that moves no mass).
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
    /// An output path that cannot be written safely (a folder, a symbolic link, a demo
    /// folder that is not empty).
    #[error("output `{path}` {reason}")]
    OutputPath {
        /// The path as given.
        path: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An output path that is the robot file the command reads.
    #[error("`--{flag} {path}` would overwrite the robot file the command reads; choose another output path")]
    OutputIsInput {
        /// The output's flag without its dashes.
        flag: &'static str,
        /// The path as given.
        path: String,
    },
    /// Two outputs on one path.
    #[error("`--{first}` and `--{second}` both write `{path}`; give each output its own path")]
    SameOutput {
        /// The first output's flag.
        first: &'static str,
        /// The second output's flag.
        second: &'static str,
        /// The path of the second, as given.
        path: String,
    },
}

/// `"s"` unless `n` is 1.
fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

impl CliError {
    /// The process exit code: 1 when the computation ran but did not succeed (IK did not
    /// converge, the simulation diverged; the result is still printed), 2 for bad input and
    /// I/O errors (nothing printed on stdout).
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Unreachable(_) | CliError::Diverged(_) => 1,
            _ => 2,
        }
    }

    /// Wraps an algorithm crate's error.
    pub fn algorithm(what: &'static str, e: impl std::fmt::Display) -> Self {
        CliError::Algorithm { what, message: e.to_string() }
    }
}
