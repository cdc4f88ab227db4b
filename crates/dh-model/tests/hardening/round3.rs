//! Issue 28 (hardening, round 3): deep, slow and huge URDFs refused before any parser recurses
//! or allocates; numbers in messages in their shortest form; control characters in names;
//! robot files without an extension read by their content; TOML a person can edit; the
//! multi-leaf error naming `--tip`.

use dh_model::urdf::{MAX_DEPTH, MAX_ELEMENTS, MAX_FALLBACK_ELEMENTS};
use dh_model::{Location, ModelError, Robot, UrdfError, UrdfOptions, load_urdf_str};

use crate::temp_dir;

/// The issue's document: a two-link robot, then `<x>` nested `n` times.
fn nested(root_attrs: &str, n: usize) -> String {
    format!(
        r#"<robot name="r"{root_attrs}><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>{}{}</robot>"#,
        "<x>".repeat(n),
        "</x>".repeat(n)
    )
}

/// The two-link robot with `extra` inside `<robot>`.
fn two_links(root_attrs: &str, extra: &str) -> String {
    nested(root_attrs, 0).replace("</robot>", &format!("{extra}</robot>"))
}

/// Loads URDF text on a thread with a 1 MiB stack (half the default of test threads): a
/// parser that recurses per nesting level overflows it and aborts the test binary.
fn load(text: String) -> Result<Robot, UrdfError> {
    std::thread::Builder::new()
        .stack_size(1 << 20)
        .spawn(move || Robot::from_urdf_str(&text, &UrdfOptions::default()))
        .unwrap()
        .join()
        .unwrap()
}

fn too_deep(text: String) -> u64 {
    match load(text) {
        Err(UrdfError::TooDeep { limit, offset }) => {
            assert_eq!(limit, MAX_DEPTH);
            offset
        }
        other => panic!("expected TooDeep, got {other:?}"),
    }
}

/// The ways a document reaches urdf-rs or the extension reader: a `version`, a DOCTYPE, the
/// namespace (even in a comment), none of them.
const ROUTES: [&str; 5] =
    ["", r#" version="1.0""#, r#" version="1.2""#, "><!DOCTYPE robot", r#"><!-- urn:serialink:urdf --"#];

/// A DOCTYPE with an internal subset: urdf-rs's to read.
const SUBSET: &str = "><!DOCTYPE robot [<!ENTITY e \"1\">]";

fn with_route(route: &str, text: &str) -> String {
    match route.strip_prefix('>') {
        // a DOCTYPE goes before the root, a comment inside it
        Some(doctype) if doctype.starts_with("<!DOCTYPE") => format!("{doctype}>{text}"),
        Some(comment) => text.replacen("<link", &format!("{comment}><link"), 1),
        None => text.replacen(r#"<robot name="r""#, &format!(r#"<robot name="r"{route}"#), 1),
    }
}

#[test]
fn deeply_nested_urdf_is_refused_not_a_stack_overflow() {
    for route in ROUTES {
        // the issue's 20 000 levels (140 kB): refused at the first level beyond the limit
        let offset = too_deep(with_route(route, &nested("", 20_000)));
        assert!(offset < 1_000, "{route}: refused at byte {offset}, not at once");
        // at the limit every reader copes, urdf-rs included, on a 1 MiB stack
        let ok = with_route(route, &nested("", MAX_DEPTH - 2));
        assert_eq!(load(ok).unwrap().dof(), 1, "{route}");
    }
    assert!(too_deep(with_route(SUBSET, &nested("", 20_000))) < 1_000);
}

#[test]
fn namespace_comment_with_deep_nesting_is_refused_in_one_pass() {
    // 100 000 levels (700 kB) with the namespace in a comment took 27 s through RustyXML; the
    // scan stops at level MAX_DEPTH + 1, a few hundred bytes in
    let text = with_route(ROUTES[4], &nested("", 100_000));
    assert!(too_deep(text) < 1_000);
    // 100 000 unclosed elements
    let unclosed = with_route(ROUTES[4], &two_links("", &"<a>".repeat(100_000)));
    assert!(too_deep(unclosed) < 1_000);
    // what the extension reader does read is still read: siblings, not nesting
    let many = two_links(
        r#" xmlns:serialink="urn:serialink:urdf""#,
        &format!("{}<serialink:model gravity=\"0 0 -1\"/>", "<x><y/></x>".repeat(100_000)),
    );
    let r = load(many).unwrap();
    assert_eq!(r.gravity().to_array(), [0.0, 0.0, -1.0]);
}

#[test]
fn urdf_with_millions_of_elements_is_refused_before_it_is_read() {
    // the issue's 65 MB file had 5.4 million elements; one over the budget is refused by the
    // scan, whatever reader would have read it (the scan keeps no element)
    let unknown = "<x/>".repeat(MAX_ELEMENTS);
    for route in ROUTES {
        let e = load(with_route(route, &two_links("", &unknown))).unwrap_err();
        assert_eq!(e, UrdfError::TooManyElements { limit: MAX_ELEMENTS }, "{route}");
    }
    // urdf-rs, at about 1 kB an element, is given at most MAX_FALLBACK_ELEMENTS
    let many = "<x/>".repeat(MAX_FALLBACK_ELEMENTS);
    let e = load(with_route(ROUTES[2], &two_links("", &many))).unwrap_err();
    assert!(matches!(e, UrdfError::TooLargeForUrdfRs { limit: MAX_FALLBACK_ELEMENTS, .. }), "{e}");
    // the one-pass reader takes them (and keeps none of them)
    assert_eq!(load(with_route(ROUTES[1], &two_links("", &many))).unwrap().dof(), 1);
}

#[test]
fn ten_thousand_joint_chain_stays_within_the_budget() {
    let arm = Robot::builtin("planar10000").unwrap();
    let urdf = arm.to_urdf();
    let back = Robot::from_urdf_str(&urdf, &UrdfOptions::default()).unwrap();
    assert_eq!(back.dof(), 10_000);
}

#[test]
fn tiny_and_huge_values_print_in_shortest_form() {
    let mass = two_links("", "").replace(
        r#"<link name="b"/>"#,
        r#"<link name="b"><inertial><mass value="-1e-300"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#,
    );
    let e = load(mass).unwrap_err();
    assert_eq!(e.to_string(), "link `b`: <mass value> is negative (-1e-300 kg)");
    let gear = two_links(r#" xmlns:serialink="urn:serialink:urdf""#, "")
        .replace("</joint>", r#"<serialink:drive gear_ratio="1e200" motor_inertia="1"/></joint>"#);
    let e = load(gear).unwrap_err().to_string();
    assert!(e.contains("`gear_ratio` = 1e200 is invalid"), "{e}");
    let toml = "[[joints]]\nmass = -1e-300\n";
    assert_eq!(Robot::from_toml_str(toml).unwrap_err().to_string(), "joint 1: `mass` is negative (-1e-300 kg)");
    let toml = "[[joints]]\nqlim = [1e300, -0.1]\n";
    let e = Robot::from_toml_str(toml).unwrap_err().to_string();
    assert_eq!(e, "joint 1: `qlim` min 1e300 is greater than max -0.1");
}

#[test]
fn huge_principal_moments_in_a_warning_print_in_exponent_form() {
    let r = Robot::from_toml_str("[[joints]]\ninertia = [1e200, 1e200, 3e200]\n").unwrap();
    let w = r.warnings()[0].to_string();
    assert!(w.contains("[1.000000e200, 1.000000e200, 3.000000e200]") && w.len() < 150, "{w}");
}

#[test]
fn control_characters_in_names_are_refused_at_load_time() {
    let e = Robot::from_toml_str("[[joints]]\nname = \"a\\u0000b\"\n").unwrap_err();
    assert_eq!(e, ModelError::ControlCharacter { at: Location::Joint(0), field: "name", name: "a\0b".into(), code: 0 });
    assert!(e.to_string().contains(r#""a\0b""#) && e.to_string().contains("U+0000"), "{e}");
    let e = Robot::from_toml_str("name = \"r\\tx\"\n[[joints]]\n").unwrap_err();
    assert!(matches!(e, ModelError::ControlCharacter { at: Location::Robot, code: 9, .. }), "{e}");
    let e = Robot::from_json_str("{\"joints\": [{\"name\": \"q\\u001b[31m\"}]}").unwrap_err();
    assert!(matches!(e, ModelError::ControlCharacter { code: 0x1b, .. }), "{e}");
    // URDF: character references put them in link and joint names
    let joint = two_links("", "").replace(r#"name="j""#, r#"name="j&#1;""#);
    assert_eq!(
        load(joint).unwrap_err(),
        UrdfError::ControlCharacter { element: "joint", name: "j\u{1}".into(), code: 1 }
    );
    let link = two_links("", "")
        .replace(r#"<link name="a"/>"#, r#"<link name="a&#10;"/>"#)
        .replace(r#"<parent link="a"/>"#, r#"<parent link="a&#10;"/>"#);
    assert!(matches!(load(link).unwrap_err(), UrdfError::ControlCharacter { element: "link", code: 10, .. }));
    // other characters stay names
    assert_eq!(Robot::from_toml_str("[[joints]]\nname = \"Gelenk ä €\"\n").unwrap().joints()[0].name(), "Gelenk ä €");
}

#[test]
fn robot_file_without_extension_is_read_by_its_content() {
    let dir = temp_dir("by-content");
    let toml = Robot::builtin("puma560").unwrap();
    std::fs::write(dir.join("panda"), toml.to_spec().to_toml_string()).unwrap();
    assert_eq!(Robot::from_file(dir.join("panda")).unwrap(), toml);
    // JSON by its `{`, after a byte-order mark and whitespace, whatever the extension says
    std::fs::write(dir.join("arm.yaml"), format!("\u{feff}\n  {}", toml.to_spec().to_json_string())).unwrap();
    assert_eq!(Robot::from_file(dir.join("arm.yaml")).unwrap(), toml);
    // URDF by its `<` (and by `.urdf`): the default chain
    let urdf = two_links("", "");
    std::fs::write(dir.join("two"), &urdf).unwrap();
    std::fs::write(dir.join("two.URDF"), &urdf).unwrap();
    for name in ["two", "two.URDF"] {
        assert_eq!(Robot::from_file(dir.join(name)).unwrap().dof(), 1, "{name}");
    }
    std::fs::write(dir.join("bad"), "<robot/>").unwrap();
    let e = Robot::from_file(dir.join("bad")).unwrap_err();
    assert!(matches!(&e, ModelError::Urdf(u) if **u == UrdfError::NoLinks), "{e}");
    // a TOML error says how the file was read
    std::fs::write(dir.join("typo"), "[[joints]]\nmasss = 1.0\n").unwrap();
    let e = Robot::from_file(dir.join("typo")).unwrap_err().to_string();
    assert!(e.contains("read as TOML") && e.contains(".urdf, .toml or .json") && e.contains("line 2"), "{e}");
    assert!(Robot::load(dir.join("panda").to_str().unwrap()).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn converted_urdf_is_short_editable_toml_that_reads_back_exactly() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/urdf/ur5.urdf");
    let ur5 = Robot::from_urdf(path, &UrdfOptions::default().with_tip("tool0")).unwrap();
    let text = ur5.to_spec().to_toml_string();
    // 310 lines before, one number a line
    let lines = text.lines().count();
    assert!(lines <= 30 * ur5.dof() + 20, "{lines} lines:\n{text}");
    assert!(text.contains("\ninertia = [\n    ["), "{text}");
    assert!(!text.contains("-0.0,") && !text.contains("= -0.0\n") && !text.contains("-0.0]"), "{text}");
    let longest = text.split([' ', ',', '[', ']', '\n']).map(str::len).max();
    assert!(longest.unwrap() <= 24, "a number longer than shortest round-trip form:\n{text}");
    let back = Robot::from_toml_str(&text).unwrap();
    assert_eq!(back, ur5);
    // bit for bit (−0.0 written as 0.0 is the one change, and equal)
    let bits = |r: &Robot| -> Vec<u64> {
        r.joints()
            .iter()
            .flat_map(|j| [j.a(), j.alpha(), j.d(), j.theta(), j.offset()])
            .map(|v| (v + 0.0).to_bits())
            .collect()
    };
    assert_eq!(bits(&back), bits(&ur5));
}

#[test]
fn several_leaves_error_names_the_tip_flag() {
    let text =
        two_links("", r#"<link name="c"/><joint name="k" type="fixed"><parent link="a"/><child link="c"/></joint>"#);
    let e = load_urdf_str(&text, &UrdfOptions::default()).unwrap_err().to_string();
    assert!(e.contains("`--tip`") && e.contains("`tip=`") && e.contains("b, c"), "{e}");
    // 99 000 root links: the message names 20 and the count, not a 700 kB list
    let roots: String = (0..99_000).map(|i| format!("<link name=\"l{i}\"/>")).collect();
    let e = load(two_links("", &roots)).unwrap_err();
    assert!(matches!(&e, UrdfError::MultipleRoots { roots } if roots.len() == 99_001));
    assert!(e.to_string().len() < 300 && e.to_string().contains("(99001 links)"), "{e}");
}
