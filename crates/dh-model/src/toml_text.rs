//! A robot spec as TOML a person can read and edit: one key per line, vectors inline
//! (`com = [0.0, 0.1, 0.0]`), matrices one row per line, every number in the shortest form
//! that reads back as the same `f64` (`8.96831017167883e-17`, not 32 digits), zeros without
//! a sign.
//!
//! The writer follows the serde schema of [`RobotSpec`]: it serialises the spec with `toml`
//! (so every key serde writes, and only those, is written, in the schema's order) and lays the
//! values out itself. Loading the text gives the same spec (a test checks it on every built-in
//! robot and on a spec with every key set).

use std::fmt::Write;

use toml::Value;

use crate::spec::RobotSpec;

/// The order of keys in a robot file: the schema's (serde writes struct fields in
/// declaration order; `toml::Table` without `preserve_order` sorts them).
const ROBOT_KEYS: &[&str] = &["name", "convention", "rotor_model", "gravity", "base", "tool", "joints"];
const JOINT_KEYS: &[&str] = &[
    "name",
    "type",
    "a",
    "alpha",
    "d",
    "theta",
    "offset",
    "qlim",
    "velocity_limit",
    "effort_limit",
    "mass",
    "com",
    "inertia",
    "motor_inertia",
    "motor_mass",
    "gear_ratio",
    "viscous",
    "coulomb",
    "link_viscous",
    "link_coulomb",
];

/// `v` as TOML: the shortest text that parses back to `v` (Rust's `{:?}`, which keeps a
/// `.0` or an exponent so that TOML reads a float), `0.0` for −0.0, `nan`/`inf` as TOML
/// spells them.
fn float(out: &mut String, v: f64) {
    if v == 0.0 {
        out.push_str("0.0");
    } else if v.is_nan() {
        out.push_str("nan");
    } else if v.is_infinite() {
        out.push_str(if v > 0.0 { "inf" } else { "-inf" });
    } else {
        let _ = write!(out, "{v:?}");
    }
}

/// A value on one line (arrays inline).
fn inline(out: &mut String, v: &Value) {
    match v {
        Value::Float(f) => float(out, *f),
        Value::Array(items) => {
            out.push('[');
            for (k, item) in items.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                inline(out, item);
            }
            out.push(']');
        }
        // strings (escaped as TOML escapes them), integers, booleans
        other => {
            let _ = write!(out, "{other}");
        }
    }
}

/// `key = value`: an array of arrays one row per line, anything else on the line.
fn key_value(out: &mut String, key: &str, v: &Value) {
    let _ = write!(out, "{key} = ");
    match v {
        Value::Array(rows) if !rows.is_empty() && rows.iter().all(Value::is_array) => {
            out.push_str("[\n");
            for row in rows {
                out.push_str("    ");
                inline(out, row);
                out.push_str(",\n");
            }
            out.push(']');
        }
        other => inline(out, other),
    }
    out.push('\n');
}

/// The keys of `table` in the schema's order, then any the schema list lacks (sorted).
fn ordered<'t>(table: &'t toml::Table, order: &[&str]) -> Vec<(&'t String, &'t Value)> {
    let mut keys: Vec<(&String, &Value)> = table.iter().collect();
    keys.sort_by_key(|(k, _)| order.iter().position(|o| o == k).unwrap_or(order.len()));
    keys
}

/// The TOML text of `spec`.
pub(crate) fn to_toml(spec: &RobotSpec) -> Result<String, toml::ser::Error> {
    let Value::Table(robot) = Value::try_from(spec)? else {
        unreachable!("a struct serialises as a table");
    };
    let mut out = String::new();
    let mut joints = None;
    for (key, value) in ordered(&robot, ROBOT_KEYS) {
        if key == "joints" {
            joints = Some(value);
        } else {
            key_value(&mut out, key, value);
        }
    }
    for joint in joints.and_then(Value::as_array).into_iter().flatten() {
        out.push_str("\n[[joints]]\n");
        if let Value::Table(joint) = joint {
            for (key, value) in ordered(joint, JOINT_KEYS) {
                key_value(&mut out, key, value);
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{CoulombSpec, InertiaSpec, JointSpec};
    use crate::{Convention, Robot, RotorModel};

    /// The text of `spec`, checked to read back as what serde writes of it: every key, the
    /// same values.
    fn reads_back(spec: &RobotSpec) -> (String, RobotSpec) {
        let text = to_toml(spec).unwrap();
        let back = crate::parse_toml(&text).unwrap();
        assert_eq!(Value::try_from(&back).unwrap(), Value::try_from(spec).unwrap(), "{text}");
        (text, back)
    }

    #[test]
    fn every_key_is_written_and_reads_back_bit_for_bit() {
        let mut j = JointSpec::prismatic(1e-300, -0.0, 8.96831017167883e-17)
            .with_inertia(2.5, [0.1, -0.2, 0.3], [[1.0, 0.1, 0.0], [0.1, 2.0, 0.0], [0.0, 0.0, 3.0]])
            .with_limits(-1.5, 2.0);
        j.name = Some("a \"quoted\" name\\".into());
        j.velocity_limit = Some(3.0);
        j.effort_limit = Some(1e200);
        j.motor_inertia = 2e-4;
        j.motor_mass = 0.5;
        j.gear_ratio = -62.61;
        j.viscous = 0.00148;
        j.coulomb = CoulombSpec::Pair(vec![0.395, -0.435]);
        j.link_viscous = 0.1;
        j.link_coulomb = CoulombSpec::Symmetric(0.2);
        let mut k = JointSpec::revolute(0.0, 0.0, 0.0);
        k.inertia = InertiaSpec::Diagonal(vec![1.0, 2.0, 3.0]);
        let mut spec = RobotSpec::new("r", Convention::Modified, vec![j, k]);
        spec.rotor_model = RotorModel::Full;
        let t = vec![
            vec![1.0, 0.0, 0.0, 0.1],
            vec![0.0, 1.0, 0.0, 0.0],
            vec![0.0, 0.0, 1.0, 0.0],
            vec![0.0, 0.0, 0.0, 1.0],
        ];
        spec.base = Some(t.clone());
        spec.tool = Some(t);
        let (text, back) = reads_back(&spec);
        assert_eq!(back, spec);
        assert!(
            text.contains("\ninertia = [\n    [1.0, 0.1, 0.0],\n    [0.1, 2.0, 0.0],\n    [0.0, 0.0, 3.0],\n]\n"),
            "{text}"
        );
        assert!(
            text.contains("\ncom = [0.1, -0.2, 0.3]\n") && text.contains("\ninertia = [1.0, 2.0, 3.0]\n"),
            "{text}"
        );
        assert!(text.contains("\na = 1e-300\n") && text.contains("\ntheta = 8.96831017167883e-17\n"), "{text}");
        assert!(text.contains("\nalpha = 0.0\n") && !text.contains("-0.0"), "{text}");
        assert!(text.starts_with("name = \"r\"\nconvention = \"modified\"\nrotor_model = \"full\"\n"), "{text}");
    }

    #[test]
    fn builtin_robots_are_short_and_read_back() {
        for name in crate::BUILTIN_NAMES {
            let robot = Robot::builtin(name).unwrap();
            let (text, _) = reads_back(&robot.to_spec());
            // one line per key and per matrix row: about 25 lines a joint
            assert!(text.lines().count() <= 8 + 30 * robot.dof(), "{name}: {} lines\n{text}", text.lines().count());
            assert_eq!(Robot::from_toml_str(&text).unwrap(), robot, "{name}");
        }
    }
}
