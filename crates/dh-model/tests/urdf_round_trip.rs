//! Robot files and URDFs written by dh-model read back as what was written: in the round trip
//! URDF → robot → TOML → robot → URDF → robot → TOML, in both conventions, for every built-in
//! robot, robots with α and offsets of ±π, and every URDF reference file, the TOML reads back
//! as the robot and the robot from its own URDF has the same table to rounding; every number
//! any writer (TOML, JSON, URDF) puts in a file is the shortest text of its `f64`.

use std::f64::consts::{FRAC_PI_2, PI};

use dh_model::{
    BUILTIN_NAMES, Convention, JointSpec, Robot, RobotSpec, UrdfOptions, load_urdf_str, parse_json, parse_toml,
};
use test_kit::urdf::urdf_references;

/// The numbers of a text: maximal runs of `[0-9.eE+-]` that hold a digit and parse as `f64`,
/// each with the text it was read from.
fn numbers(text: &str) -> Vec<(&str, f64)> {
    let is_num = |c: char| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-');
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        // back up over a sign or a leading point
        let head = &rest[..start];
        let begin = head.len() - head.chars().rev().take_while(|&c| c == '-' || c == '.').count();
        let end = start + rest[start..].find(|c: char| !is_num(c)).unwrap_or(rest.len() - start);
        let token = &rest[begin..end];
        // letters next to the run (`link0`, `axis3`): part of a name, not a number
        let glued = rest[..begin].chars().next_back().is_some_and(|c| c.is_alphanumeric() || c == '_')
            || rest[end..].chars().next().is_some_and(|c| c.is_alphanumeric() || c == '_');
        if !glued && let Ok(v) = token.parse::<f64>() {
            out.push((token, v));
        }
        rest = &rest[end..];
    }
    out
}

/// Significant digits of a number's text, zeros at either end left out (`0.00125` → 3,
/// `1.5e-7` → 2, `120.0` → 2).
fn significant_digits(token: &str) -> usize {
    let mantissa = token.split(['e', 'E']).next().unwrap_or(token);
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    // leading zeros place the point, trailing ones are not needed to read the value back
    digits.trim_matches('0').len().max(1)
}

/// Every number of `text` (`what` names it) has at most 17 significant digits and is the
/// shortest text of its `f64`: as many significant digits as Rust's shortest round-trip form.
fn shortest_numbers(what: &str, text: &str) {
    let found = numbers(text);
    assert!(!found.is_empty(), "{what}: no numbers found");
    for (token, v) in found {
        let digits = significant_digits(token);
        assert!(digits <= 17, "{what}: `{token}` has {digits} significant digits");
        let shortest = significant_digits(&format!("{v:e}"));
        assert_eq!(digits, shortest, "{what}: `{token}` is not the shortest form of {v:e}");
    }
}

/// The TOML and URDF `robot` writes; they and its JSON are checked for shortest numbers, and
/// the TOML and JSON to read back as `robot` (== on every number: zeros are written unsigned).
fn written(what: &str, robot: &Robot) -> (String, String) {
    let spec = robot.to_spec();
    let toml = spec.to_toml_string();
    let json = spec.to_json_string();
    let urdf = robot.to_urdf();
    shortest_numbers(&format!("{what} TOML"), &toml);
    shortest_numbers(&format!("{what} JSON"), &json);
    shortest_numbers(&format!("{what} URDF"), &urdf);
    assert_eq!(Robot::new(&parse_toml(&toml).unwrap()).as_ref(), Ok(robot), "{what}: TOML reads back\n{toml}");
    assert_eq!(Robot::new(&parse_json(&json).unwrap()).as_ref(), Ok(robot), "{what}: JSON reads back\n{json}");
    (toml, urdf)
}

/// The angle `x − y` wrapped into (−π, π] (rad): −π and π are the same DH angle.
fn angle_diff(x: f64, y: f64) -> f64 {
    let d = (x - y).rem_euclid(2.0 * PI);
    if d > PI { d - 2.0 * PI } else { d }
}

/// Two robots' tables agree row by row (a, α, d, θ, offset; angles modulo 2π) and in base and
/// tool, to `tol` (m and rad; m per m of the robot's size): no sign flipped, no offset
/// traded for another row's.
fn same_table(what: &str, want: &Robot, got: &Robot, tol: f64) {
    assert_eq!(want.dof(), got.dof(), "{what}");
    let size = want.joints().iter().fold(1.0f64, |m, j| m.max(j.a().abs()).max(j.d().abs()));
    for (k, (w, g)) in want.joints().iter().zip(got.joints()).enumerate() {
        let lengths = [(w.a(), g.a()), (w.d(), g.d())];
        let angles = [(w.alpha(), g.alpha()), (w.theta(), g.theta()), (w.offset(), g.offset())];
        let e = lengths
            .iter()
            .map(|(x, y)| (x - y).abs() / size)
            .chain(angles.iter().map(|(x, y)| angle_diff(*x, *y).abs()));
        let e = e.fold(0.0f64, f64::max);
        assert!(
            e <= tol,
            "{what}: row {} differs by {e:e}: a, α, d, θ, offset {:?} vs {:?}",
            k + 1,
            [w.a(), w.alpha(), w.d(), w.theta(), w.offset()],
            [g.a(), g.alpha(), g.d(), g.theta(), g.offset()]
        );
    }
    for (name, w, g) in [("base", want.base(), got.base()), ("tool", want.tool(), got.tool())] {
        let r = (w.matrix3 - g.matrix3).to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let t = (w.translation - g.translation).abs().max_element() / size;
        assert!(r.max(t) <= tol, "{what}: {name} differs by {:e}", r.max(t));
    }
}

/// URDF → robot → TOML → robot → URDF → robot → TOML: each file's numbers are shortest, the
/// TOML reads back as the robot, and the robot read back from its own URDF has the same table
/// to rounding (1e-12).
fn round_trip(what: &str, urdf: &str, opts: &UrdfOptions) {
    let first = load_urdf_str(urdf, opts).unwrap_or_else(|e| panic!("{what}: {e}")).robot;
    let (toml1, _) = written(what, &first);
    let second = Robot::from_toml_str(&toml1).unwrap();
    assert_eq!(second, first, "{what}");
    let (_, urdf2) = written(what, &second);
    let exported = UrdfOptions::default().with_convention(opts.convention);
    let third = load_urdf_str(&urdf2, &exported).unwrap_or_else(|e| panic!("{what}, written back: {e}")).robot;
    written(what, &third);
    same_table(what, &second, &third, 1e-12);
}

const CONVENTIONS: [Convention; 2] = [Convention::Standard, Convention::Modified];

#[test]
fn urdf_reference_files_round_trip_to_the_same_table() {
    for r in urdf_references() {
        let text = std::fs::read_to_string(&r.urdf).unwrap();
        for c in CONVENTIONS {
            round_trip(&format!("{} {c:?}", r.name), &text, &r.options(c));
        }
    }
}

/// Three joints with α and offsets of ±π, 0, π/2 in every combination: anti-parallel and
/// parallel axes, where a URDF frame on a common normal decides the table.
fn turned_robots() -> Vec<Robot> {
    let angles = [PI, -PI, FRAC_PI_2, 0.0];
    let mut out = Vec::new();
    for convention in CONVENTIONS {
        for &alpha in &angles {
            for &offset in &angles {
                let joints = (0..3)
                    .map(|k| {
                        let mut j = JointSpec::revolute(
                            [0.3, 0.2, 0.1][k],
                            if k == 1 { -alpha } else { alpha },
                            0.1 - 0.05 * k as f64,
                        );
                        j.offset = if k == 1 { -offset } else { offset };
                        j
                    })
                    .collect();
                out.push(Robot::new(&RobotSpec::new("turned", convention, joints)).unwrap());
            }
        }
    }
    out
}

#[test]
fn builtin_and_turned_robots_round_trip_to_the_same_table() {
    let builtins = BUILTIN_NAMES.iter().map(|n| (n.to_string(), Robot::builtin(n).unwrap()));
    let turned = turned_robots().into_iter().enumerate().map(|(k, r)| (format!("turned{k}"), r));
    for (name, robot) in builtins.chain(turned) {
        let (_, urdf) = written(&name, &robot);
        // in its own convention the URDF gives back the robot's own table
        let own = Robot::from_urdf_str(&urdf, &UrdfOptions::default().with_convention(robot.convention())).unwrap();
        same_table(&format!("{name} from its URDF"), &robot, &own, 1e-12);
        for c in CONVENTIONS {
            round_trip(&format!("{name} {c:?}"), &urdf, &UrdfOptions::default().with_convention(c));
        }
    }
}

#[test]
fn tiny_and_huge_numbers_are_written_short() {
    let mut j = JointSpec::revolute(1e-130, 0.1 + 0.2, 1.5e300);
    j.offset = -2.5e-320;
    let robot = Robot::new(&RobotSpec::new("tiny", Convention::Standard, vec![j])).unwrap();
    let (toml, urdf) = written("tiny", &robot);
    assert!(toml.contains("a = 1e-130\n") && toml.contains("alpha = 0.30000000000000004\n"), "{toml}");
    assert!(urdf.contains("1e-130") && urdf.contains("1.5e300"), "{urdf}");
}

#[test]
fn the_number_scanner_finds_numbers_and_counts_digits() {
    let found: Vec<&str> = numbers("a = -1.5e-7\n<origin xyz=\"0.0 12 .5\"/> link0 axis3 [1.0, -0.0]")
        .into_iter()
        .map(|(t, _)| t)
        .collect();
    assert_eq!(found, ["-1.5e-7", "0.0", "12", ".5", "1.0", "-0.0"]);
    assert_eq!(significant_digits("0.00125"), 3);
    assert_eq!(significant_digits("1.5e-7"), 2);
    assert_eq!(significant_digits("120"), 2);
    assert_eq!(significant_digits("120.0"), 2);
    assert_eq!(significant_digits("0.0"), 1);
    assert_eq!(significant_digits("0.30000000000000004"), 17);
}
