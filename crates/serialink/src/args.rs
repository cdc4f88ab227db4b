//! Turning command-line text into robots and vectors, with errors that name the flag.

use std::path::Path;

use dh_model::{ModelError, Robot};

use crate::error::CliError;

/// Loads ROBOT: a built-in name or a path to a `.toml`/`.json` robot file (reference-data
/// files included). File errors carry the path; an unknown name lists the built-in ones.
pub fn load_robot(name_or_path: &str) -> Result<Robot, CliError> {
    Robot::load(name_or_path).map_err(|e| match e {
        ModelError::UnknownRobot { .. } => CliError::Robot(e),
        ModelError::Io { .. } | ModelError::UnknownFormat { .. } => CliError::Robot(e),
        other if looks_like_file(name_or_path) => CliError::RobotFile { path: name_or_path.to_string(), source: other },
        other => CliError::Robot(other),
    })
}

fn looks_like_file(s: &str) -> bool {
    s.ends_with(".toml") || s.ends_with(".json") || Path::new(s).exists()
}

/// One number: a decimal literal, or a product/quotient of literals and `pi`
/// (`pi/2`, `-3*pi/4`, `2pi` is not accepted). `None` if it does not parse.
fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return None;
    }
    let (sign, body) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest.trim_start()),
        None => (1.0, t.strip_prefix('+').unwrap_or(t).trim_start()),
    };
    if !body.contains("pi") {
        // plain literal (also `nan`, `inf`, which the finiteness check reports)
        return t.parse::<f64>().ok();
    }
    let mut value = 1.0;
    let mut divide = false;
    let mut rest = body;
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let factor = match rest[..end].trim() {
            "pi" | "PI" | "π" => std::f64::consts::PI,
            s => s.parse::<f64>().ok().filter(|v| v.is_finite())?,
        };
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
            value: value.to_string(),
            reason: "must be a positive finite number".into(),
        })
    }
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
