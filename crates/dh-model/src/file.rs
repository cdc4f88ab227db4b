//! Robot files: TOML and JSON with one schema ([`RobotSpec`]).

use std::path::Path;

use linalg::{affine_to_rows, mat3_to_rows};

use crate::spec::{CoulombSpec, InertiaSpec, JointSpec, RobotSpec};
use crate::{ModelError, Robot};

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(before.len(), |p| before.len() - p - 1) + 1;
    (line, col)
}

/// Parses TOML text into a spec (no validation beyond the schema).
///
/// # Errors
/// [`ModelError::Parse`] with the line, column and field path.
pub fn parse_toml(text: &str) -> Result<RobotSpec, ModelError> {
    let parse_err = |e: &toml::de::Error, path: String| {
        let (line, column) = e.span().map_or((0, 0), |s| line_col(text, s.start));
        let mut message = e.message().trim().to_string();
        // toml says only "duplicate key": name it
        if let Some(key) = e.span().and_then(|s| text.get(s)).filter(|k| message == "duplicate key" && k.len() < 80) {
            message = format!("duplicate key `{}`", key.trim());
        }
        ModelError::Parse { format: "TOML", path, line, column, message }
    };
    let de = toml::Deserializer::parse(text).map_err(|e| parse_err(&e, String::new()))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        parse_err(e.inner(), path)
    })
}

/// Parses JSON text into a spec (no validation beyond the schema).
///
/// # Errors
/// [`ModelError::Parse`] with the line, column and field path.
pub fn parse_json(text: &str) -> Result<RobotSpec, ModelError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let spec: RobotSpec = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        ModelError::Parse {
            format: "JSON",
            path,
            line: inner.line(),
            // serde_json says column 0 for an error at a newline: call it the line's first column
            column: inner.column().max(1),
            message: strip_position(&inner.to_string()),
        }
    })?;
    de.end().map_err(|e| ModelError::Parse {
        format: "JSON",
        path: String::new(),
        line: e.line(),
        column: e.column().max(1),
        message: strip_position(&e.to_string()),
    })?;
    Ok(spec)
}

/// serde_json appends " at line L column C"; the error carries them as fields already.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(p) => msg[..p].to_string(),
        None => msg.to_string(),
    }
}

/// Reads a `.toml` or `.json` robot file into a spec.
///
/// # Errors
/// [`ModelError::Io`], [`ModelError::UnknownFormat`], [`ModelError::Parse`].
pub fn read_spec(path: &Path) -> Result<RobotSpec, ModelError> {
    let shown = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| ModelError::Io { path: shown.clone(), message: e.to_string() })?;
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("toml") => parse_toml(&text),
        Some("json") => parse_json(&text),
        _ => Err(ModelError::UnknownFormat { path: shown }),
    }
}

pub(crate) fn to_spec(robot: &Robot) -> RobotSpec {
    let rows4 = |t| affine_to_rows(t).iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    let identity = linalg::DAffine3::IDENTITY;
    let joints = robot
        .joints()
        .iter()
        .map(|j| {
            let d = j.drive();
            JointSpec {
                name: Some(j.name().to_string()),
                kind: j.kind(),
                a: j.a(),
                alpha: j.alpha(),
                d: j.d(),
                theta: j.theta(),
                offset: j.offset(),
                qlim: j.qlim().map(|l| l.to_vec()),
                velocity_limit: j.velocity_limit(),
                effort_limit: j.effort_limit(),
                mass: j.link().mass,
                com: j.link().com.to_array().to_vec(),
                inertia: InertiaSpec::Matrix(mat3_to_rows(&j.link().inertia).iter().map(|r| r.to_vec()).collect()),
                motor_inertia: d.motor_inertia,
                motor_mass: d.motor_mass,
                gear_ratio: d.gear_ratio,
                viscous: d.viscous,
                coulomb: CoulombSpec::Pair(d.coulomb.to_vec()),
                link_viscous: d.link_viscous,
                link_coulomb: CoulombSpec::Pair(d.link_coulomb.to_vec()),
            }
        })
        .collect();
    let mut spec = RobotSpec::new(robot.name(), robot.convention(), joints);
    spec.rotor_model = robot.rotor_model();
    spec.gravity = robot.gravity().to_array().to_vec();
    spec.base = (*robot.base() != identity).then(|| rows4(robot.base()));
    spec.tool = (*robot.tool() != identity).then(|| rows4(robot.tool()));
    spec
}

impl RobotSpec {
    /// The spec as TOML text (a robot file).
    ///
    /// # Panics
    /// Never for specs of validated robots (all values finite).
    #[must_use]
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("a robot spec always serialises")
    }

    /// The spec as pretty JSON text (a robot file).
    #[must_use]
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).expect("a robot spec always serialises")
    }
}
