//! Turning command-line text into robots and vectors, with errors that name the flag.

use std::path::Path;

pub use dh_model::names_a_file;
use dh_model::{Convention, ModelError, Robot, RobotArg, UrdfError, UrdfOptions, UrdfReport};

use batch::MAX_THREADS;

use crate::cli::{ConventionArg, RobotArgs, UrdfArgs};
use crate::error::CliError;

/// The robot file a ROBOT argument names, if it names one ([`names_a_file`]).
#[must_use]
pub fn robot_file(arg: &str) -> Option<&Path> {
    names_a_file(arg).then(|| Path::new(arg))
}

/// Loads ROBOT: a robot file or a built-in name, by the rule of [`names_a_file`]. File errors
/// carry the path; an unknown name lists the built-in ones.
pub fn load_robot(arg: &str) -> Result<Robot, CliError> {
    let name = match RobotArg::parse(arg) {
        RobotArg::File(path) | RobotArg::Urdf(path) => {
            return Robot::from_file(path).map_err(|e| match e {
                // these name the path themselves
                ModelError::Io { .. } | ModelError::UnknownFormat { .. } => CliError::Robot(e),
                other => CliError::RobotFile { path: arg.to_string(), source: other },
            });
        }
        RobotArg::Builtin(name) => name,
    };
    Robot::builtin(name).map_err(|e| match e {
        ModelError::UnknownRobot { .. } if Path::new(arg).exists() => CliError::Usage(format!(
            "{e}; a file `{arg}` exists here, but a ROBOT without a path separator or a .toml/.json/.urdf \
             extension is a built-in name: write `./{arg}` to read the file"
        )),
        other => CliError::Robot(other),
    })
}

/// Whether a ROBOT argument names a URDF file ([`RobotArg::Urdf`]: a file that dh-model reads
/// as a URDF, by its `.urdf` extension or by its content).
#[must_use]
pub fn is_urdf(arg: &str) -> bool {
    matches!(RobotArg::parse(arg), RobotArg::Urdf(_))
}

/// A robot read from ROBOT, with the report of the URDF load when ROBOT is a URDF file.
#[derive(Debug, Clone)]
pub struct LoadedRobot {
    /// The DH robot.
    pub robot: Robot,
    /// What the URDF load merged and locked (`None`: not a URDF).
    pub urdf: Option<UrdfReport>,
}

impl UrdfArgs {
    /// The flags given, as they are written (`--tip`, …), for the message that they apply to
    /// URDF files only.
    fn given(&self) -> Vec<&'static str> {
        [("--tip", self.tip.is_some()), ("--root", self.root.is_some()), ("--convention", self.convention.is_some())]
            .into_iter()
            .filter_map(|(flag, given)| given.then_some(flag))
            .collect()
    }

    /// The library's options: the links given, the convention (default modified).
    #[must_use]
    pub fn options(&self) -> UrdfOptions {
        UrdfOptions {
            root: self.root.clone(),
            tip: self.tip.clone(),
            convention: match self.convention {
                Some(ConventionArg::Standard) => Convention::Standard,
                Some(ConventionArg::Modified) | None => Convention::Modified,
            },
        }
    }
}

/// Loads ROBOT as [`load_robot`] does, and a `.urdf` file ([`is_urdf`]) as the chain `urdf`
/// asks for. The URDF flags with any other ROBOT are a usage error.
///
/// # Errors
/// Those of [`load_robot`]; [`CliError::Usage`] for URDF flags on a robot that is no URDF;
/// [`CliError::Urdf`]/[`CliError::UrdfFile`] with the library's message for a URDF that
/// does not load.
pub fn load_robot_with(arg: &str, urdf: &UrdfArgs) -> Result<LoadedRobot, CliError> {
    if !is_urdf(arg) {
        let given = urdf.given();
        if !given.is_empty() {
            let what = if names_a_file(arg) { "a DH robot file" } else { "a built-in robot" };
            return Err(CliError::Usage(format!(
                "{} appl{} to URDF files only (a ROBOT ending in .urdf, or a file whose text starts with `<`); \
                 `{arg}` is {what}",
                given.join(", "),
                if given.len() == 1 { "ies" } else { "y" }
            )));
        }
        return Ok(LoadedRobot { robot: load_robot(arg)?, urdf: None });
    }
    let import = dh_model::load_urdf(arg, &urdf.options()).map_err(|e| match e {
        // it names the path itself
        UrdfError::Io { .. } => CliError::Urdf(e),
        other => CliError::UrdfFile { path: arg.to_string(), source: other },
    })?;
    Ok(LoadedRobot { robot: import.robot, urdf: Some(import.report) })
}

impl RobotArgs {
    /// The robot ([`load_robot_with`]).
    ///
    /// # Errors
    /// As [`load_robot_with`].
    pub fn load(&self) -> Result<Robot, CliError> {
        load_robot_with(&self.robot, &self.urdf).map(|l| l.robot)
    }

    /// The robot file read, if ROBOT names one ([`robot_file`]).
    #[must_use]
    pub fn file(&self) -> Option<&Path> {
        robot_file(&self.robot)
    }
}

/// The figure formats, by extension (any case), as the message lists them.
pub const FIGURE_EXTENSIONS: [&str; 2] = ["svg", "png"];

/// Checks a figure output `--flag path` (`--plot`) before anything is computed: its name must
/// end in `.svg` or `.png` (any case), which picks the format; a device or pipe without an
/// extension (`/dev/stdout`) is drawn as SVG. Anything else (`f.jpg`, `f`) is refused rather
/// than written as an SVG under a name that says otherwise.
///
/// # Errors
/// [`CliError::InvalidValue`] naming the accepted extensions.
pub fn check_figure_path(flag: &'static str, path: &Path) -> Result<(), CliError> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some(e) if FIGURE_EXTENSIONS.contains(&e) => Ok(()),
        None if matches!(crate::outfile::resolve(path), Ok(crate::outfile::Target::Special(_))) => Ok(()),
        _ => Err(CliError::InvalidValue {
            flag,
            value: path.display().to_string(),
            reason: "a figure is written as SVG or PNG: the file name must end in .svg or .png".into(),
        }),
    }
}

/// The most joints `dynamics` and `simulate` take: both build n×n matrices (M, the Coriolis
/// matrix, the Cholesky factor), 32 MB each at this size.
pub const MAX_DENSE_JOINTS: usize = 2000;

/// Refuses a robot with more than [`MAX_DENSE_JOINTS`] joints for `command`, before any n×n
/// workspace is built.
pub fn require_dense_size(command: &'static str, robot: &Robot) -> Result<(), CliError> {
    if robot.dof() > MAX_DENSE_JOINTS {
        return Err(CliError::TooManyJoints {
            command,
            robot: robot.name().to_string(),
            joints: robot.dof(),
            max: MAX_DENSE_JOINTS,
        });
    }
    Ok(())
}

/// Whether `s` is the constant π: `pi` in any case, or `π`.
fn is_pi(s: &str) -> bool {
    s.eq_ignore_ascii_case("pi") || s == "π"
}

/// One number: a decimal literal, or a product/quotient of literals and π (`pi`, `PI`, `π`:
/// `pi/2`, `-3*π/4`, `PI`; `2pi` is not accepted). `None` if it does not parse.
fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return None;
    }
    let (sign, body) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest.trim_start()),
        None => (1.0, t.strip_prefix('+').unwrap_or(t).trim_start()),
    };
    if !body.contains(['*', '/']) && !is_pi(body) {
        // plain literal (also `nan`, `inf`, which the finiteness check reports)
        return t.parse::<f64>().ok();
    }
    let mut value = 1.0;
    let mut divide = false;
    let mut rest = body;
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let item = rest[..end].trim();
        let factor =
            if is_pi(item) { std::f64::consts::PI } else { item.parse::<f64>().ok().filter(|v| v.is_finite())? };
        value = if divide { value / factor } else { value * factor };
        if end == rest.len() {
            break;
        }
        divide = rest.as_bytes()[end] == b'/';
        rest = &rest[end + 1..];
    }
    Some(sign * value)
}

/// A comma-separated list of finite numbers given to `--flag`.
pub fn parse_vector(flag: &'static str, text: &str) -> Result<Vec<f64>, CliError> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    text.split(',')
        .enumerate()
        .map(|(i, item)| {
            let value = parse_number(item).ok_or_else(|| CliError::NotANumber {
                flag,
                index: i + 1,
                text: item.trim().to_string(),
            })?;
            if value.is_finite() { Ok(value) } else { Err(CliError::NonFinite { flag, index: i + 1, value }) }
        })
        .collect()
}

/// A joint-space vector of the robot's length given to `--flag`.
pub fn joint_vector(flag: &'static str, text: &str, robot: &Robot) -> Result<Vec<f64>, CliError> {
    let v = parse_vector(flag, text)?;
    if v.len() != robot.dof() {
        return Err(CliError::WrongLength {
            flag,
            got: v.len(),
            expected: robot.dof(),
            robot: robot.name().to_string(),
        });
    }
    Ok(v)
}

/// `--flag` if given, else zeros of the robot's length.
pub fn joint_vector_or_zero(flag: &'static str, text: Option<&str>, robot: &Robot) -> Result<Vec<f64>, CliError> {
    match text {
        Some(t) => joint_vector(flag, t, robot),
        None => Ok(vec![0.0; robot.dof()]),
    }
}

/// A fixed-length task vector given to `--flag` (`meaning` names its entries in the error).
pub fn task_vector<const N: usize>(
    flag: &'static str,
    text: &str,
    meaning: &'static str,
) -> Result<[f64; N], CliError> {
    let v = parse_vector(flag, text)?;
    v.as_slice().try_into().map_err(|_| CliError::WrongTaskLength { flag, expected: N, meaning, got: v.len() })
}

/// A positive finite number given to `--flag`.
pub fn positive(flag: &'static str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CliError::InvalidValue {
            flag,
            value: crate::output::g(value),
            reason: "must be a positive finite number".into(),
        })
    }
}

/// Runs this process's batch kernels on `threads` threads (`None`: rayon's default, one per
/// core or `RAYON_NUM_THREADS`), named `batch-0`, `batch-1` …. Called once, before the first
/// batch call.
///
/// # Errors
/// [`CliError::InvalidValue`] when the threads cannot be started; [`CliError::Usage`] when
/// `RAYON_NUM_THREADS` asks for more than [`MAX_THREADS`] (rayon would start them all, for
/// minutes).
pub fn use_threads(threads: Option<u16>) -> Result<(), CliError> {
    let Some(k) = threads else {
        let asked = std::env::var("RAYON_NUM_THREADS").ok().and_then(|v| v.trim().parse::<u128>().ok());
        return match asked {
            Some(k) if k > MAX_THREADS as u128 => Err(CliError::Usage(format!(
                "RAYON_NUM_THREADS={k} asks for more than {MAX_THREADS} threads; set it to at most {MAX_THREADS}, \
                 or pass --threads"
            ))),
            _ => Ok(()),
        };
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(usize::from(k)).thread_name(|i| format!("batch-{i}"));
    pool.build_global().map_err(|e| CliError::InvalidValue {
        flag: "threads",
        value: k.to_string(),
        reason: format!("cannot start {k} threads ({e})"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn numbers_and_pi_expressions() {
        assert_eq!(parse_vector("q", "1, -2.5,3e-1").unwrap(), vec![1.0, -2.5, 0.3]);
        let v = parse_vector("q", "pi/2,-pi/4,3*pi/4,-2*pi,pi").unwrap();
        let expect = [PI / 2.0, -PI / 4.0, 3.0 * PI / 4.0, -2.0 * PI, PI];
        for (a, b) in v.iter().zip(expect) {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
        assert!(parse_vector("q", "").unwrap().is_empty());
        // π, PI and Pi alone and in expressions, like pi
        for text in ["π", "PI", "Pi", "pi", "1*π", "π/1", "2*PI/2"] {
            assert_eq!(parse_vector("q", text).unwrap(), vec![PI], "{text}");
        }
        assert_eq!(parse_vector("q", "-π/2").unwrap(), vec![-PI / 2.0]);
        assert_eq!(parse_vector("q", "3/4").unwrap(), vec![0.75]);
    }

    #[test]
    fn bad_entries_name_flag_and_index() {
        let e = parse_vector("qd", "1,abc,3").unwrap_err().to_string();
        assert!(e.contains("--qd") && e.contains("entry 2") && e.contains("abc"), "{e}");
        let e = parse_vector("q", "0,NaN").unwrap_err().to_string();
        assert!(e.contains("entry 2 is NaN"), "{e}");
        let e = parse_vector("q", "inf").unwrap_err().to_string();
        assert!(e.contains("inf"), "{e}");
        assert!(matches!(parse_vector("q", "pi/0"), Err(CliError::NonFinite { index: 1, .. })));
        assert!(parse_vector("q", "1,,2").is_err());
        assert!(parse_vector("q", "2pi").is_err());
    }

    #[test]
    fn lengths_are_checked() {
        let robot = Robot::builtin("planar3").unwrap();
        assert_eq!(joint_vector("q", "1,2,3", &robot).unwrap().len(), 3);
        let e = joint_vector("q", "1,2", &robot).unwrap_err().to_string();
        assert!(e.contains("2 values") && e.contains("3 joints"), "{e}");
        let e = task_vector::<3>("planar", "1,2", "x, y, phi").unwrap_err().to_string();
        assert!(e.contains("takes 3 values"), "{e}");
    }
}
