//! `serialink convert IN OUT [--tip LINK] [--root LINK] [--convention standard|modified]
//! [--force]`: a URDF to a DH robot file (TOML or JSON), a DH robot file or built-in to a
//! URDF, the format picked by OUT's extension.
//!
//! The conversion itself is dh-model's (`Robot::from_urdf`, `Robot::to_urdf`, the robot file
//! writer); this module picks the format, keeps OUT off IN and off existing files (unless
//! `--force`), writes atomically, and says on stderr what the load merged and locked and what
//! another library's URDF loader will not read.

use std::fmt::Write as _;
use std::path::Path;

use dh_model::{Joint, Robot, RotorModel, UrdfReport};
use linalg::DVec3;

use crate::args::{load_robot_with, robot_file};
use crate::cli::ConvertArgs;
use crate::error::CliError;
use crate::outfile::{check_outputs, write_atomic};
use crate::output::{diag, emit, escape_control, robot_line};

/// The formats OUT can be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Urdf,
    Toml,
    Json,
}

impl Format {
    /// The format of OUT, by its extension (any case).
    fn of(path: &Path) -> Result<Self, CliError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("urdf") => Ok(Format::Urdf),
            Some("toml") => Ok(Format::Toml),
            Some("json") => Ok(Format::Json),
            _ => Err(CliError::Usage(format!(
                "OUT `{}`: unknown extension; write .urdf (a URDF), .toml or .json (a DH robot file)",
                path.display()
            ))),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Format::Urdf => "URDF",
            Format::Toml => "TOML robot file",
            Format::Json => "JSON robot file",
        }
    }
}

/// Refuses OUT when it is IN, is no path a file can be written to, or exists without `force`.
fn check_out(input: &str, out: &Path, force: bool) -> Result<(), CliError> {
    check_outputs(robot_file(input), &[("OUT", out)]).map_err(|e| match e {
        CliError::OutputIsInput { path, .. } => CliError::Usage(format!(
            "OUT `{path}` is the robot file IN (`{input}`); convert never writes over its input: choose another path"
        )),
        other => other,
    })?;
    if !force && std::fs::symlink_metadata(out).is_ok() {
        return Err(CliError::OutputPath {
            path: out.display().to_string(),
            reason: "exists already; pass --force to replace it".into(),
        });
    }
    Ok(())
}

/// What one joint's `<serialink:drive>` carries, in words (empty: nothing beyond URDF).
fn drive_extension(j: &Joint) -> Vec<&'static str> {
    let d = j.drive();
    let mut v = Vec::new();
    if d.motor_inertia != 0.0 {
        v.push("rotor inertia");
    }
    if d.motor_mass != 0.0 {
        v.push("rotor mass");
    }
    if d.gear_ratio != 1.0 {
        v.push("gear ratio");
    }
    if d.viscous != 0.0 || d.coulomb != [0.0, 0.0] {
        v.push("motor-side friction");
    }
    if d.link_coulomb[1] != -d.link_coulomb[0] {
        v.push("asymmetric Coulomb friction");
    }
    if j.qlim().is_some_and(|[lo, hi]| lo == hi) {
        v.push("a joint locked by equal limits");
    }
    v
}

/// The stderr note of a URDF written: what only serialink's loader reads back.
fn urdf_note(robot: &Robot) -> String {
    let mut parts: Vec<String> = robot
        .joints()
        .iter()
        .filter_map(|j| {
            let what = drive_extension(j);
            (!what.is_empty()).then(|| format!("joint `{}`: {}", escape_control(j.name(), false), what.join(", ")))
        })
        .collect();
    let mut model = Vec::new();
    if robot.gravity() != DVec3::new(0.0, 0.0, -9.81) {
        model.push("gravity");
    }
    if robot.rotor_model() != RotorModel::Reflected {
        model.push("the full rotor model");
    }
    if !model.is_empty() {
        parts.push(format!("<serialink:model>: {}", model.join(", ")));
    }
    if parts.is_empty() {
        return "note: the URDF holds the whole model in plain URDF elements (no rotors, gear ratios or motor-side \
                friction): other URDF loaders read all of it"
            .into();
    }
    format!(
        "note: other URDF loaders read the rigid model and <dynamics> (link-side damping and friction) only; they \
         ignore the <serialink:…> elements, which carry {}. serialink reads them back",
        parts.join("; ")
    )
}

/// The stderr note of a URDF read: the chain and what was merged and locked.
fn import_note(input: &str, robot: &Robot, report: &UrdfReport) -> String {
    let list = |v: &[String]| if v.is_empty() { "none".to_string() } else { v.join(", ") };
    let mut s = String::new();
    let _ = write!(
        s,
        "read `{input}`: chain `{}` → `{}`, {} DH joint{} ({}); merged fixed joints: {}; locked joints (at q = 0): {}",
        report.root,
        report.tip,
        robot.dof(),
        if robot.dof() == 1 { "" } else { "s" },
        report.joints.join(", "),
        list(&report.merged_fixed_joints),
        list(&report.locked_joints),
    );
    for w in &report.warnings {
        let _ = write!(s, "; warning: {w}");
    }
    escape_control(&s, false).into_owned()
}

/// Runs the command.
pub fn run(args: &ConvertArgs) -> Result<(), CliError> {
    let format = Format::of(&args.output)?;
    check_out(&args.input, &args.output, args.force)?;
    let loaded = load_robot_with(&args.input, &args.urdf)?;
    let robot = &loaded.robot;
    let text = match format {
        Format::Urdf => robot.to_urdf(),
        Format::Toml => robot.to_spec().to_toml_string(),
        Format::Json => robot.to_spec().to_json_string() + "\n",
    };
    write_atomic(&args.output, text.as_bytes())?;
    if let Some(report) = &loaded.urdf {
        diag(&import_note(&args.input, robot, report));
    }
    if format == Format::Urdf {
        diag(&urdf_note(robot));
    }
    let shown = args.output.display().to_string();
    emit(&format!("{}\nwrote `{}` ({})\n", robot_line(robot), escape_control(&shown, false), format.name()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::of(Path::new("a/b.URDF")).unwrap(), Format::Urdf);
        assert_eq!(Format::of(Path::new("b.toml")).unwrap(), Format::Toml);
        assert_eq!(Format::of(Path::new("b.Json")).unwrap(), Format::Json);
        let e = Format::of(Path::new("b.xml")).unwrap_err().to_string();
        assert!(e.contains(".urdf") && e.contains(".toml"), "{e}");
    }

    #[test]
    fn the_urdf_note_names_what_other_loaders_miss() {
        let puma = Robot::builtin("puma560").unwrap();
        let note = urdf_note(&puma);
        assert!(note.contains("joint `q1`: rotor inertia") && note.contains("gear ratio"), "{note}");
        assert!(note.contains("motor-side friction"), "{note}");
        let plain = Robot::from_toml_str("name = \"plain\"\n[[joints]]\na = 1.0\nmass = 1.0\n").unwrap();
        assert!(urdf_note(&plain).contains("read all of it"), "{}", urdf_note(&plain));
        // planar3 moves in the x–y plane with gravity along −y: only the extension says so
        let planar = Robot::builtin("planar3").unwrap();
        assert!(urdf_note(&planar).contains("<serialink:model>: gravity"), "{}", urdf_note(&planar));
    }
}
