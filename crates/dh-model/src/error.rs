use thiserror::Error;

/// Which part of a robot a validation error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// The robot as a whole (top-level keys such as `gravity`, `base`, `tool`).
    Robot,
    /// Joint/link with this 0-based index (printed 1-based, as in DH tables).
    Joint(usize),
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Location::Robot => write!(f, "robot"),
            Location::Joint(i) => write!(f, "joint {}", i + 1),
        }
    }
}

/// A number in error messages: the shortest text that reads back as the same `f64` (Rust's
/// `{:?}`, without a trailing `.0`), so `-1e-300` prints as `-1e-300`, not as 300 zeros.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Shortest(pub(crate) f64);

impl std::fmt::Display for Shortest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let text = format!("{:?}", self.0);
        f.write_str(text.strip_suffix(".0").unwrap_or(&text))
    }
}

/// A computed number in a warning: six decimals (`0.350000`) where that is short and says
/// enough, else six significant digits in exponent form (`1.000000e200`, `2.500000e-9`).
struct SixDigits(f64);

impl std::fmt::Display for SixDigits {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || (1e-3..1e6).contains(&v.abs()) { write!(f, "{v:.6}") } else { write!(f, "{v:.6e}") }
    }
}

/// Everything that can be wrong with a robot model: reading, parsing and validating it.
///
/// Bad input to an algorithm (a joint vector of the wrong length or with NaN/∞) is not a model
/// error: it is a [`linalg::InputError`], reported by every algorithm crate the same way.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The robot has no joints.
    #[error("robot has no joints")]
    NoJoints,
    /// An array field has the wrong number of entries.
    #[error("{at}: `{field}` has {got} entries, expected {expected}")]
    WrongLength {
        /// Where.
        at: Location,
        /// Field name as written in robot files.
        field: &'static str,
        /// Expected number of entries.
        expected: usize,
        /// Number of entries found.
        got: usize,
    },
    /// A number is NaN or infinite.
    #[error("{at}: `{field}` is not finite ({})", Shortest(*.value))]
    NonFinite {
        /// Where.
        at: Location,
        /// Field name as written in robot files.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A name (the robot's or a joint's) holds a control character (U+0000–U+001F,
    /// U+007F–U+009F: NUL, tab, newline, escape …), which URDF cannot keep (XML has no NUL and
    /// turns tabs and newlines in attributes into spaces) and a terminal would act on.
    #[error("{at}: `{field}` \"{}\" contains the control character U+{code:04X}, which robot files and URDF cannot keep", name.escape_debug())]
    ControlCharacter {
        /// Where.
        at: Location,
        /// `name`.
        field: &'static str,
        /// The name as given.
        name: String,
        /// The first control character's code point.
        code: u32,
    },
    /// A link mass is negative.
    #[error("{at}: `mass` is negative ({} kg)", Shortest(*.mass))]
    NegativeMass {
        /// Where.
        at: Location,
        /// The mass.
        mass: f64,
    },
    /// An inertia matrix is not symmetric.
    #[error("{at}: `inertia` is not symmetric (entry ({row},{col}) = {} but ({col},{row}) = {})", Shortest(*.upper), Shortest(*.lower))]
    InertiaNotSymmetric {
        /// Where.
        at: Location,
        /// Row of the upper entry (0-based).
        row: usize,
        /// Column of the upper entry (0-based).
        col: usize,
        /// Value above the diagonal.
        upper: f64,
        /// Mirrored value below the diagonal.
        lower: f64,
    },
    /// An inertia matrix has a negative eigenvalue (a negative principal moment) beyond
    /// rounding: below −1e-10 × its largest principal moment (smaller ones are accepted).
    #[error("{at}: `inertia` has a negative principal moment ({eigenvalue:.6e} kg·m²), below the tolerance -{tol:e} × the largest moment", tol = crate::validate::PRINCIPAL_MOMENT_TOLERANCE)]
    InertiaNotPositiveSemidefinite {
        /// Where.
        at: Location,
        /// The most negative eigenvalue.
        eigenvalue: f64,
    },
    /// Joint limits with min > max.
    #[error("{at}: `qlim` min {} is greater than max {}", Shortest(*.min), Shortest(*.max))]
    InvalidLimits {
        /// Where.
        at: Location,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A drive or friction parameter outside its physical range.
    #[error("{at}: `{field}` = {} is invalid: {reason}", Shortest(*.value))]
    InvalidParameter {
        /// Where.
        at: Location,
        /// Field name as written in robot files.
        field: &'static str,
        /// The value.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// `base` or `tool` is not a rigid transform (orthonormal rotation, last row 0 0 0 1).
    #[error("robot: `{field}` is not a rigid transform ({reason})")]
    NotRigidTransform {
        /// `base` or `tool`.
        field: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
    /// A robot file could not be parsed: syntax error, unknown field, wrong type.
    #[error("{format} error at line {line}, column {column}{}: {message}", if path.is_empty() || path == "." { String::new() } else { format!(" (in `{path}`)") })]
    Parse {
        /// `TOML` or `JSON`; for a file read as TOML by its content (no `.urdf`, `.toml` or
        /// `.json` extension) `TOML (no .urdf, .toml or .json extension: read as TOML)`.
        format: &'static str,
        /// Path of the field being read, e.g. `joints[2].masss` (`.` at the top level).
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A robot file could not be read.
    #[error("cannot read robot file {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// A robot file of an unknown format. [`read_spec`](crate::read_spec) no longer returns it
    /// (a file without a `.urdf`, `.toml` or `.json` extension is read by its content); it is
    /// kept for callers that match on it.
    #[error("robot file {path}: unknown extension (expected .urdf, .toml or .json)")]
    UnknownFormat {
        /// The path.
        path: String,
    },
    /// A robot file read as a URDF (by its `.urdf` extension or its content) does not load.
    #[error("read as URDF: {0}")]
    Urdf(Box<crate::UrdfError>),
    /// A robot file path names something other than a regular file once symlinks are
    /// followed (a directory, a FIFO, a device such as `/dev/zero`, a socket): refused before
    /// it is opened, since reading it may block or never end.
    #[error("robot file {path}: not a regular file ({kind})")]
    NotRegularFile {
        /// The path.
        path: String,
        /// What it is instead, e.g. `directory`, `FIFO`, `character device`.
        kind: &'static str,
    },
    /// A robot file is larger than the limit on what is read (64 MiB).
    #[error("robot file {path}: larger than {} MiB, the limit for robot files", limit >> 20)]
    FileTooLarge {
        /// The path.
        path: String,
        /// The limit in bytes.
        limit: u64,
    },
    /// No built-in robot has this name.
    #[error("unknown robot `{name}` (built-in robots: {known})")]
    UnknownRobot {
        /// The name asked for.
        name: String,
        /// The names that exist.
        known: String,
    },
    /// A built-in family asked for by name (`planar<N>`) with more joints than it allows.
    #[error("built-in robot `{name}`: a planar arm by name has at most {max} joints (build longer chains in code)")]
    TooManyJoints {
        /// The name asked for.
        name: String,
        /// The largest number of joints accepted.
        max: usize,
    },
}

/// Something legal but suspicious about a model; collected at load time and readable through
/// [`Robot::warnings`](crate::Robot::warnings).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ModelWarning {
    /// The principal moments of a link inertia break the triangle inequality
    /// (I₁ ≤ I₂ + I₃ for every permutation): no rigid body has this inertia. The Puma 560 and
    /// Stanford data of the literature do, and every algorithm stays well defined.
    TriangleInequality {
        /// 0-based joint index.
        joint: usize,
        /// Principal moments (ascending).
        principal_moments: [f64; 3],
    },
}

impl std::fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelWarning::TriangleInequality { joint, principal_moments: p } => write!(
                f,
                "joint {}: inertia is not physically realizable: principal moments [{}, {}, {}] violate the triangle inequality",
                joint + 1,
                SixDigits(p[0]),
                SixDigits(p[1]),
                SixDigits(p[2])
            ),
        }
    }
}
