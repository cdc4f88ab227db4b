//! One test per validation error of the robot-file loader: each feeds the bad input (as TOML
//! and, where JSON can write it, as JSON) and checks the typed error, its joint and field.

use dh_model::{Convention, JointSpec, Location, ModelError, ModelWarning, Robot, RobotSpec};

/// A valid two-joint robot in TOML; `{J1}` and `{J2}` are extra lines for joint 1 and 2,
/// `{TOP}` extra top-level lines.
const TOML_TEMPLATE: &str = r#"name = "two-link"
gravity = [0.0, -9.81, 0.0]
{TOP}
[[joints]]
a = 1.0
mass = 2.0
{J1}
[[joints]]
type = "prismatic"
qlim = [0.0, 0.5]
{J2}
"#;

/// The same robot in JSON; `{J1}`, `{J2}`, `{TOP}` are extra `"key": value,` entries.
const JSON_TEMPLATE: &str = r#"{
  "name": "two-link",
  {TOP}
  "gravity": [0.0, -9.81, 0.0],
  "joints": [
    { {J1} "a": 1.0, "mass": 2.0 },
    { {J2} "type": "prismatic", "qlim": [0.0, 0.5] }
  ]
}"#;

fn toml_with(top: &str, j1: &str, j2: &str) -> String {
    TOML_TEMPLATE.replace("{TOP}", top).replace("{J1}", j1).replace("{J2}", j2)
}

fn json_with(top: &str, j1: &str, j2: &str) -> String {
    JSON_TEMPLATE.replace("{TOP}", top).replace("{J1}", j1).replace("{J2}", j2)
}

fn toml_err(top: &str, j1: &str, j2: &str) -> ModelError {
    let text = toml_with(top, j1, j2);
    Robot::from_toml_str(&text).expect_err(&format!("should fail:\n{text}"))
}

fn json_err(top: &str, j1: &str, j2: &str) -> ModelError {
    let text = json_with(top, j1, j2);
    Robot::from_json_str(&text).expect_err(&format!("should fail:\n{text}"))
}

/// Extra text for the template: (top level, joint 1, joint 2).
type Patch<'a> = (&'a str, &'a str, &'a str);

/// Both formats give the same error (lines in `toml` form, entries in `json` form).
fn both_err(toml: Patch, json: Patch) -> ModelError {
    let a = toml_err(toml.0, toml.1, toml.2);
    let b = json_err(json.0, json.1, json.2);
    assert_eq!(a, b, "TOML and JSON disagree");
    a
}

#[test]
fn templates_are_valid() {
    let a = Robot::from_toml_str(&toml_with("", "", "")).unwrap();
    let b = Robot::from_json_str(&json_with("", "", "")).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.dof(), 2);
    assert!(a.warnings().is_empty());
}

#[test]
fn no_joints() {
    assert_eq!(Robot::from_toml_str("name = \"x\"\njoints = []\n").unwrap_err(), ModelError::NoJoints);
    assert_eq!(Robot::from_json_str(r#"{"name": "x", "joints": []}"#).unwrap_err(), ModelError::NoJoints);
    assert_eq!(Robot::new(&RobotSpec::new("x", Convention::Standard, vec![])).unwrap_err(), ModelError::NoJoints);
    assert_eq!(Robot::from_dh_matrix(&[], Convention::Modified).unwrap_err(), ModelError::NoJoints);
    // no `joints` key at all: a schema error that names the field
    let e = Robot::from_toml_str("name = \"x\"\n").unwrap_err();
    assert!(matches!(e, ModelError::Parse { format: "TOML", .. }), "{e:?}");
    assert!(e.to_string().contains("joints"), "{e}");
    let e = Robot::from_json_str("{\"name\": \"x\"}").unwrap_err();
    assert!(matches!(e, ModelError::Parse { format: "JSON", line: 1, .. }), "{e:?}");
    assert!(e.to_string().contains("joints"), "{e}");
}

#[test]
fn arrays_of_the_wrong_length() {
    let gravity = "[0.0, -9.81, 0.0]";
    let e = Robot::from_toml_str(&toml_with("", "", "").replace(gravity, "[0.0, 1.0]")).unwrap_err();
    assert_eq!(e, Robot::from_json_str(&json_with("", "", "").replace(gravity, "[0.0, 1.0]")).unwrap_err());
    assert_eq!(e, ModelError::WrongLength { at: Location::Robot, field: "gravity", expected: 3, got: 2 });
    assert_eq!(e.to_string(), "robot: `gravity` has 2 entries, expected 3");
    let cases: [(Patch, Patch, Location, &str, usize, usize); 6] = [
        (("", "com = [0.1, 0.2]", ""), ("", "\"com\": [0.1, 0.2],", ""), Location::Joint(0), "com", 3, 2),
        (("", "", "com = [1, 2, 3, 4]"), ("", "", "\"com\": [1, 2, 3, 4],"), Location::Joint(1), "com", 3, 4),
        (("", "qlim = [1.0]", ""), ("", "\"qlim\": [1.0],", ""), Location::Joint(0), "qlim", 2, 1),
        (("", "inertia = [1.0, 2.0]", ""), ("", "\"inertia\": [1.0, 2.0],", ""), Location::Joint(0), "inertia", 3, 2),
        (
            ("", "", "inertia = [[1, 0, 0], [0, 1, 0]]"),
            ("", "", "\"inertia\": [[1, 0, 0], [0, 1, 0]],"),
            Location::Joint(1),
            "inertia",
            3,
            2,
        ),
        (
            ("", "", "inertia = [[1, 0, 0], [0, 1], [0, 0, 1]]"),
            ("", "", "\"inertia\": [[1, 0, 0], [0, 1], [0, 0, 1]],"),
            Location::Joint(1),
            "inertia",
            3,
            2,
        ),
    ];
    for (toml, json, at, field, expected, got) in cases {
        assert_eq!(both_err(toml, json), ModelError::WrongLength { at, field, expected, got }, "{field}");
    }
    // base and tool: 4×4
    let e = toml_err("base = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]", "", "");
    assert_eq!(e, ModelError::WrongLength { at: Location::Robot, field: "base", expected: 4, got: 3 });
    let e = json_err("\"tool\": [[1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],", "", "");
    assert_eq!(e, ModelError::WrongLength { at: Location::Robot, field: "tool", expected: 4, got: 3 });
    // a Coulomb pair of three entries
    let e = both_err(("", "coulomb = [0.1, -0.1, 0.0]", ""), ("", "\"coulomb\": [0.1, -0.1, 0.0],", ""));
    assert_eq!(e, ModelError::WrongLength { at: Location::Joint(0), field: "coulomb", expected: 2, got: 3 });
    assert_eq!(e.to_string(), "joint 1: `coulomb` has 3 entries, expected 2");
}

#[test]
fn nan_and_infinity_anywhere() {
    // TOML can write nan and inf: every numeric field of a joint and of the robot
    let joint_fields =
        "a alpha offset mass motor_inertia motor_mass gear_ratio viscous coulomb link_viscous link_coulomb";
    for field in joint_fields.split(' ') {
        for (text, bad) in [("nan", f64::NAN), ("inf", f64::INFINITY), ("-inf", f64::NEG_INFINITY)] {
            let e = toml_err("", "", &format!("{field} = {text}"));
            match e {
                ModelError::NonFinite { at: Location::Joint(1), field: f, value } => {
                    assert_eq!(f, field);
                    assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad), "{field}: {value}");
                }
                other => panic!("{field} = {text}: {other:?}"),
            }
        }
    }
    // `d` of a revolute joint (joint 1) and `theta` of a prismatic joint (joint 2)
    assert!(matches!(toml_err("", "d = nan", ""), ModelError::NonFinite { at: Location::Joint(0), field: "d", .. }));
    assert!(matches!(
        toml_err("", "", "theta = inf"),
        ModelError::NonFinite { at: Location::Joint(1), field: "theta", .. }
    ));
    // inside arrays
    let arrays = [
        ("", "com = [0.0, nan, 0.0]", "", Location::Joint(0), "com"),
        ("", "qlim = [-inf, 1.0]", "", Location::Joint(0), "qlim"),
        ("", "inertia = [1.0, inf, 1.0]", "", Location::Joint(0), "inertia"),
        ("", "inertia = [[1, 0, 0], [0, 1, 0], [0, 0, nan]]", "", Location::Joint(0), "inertia"),
        ("", "coulomb = [0.1, -inf]", "", Location::Joint(0), "coulomb"),
        ("", "", "link_coulomb = [nan, 0.0]", Location::Joint(1), "link_coulomb"),
        ("base = [[1, 0, 0, nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", "", "", Location::Robot, "base"),
        ("tool = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, inf]]", "", "", Location::Robot, "tool"),
    ];
    for (top, j1, j2, at, field) in arrays {
        let e = toml_err(top, j1, j2);
        assert!(matches!(e, ModelError::NonFinite { at: a, field: f, .. } if a == at && f == field), "{field}: {e:?}");
    }
    let text = toml_with("", "", "").replace("[0.0, -9.81, 0.0]", "[0.0, -9.81, nan]");
    assert!(matches!(
        Robot::from_toml_str(&text).unwrap_err(),
        ModelError::NonFinite { at: Location::Robot, field: "gravity", .. }
    ));
    // JSON cannot write NaN, and a number beyond f64 is a syntax error with its position
    for bad in ["NaN", "Infinity", "1e400", "-1e999"] {
        let e = json_err("", &format!("\"mass\": {bad},"), "");
        println!("{e}");
        match &e {
            ModelError::Parse { format: "JSON", line: 6, column, .. } => assert!(*column > 0, "{e}"),
            other => panic!("{bad}: {other:?}"),
        }
    }
    // a robot built in code gets the same check
    let spec = RobotSpec::new("code", Convention::Standard, vec![JointSpec::revolute(f64::NAN, 0.0, 0.0)]);
    assert!(matches!(Robot::new(&spec).unwrap_err(), ModelError::NonFinite { at: Location::Joint(0), field: "a", .. }));
    let e = toml_err("", "", "mass = nan");
    assert_eq!(e.to_string(), "joint 2: `mass` is not finite (NaN)");
}

#[test]
fn negative_mass() {
    let e = both_err(("", "", "mass = -0.5"), ("", "", "\"mass\": -0.5,"));
    assert_eq!(e, ModelError::NegativeMass { at: Location::Joint(1), mass: -0.5 });
    assert_eq!(e.to_string(), "joint 2: `mass` is negative (-0.5 kg)");
    // -0.0 is zero, not negative
    assert!(Robot::from_toml_str(&toml_with("", "", "mass = -0.0")).is_ok());
}

#[test]
fn inertia_not_symmetric() {
    let e = both_err(
        ("", "", "inertia = [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"),
        ("", "", "\"inertia\": [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],"),
    );
    assert_eq!(e, ModelError::InertiaNotSymmetric { at: Location::Joint(1), row: 0, col: 1, upper: 0.1, lower: 0.0 });
    let e = toml_err("", "inertia = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.2], [0.0, 0.3, 1.0]]", "");
    assert!(matches!(e, ModelError::InertiaNotSymmetric { at: Location::Joint(0), row: 1, col: 2, .. }), "{e:?}");
    println!("{e}");
    assert!(e.to_string().starts_with("joint 1: `inertia` is not symmetric"));
    // round-off asymmetry (relative 1e-15) is accepted
    let ok = "inertia = [[1.0, 0.1, 0.0], [0.10000000000000002, 1.0, 0.0], [0.0, 0.0, 1.0]]";
    assert!(Robot::from_toml_str(&toml_with("", ok, "")).is_ok());
}

#[test]
fn inertia_with_a_negative_eigenvalue() {
    // diagonal form
    let e = both_err(("", "inertia = [1.0, -0.5, 1.0]", ""), ("", "\"inertia\": [1.0, -0.5, 1.0],", ""));
    match e {
        ModelError::InertiaNotPositiveSemidefinite { at: Location::Joint(0), eigenvalue } => {
            assert!((eigenvalue + 0.5).abs() < 1e-12, "{eigenvalue}")
        }
        other => panic!("{other:?}"),
    }
    // positive diagonal, negative eigenvalue: [[1, 2], [2, 1]] has eigenvalues 3 and −1
    let e = toml_err("", "", "inertia = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]");
    match &e {
        ModelError::InertiaNotPositiveSemidefinite { at: Location::Joint(1), eigenvalue } => {
            assert!((eigenvalue + 1.0).abs() < 1e-12, "{eigenvalue}")
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("(-1.000000e0 kg·m²)"), "{e}");
    // the same at the edge of the f64 range (squares of the entries overflow)
    let e = toml_err("", "", "inertia = [[1e300, 2e300, 0.0], [2e300, 1e300, 0.0], [0.0, 0.0, 1e300]]");
    match e {
        ModelError::InertiaNotPositiveSemidefinite { at: Location::Joint(1), eigenvalue } => {
            assert!((eigenvalue / 1e300 + 1.0).abs() < 1e-12, "{eigenvalue}")
        }
        other => panic!("{other:?}"),
    }
    let r = Robot::from_toml_str(&toml_with("", "", "inertia = [1e300, 1e300, 1e300]")).unwrap();
    assert!(r.warnings().is_empty());
    assert!(e.to_string().contains("joint 2: `inertia` has a negative principal moment"));
}

#[test]
fn qlim_min_greater_than_max() {
    let e = both_err(("", "qlim = [1.0, -1.0]", ""), ("", "\"qlim\": [1.0, -1.0],", ""));
    assert_eq!(e, ModelError::InvalidLimits { at: Location::Joint(0), min: 1.0, max: -1.0 });
    assert_eq!(e.to_string(), "joint 1: `qlim` min 1 is greater than max -1");
    // equal limits (a locked joint) and no limits are fine
    assert!(Robot::from_toml_str(&toml_with("", "qlim = [0.3, 0.3]", "")).is_ok());
    assert!(Robot::from_json_str(&json_with("", "\"qlim\": null,", "")).unwrap().joints()[0].qlim().is_none());
}

#[test]
fn unknown_field_is_an_error_with_line_and_column() {
    // joint 1's `masss` sits on line 7 of the TOML template (after `mass = 2.0`)
    let e = toml_err("", "masss = 1.0", "");
    match &e {
        ModelError::Parse { format: "TOML", line, column, path, message } => {
            assert_eq!((*line, *column), (7, 1), "{e}");
            assert!(path.contains("joints"), "{path}");
            assert!(message.contains("masss"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    println!("{e}");
    // JSON: line 6, column of the key
    let e = json_err("", "\"masss\": 1.0,", "");
    match &e {
        ModelError::Parse { format: "JSON", line: 6, column, path, message } => {
            assert!(*column > 4, "{e}");
            assert!(path.contains("joints[0]"), "{path}");
            assert!(message.contains("masss"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    println!("{e}");
    assert!(e.to_string().starts_with("JSON error at line 6, column"));
    // top level typo
    let e = toml_err("gravty = [0, 0, 1]", "", "");
    assert!(matches!(&e, ModelError::Parse { line: 3, .. }), "{e}");
    assert!(e.to_string().contains("gravty"));
    // unknown joint type and convention are named
    let e = toml_err("", "type = \"helical\"", "");
    assert!(e.to_string().contains("helical"), "{e}");
    let e = toml_err("convention = \"craig\"", "", "");
    assert!(matches!(&e, ModelError::Parse { line: 3, .. }), "{e}");
    // a wrong type names the field path
    let e = json_err("", "", "\"mass\": \"heavy\",");
    assert!(matches!(&e, ModelError::Parse { line: 7, path, .. } if path.contains("joints[1]")), "{e}");
}

#[test]
fn syntax_errors_with_line_and_column() {
    // TOML: a value missing on line 5
    let text = "name = \"x\"\n\n[[joints]]\na = 1.0\nmass = \nd = 0.1\n";
    let e = Robot::from_toml_str(text).unwrap_err();
    match &e {
        ModelError::Parse { format: "TOML", line: 5, column, .. } => assert!(*column >= 7, "{e}"),
        other => panic!("{other:?}"),
    }
    println!("{e}");
    // TOML: duplicate key
    let e = toml_err("", "mass = 3.0", "");
    assert!(matches!(&e, ModelError::Parse { format: "TOML", line: 7, column: 1, .. }), "{e}");
    assert_eq!(e.to_string(), "TOML error at line 7, column 1: duplicate key `mass`");
    // TOML: unterminated array
    let e = Robot::from_toml_str("[[joints]]\ncom = [0.0, 0.0\n").unwrap_err();
    assert!(matches!(&e, ModelError::Parse { format: "TOML", line: 2 | 3, .. }), "{e}");
    // JSON: missing comma between joint objects: the error is where the next one starts
    let text = json_with("", "", "").replace("},\n", "}\n");
    let e = Robot::from_json_str(&text).unwrap_err();
    match &e {
        ModelError::Parse { format: "JSON", line: 7, column, .. } => assert_eq!(*column, 5, "{e}"),
        other => panic!("{other:?}"),
    }
    println!("{e}");
    // JSON: trailing garbage, truncated text, duplicate key
    let e = Robot::from_json_str(&format!("{}\n]", json_with("", "", ""))).unwrap_err();
    assert!(matches!(&e, ModelError::Parse { format: "JSON", line: 10, column: 1, .. }), "{e}");
    let text = json_with("", "", "");
    let e = Robot::from_json_str(&text[..text.len() / 2]).unwrap_err();
    assert!(matches!(&e, ModelError::Parse { format: "JSON", .. }), "{e}");
    let e = json_err("", "\"mass\": 3.0,", "");
    assert!(matches!(&e, ModelError::Parse { format: "JSON", line: 6, .. }), "{e}");
    assert!(e.to_string().contains("duplicate"), "{e}");
}

#[test]
fn triangle_inequality_is_a_warning() {
    let puma = Robot::builtin("puma560").unwrap();
    let joints: Vec<usize> = puma
        .warnings()
        .iter()
        .map(|w| match w {
            ModelWarning::TriangleInequality { joint, .. } => *joint,
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(joints, [0, 2], "Puma 560: links 1 and 3");
    for w in puma.warnings() {
        println!("{w}");
        assert!(w.to_string().contains("triangle inequality"));
    }
    let stanford = Robot::builtin("stanford").unwrap();
    assert_eq!(stanford.warnings().len(), 1);
    // a file with such an inertia loads, with the warning
    let r = Robot::from_toml_str(&toml_with("", "inertia = [1.0, 1.0, 3.0]", "")).unwrap();
    match r.warnings() {
        [ModelWarning::TriangleInequality { joint: 0, principal_moments }] => {
            assert_eq!(*principal_moments, [1.0, 1.0, 3.0])
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        r.warnings()[0].to_string(),
        "joint 1: inertia is not physically realizable: principal moments [1.000000, 1.000000, 3.000000] violate the triangle inequality"
    );
}

#[test]
fn zero_mass_and_singular_inertia_are_legal() {
    // massless link with zero inertia (the default), a thin rod (rank 2), a point-like
    // rank-0 inertia with mass
    for (j1, j2) in [
        ("", "mass = 0.0"),
        ("inertia = [0.0, 1.0, 1.0]", "mass = 3.0\ninertia = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]"),
        ("inertia = [[0.5, 0.5, 0.0], [0.5, 0.5, 0.0], [0.0, 0.0, 1.0]]", ""),
    ] {
        let text = toml_with("", j1, j2).replace("mass = 2.0", "mass = 0.0");
        let r = Robot::from_toml_str(&text).unwrap_or_else(|e| panic!("{j1} / {j2}: {e}"));
        assert!(r.warnings().is_empty(), "{j1} / {j2}: {:?}", r.warnings());
    }
    let r = Robot::from_json_str(&json_with("", "", "\"mass\": 0.0, \"inertia\": [0, 0, 0],")).unwrap();
    assert_eq!(r.joints()[1].link().mass, 0.0);
}

#[test]
fn base_and_tool_must_be_rigid() {
    let not_rigid = [
        ("base", "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]", "last row"),
        ("tool", "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 2]]", "last row"),
        ("base", "[[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", "orthonormal"),
        ("tool", "[[1, 0.1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", "orthonormal"),
        ("base", "[[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", "reflection"),
    ];
    for (field, m, reason) in not_rigid {
        let e = both_err((&format!("{field} = {m}"), "", ""), (&format!("\"{field}\": {m},"), "", ""));
        match &e {
            ModelError::NotRigidTransform { field: f, reason: r } => {
                assert_eq!(*f, field);
                assert!(r.contains(reason), "{r}");
            }
            other => panic!("{field} {m}: {other:?}"),
        }
        println!("{e}");
    }
    // a rotation about z by 90° with a translation is fine
    let r = Robot::from_toml_str(&toml_with(
        "tool = [[0, -1, 0, 0.1], [1, 0, 0, 0], [0, 0, 1, 0.2], [0, 0, 0, 1]]",
        "",
        "",
    ))
    .unwrap();
    assert_eq!(r.tool().translation.z, 0.2);
}

#[test]
fn gear_ratio_and_friction_signs() {
    let invalid = [
        ("gear_ratio = 0.0", "gear_ratio"),
        ("viscous = -0.1", "viscous"),
        ("coulomb = -0.2", "coulomb"),
        ("coulomb = [-0.1, -0.2]", "coulomb"),
        ("coulomb = [0.1, 0.2]", "coulomb"),
        ("link_viscous = -1.0", "link_viscous"),
        ("link_coulomb = [0.3, 0.1]", "link_coulomb"),
        ("link_coulomb = -0.9", "link_coulomb"),
        ("motor_inertia = -1e-4", "motor_inertia"),
        ("motor_mass = -1.0", "motor_mass"),
    ];
    for (line, field) in invalid {
        let (key, value) = line.split_once(" = ").unwrap();
        let e = both_err(("", "", line), ("", "", &format!("\"{key}\": {value},")));
        match &e {
            ModelError::InvalidParameter { at: Location::Joint(1), field: f, .. } => assert_eq!(*f, field),
            other => panic!("{line}: {other:?}"),
        }
        println!("{e}");
    }
    // negative gear ratios (Puma joints 1 and 3), asymmetric Coulomb, both friction forms
    let ok = "gear_ratio = -62.6\ncoulomb = [0.395, -0.435]\nlink_viscous = 0.05\nlink_coulomb = 0.9";
    let r = Robot::from_toml_str(&toml_with("", ok, "")).unwrap();
    let j = &r.joints()[0];
    assert_eq!(j.drive().gear_ratio, -62.6);
    assert_eq!(j.coulomb_link_side(), [62.6 * 0.395 + 0.9, -62.6 * 0.435 - 0.9]);
    // a revolute joint's variable is q: a constant θ belongs in `offset` (and d of a prismatic)
    let e = toml_err("", "theta = 0.5", "");
    assert!(matches!(e, ModelError::InvalidParameter { at: Location::Joint(0), field: "theta", .. }), "{e:?}");
    println!("{e}");
    let e = json_err("", "", "\"d\": 0.5,");
    assert!(matches!(e, ModelError::InvalidParameter { at: Location::Joint(1), field: "d", .. }), "{e:?}");
}

#[test]
fn matlab_matrix_constructor() {
    use std::f64::consts::FRAC_PI_2;
    // [theta d a alpha sigma]: the row's variable (θ of a revolute, d of a prismatic) is ignored
    let rows = [[0.7, 0.3, 0.5, FRAC_PI_2, 0.0], [0.2, 0.9, 0.1, 0.0, 1.0], [0.0, 0.0, 0.4, -FRAC_PI_2, 0.0]];
    let r = Robot::from_dh_matrix(&rows, Convention::Standard).unwrap();
    assert_eq!(r.dof(), 3);
    let j = r.joints();
    assert!(j[0].is_revolute() && !j[1].is_revolute() && j[2].is_revolute());
    assert_eq!((j[0].a(), j[0].alpha(), j[0].d(), j[0].theta()), (0.5, FRAC_PI_2, 0.3, 0.0));
    assert_eq!((j[1].a(), j[1].alpha(), j[1].d(), j[1].theta()), (0.1, 0.0, 0.0, 0.2));
    assert_eq!(r.convention(), Convention::Standard);
    let m = Robot::from_dh_matrix(&rows, Convention::Modified).unwrap();
    assert_eq!(m.convention(), Convention::Modified);
    // bad sigma names the joint
    for sigma in [0.5, 2.0, -1.0, f64::NAN] {
        let mut bad = rows;
        bad[2][4] = sigma;
        match Robot::from_dh_matrix(&bad, Convention::Standard).unwrap_err() {
            ModelError::InvalidParameter { at: Location::Joint(2), field: "sigma", .. } => {}
            other => panic!("sigma {sigma}: {other:?}"),
        }
    }
    let mut bad = rows;
    bad[1][4] = 0.5;
    let e = Robot::from_dh_matrix(&bad, Convention::Standard).unwrap_err();
    assert_eq!(e.to_string(), "joint 2: `sigma` = 0.5 is invalid: must be 0 (revolute) or 1 (prismatic)");
    // NaN in a used entry
    let mut bad = rows;
    bad[0][2] = f64::INFINITY;
    assert!(matches!(
        Robot::from_dh_matrix(&bad, Convention::Standard).unwrap_err(),
        ModelError::NonFinite { at: Location::Joint(0), field: "a", .. }
    ));
    let mut bad = rows;
    bad[1][0] = f64::NAN; // θ of the prismatic joint is used
    assert!(matches!(
        Robot::from_dh_matrix(&bad, Convention::Standard).unwrap_err(),
        ModelError::NonFinite { at: Location::Joint(1), field: "theta", .. }
    ));
}

#[test]
fn joint_vectors_are_checked() {
    let r = Robot::builtin("puma560").unwrap();
    assert_eq!(
        r.check_vector("q", &[0.0; 5]).unwrap_err(),
        linalg::InputError::DimensionMismatch { what: "q", expected: 6, got: 5 }
    );
    let e = r.check_vector("qd", &[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(matches!(e, linalg::InputError::NonFinite { what: "qd", index: 2, .. }));
    assert_eq!(e.to_string(), "`qd[2]` is not finite (NaN)");
    assert!(r.check_vector("q", &[0.0; 6]).is_ok());
    assert!(r.clone().with_gravity(linalg::DVec3::new(0.0, f64::INFINITY, 0.0)).is_err());
}

#[test]
fn file_errors() {
    let e = Robot::from_file("/nonexistent/robot.toml").unwrap_err();
    assert!(matches!(e, ModelError::Io { .. }), "{e:?}");
    let dir = std::env::temp_dir().join(format!("dh-model-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("robot.yaml");
    std::fs::write(&p, "joints: []").unwrap();
    // another extension: read by its content, here as TOML, and the error says so
    let e = Robot::from_file(&p).unwrap_err();
    assert!(matches!(e, ModelError::Parse { line: 1, .. }) && e.to_string().contains(".urdf, .toml or .json"), "{e}");
    let p = dir.join("robot.toml");
    std::fs::write(&p, toml_with("", "", "")).unwrap();
    assert_eq!(Robot::load(p.to_str().unwrap()).unwrap().dof(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}
