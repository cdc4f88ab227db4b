//! URDF on the command line (issue 12): every URDF reference file through `fk` and `dynamics`
//! `--json` (Pinocchio's values straight from the XML), `convert` round trips URDF → TOML and
//! TOML → URDF with the same numbers, `info` of a URDF, the URDF flags on other robots, every
//! URDF error path (exit 2 with the library's message) and `convert`'s output-path rules.

use super::*;

fn urdf_data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/urdf").join(name)
}

/// Every `tests/data/urdf/*.json` with its URDF path, tip and parsed contents.
fn urdf_references() -> Vec<(PathBuf, String, Value)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(urdf_data(""))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 5, "{files:?}");
    files
        .into_iter()
        .map(|p| {
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            let urdf = urdf_data(v["urdf"].as_str().unwrap());
            let tip = v["tip"].as_str().unwrap().to_string();
            (urdf, tip, v)
        })
        .collect()
}

fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(a) => a.iter().flat_map(flat).collect(),
        _ => panic!("not numeric: {v}"),
    }
}

/// The reference keys of the URDF data (its README) and the command that prints each.
const FK_KEYS: [&str; 2] = ["T", "J"];
const DYNAMICS_KEYS: [&str; 6] =
    ["tau_rigid", "M_rigid", "gravity_torque", "coriolis_torque", "kinetic_energy", "qdd_fd_rigid"];

/// Runs `fk` and `dynamics --tau` on `robot` (with `extra` flags) for `case` and checks every
/// reference key the case has to 1e-10; returns the number of keys compared.
fn check_case(robot: &str, extra: &[&str], case: &Value, what: &str) -> usize {
    let (q, qd, qdd, tau) =
        (text(&flat(&case["q"])), text(&flat(&case["qd"])), text(&flat(&case["qdd"])), text(&flat(&case["tau_in"])));
    let mut args = vec!["fk", robot, "--q", &q, "--json"];
    args.extend_from_slice(extra);
    let fk = json(&args);
    let mut args = vec!["dynamics", robot, "--q", &q, "--qd", &qd, "--qdd", &qdd, "--tau", &tau, "--json"];
    args.extend_from_slice(extra);
    let dynamics = json(&args);
    let mut compared = 0;
    for (out, keys) in [(&fk, &FK_KEYS[..]), (&dynamics, &DYNAMICS_KEYS[..])] {
        for key in keys {
            let Some(want) = case.get(*key) else { continue };
            let got = out.get(*key).unwrap_or_else(|| panic!("{what}: no `{key}` in the output"));
            let e = rel_diff(&flat(got), &flat(want));
            assert!(e < 1e-10, "{what} {key}: rel. error {e:e}");
            compared += 1;
        }
    }
    compared
}

#[test]
fn fk_and_dynamics_json_of_every_urdf_reference_file_match_to_1e_10() {
    let mut compared = 0;
    for (urdf, tip, v) in urdf_references() {
        let path = s(&urdf);
        for (k, case) in v["cases"].as_array().unwrap().iter().enumerate() {
            compared += check_case(path, &["--tip", &tip], case, &format!("{path} case {k}"));
            // the standard convention gives the same numbers (a few cases: each is two runs)
            if k < 3 {
                let what = format!("{path} standard case {k}");
                compared += check_case(path, &["--tip", &tip, "--convention", "standard"], case, &what);
            }
        }
    }
    assert_eq!(compared, 5 * (12 + 3) * 8);
}

#[test]
fn convert_urdf_to_toml_and_json_and_back_to_urdf_keeps_every_number() {
    let dir = fresh_dir("urdf-convert-round-trip");
    for (urdf, tip, v) in urdf_references() {
        let stem = urdf.file_stem().unwrap().to_str().unwrap().to_string();
        let toml = dir.join(format!("{stem}.toml"));
        let (code, out, err) = run(&["convert", s(&urdf), s(&toml), "--tip", &tip]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(&format!("wrote `{}`", toml.display())) && out.contains("TOML"), "{out}");
        assert!(err.contains(&format!("→ `{tip}`")) && err.contains("merged fixed joints"), "{err}");
        let json_file = dir.join(format!("{stem}.json"));
        let (code, _, err) = run(&["convert", s(&urdf), s(&json_file), "--tip", &tip, "--convention", "standard"]);
        assert_eq!(code, 0, "{err}");
        // the DH file back to a URDF: its single leaf is the tool, so no --tip is needed
        let back = dir.join(format!("{stem}_dh.urdf"));
        let (code, _, err) = run(&["convert", s(&toml), s(&back)]);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains("other URDF loaders read all of it"), "{err}");
        let cases = v["cases"].as_array().unwrap();
        for k in [0, 5, 11] {
            for (robot, extra) in [(&toml, &[][..]), (&json_file, &[][..]), (&back, &["--convention", "standard"][..])]
            {
                let what = format!("{} case {k}", robot.display());
                assert_eq!(check_case(s(robot), extra, &cases[k], &what), 8, "{what}");
            }
        }
    }
    assert!(entries(&dir).iter().all(|e| !e.contains("serialink-tmp")), "{:?}", entries(&dir));
}

#[test]
fn convert_a_rotor_robot_to_urdf_says_what_other_loaders_miss_and_reads_back_the_same() {
    let dir = fresh_dir("urdf-convert-rotors");
    let urdf = dir.join("puma.urdf");
    let (code, _, err) = run(&["convert", "puma560", s(&urdf)]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("<serialink:") && err.contains("gear ratio") && err.contains("motor-side friction"), "{err}");
    assert!(std::fs::read_to_string(&urdf).unwrap().contains("<serialink:drive"));
    // every quantity, rotors and friction included
    let (q, qd, qdd, tau) =
        ("0.1,-0.7,0.4,1.1,-0.5,0.3", "0.5,-1,0.2,0.3,1.5,-0.4", "1,2,-1,0.5,0,3", "1,-2,3,0.1,0.2,-0.3");
    let args = |robot: &str| -> Vec<String> {
        ["dynamics", robot, "--q", q, "--qd", qd, "--qdd", qdd, "--tau", tau, "--json"].map(String::from).to_vec()
    };
    let run_json = |a: Vec<String>| json(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let (a, b) = (run_json(args("puma560")), run_json(args(s(&urdf))));
    for key in ["tau", "tau_rigid", "M", "M_rigid", "gravity_torque", "coriolis_torque", "qdd_fd", "kinetic_energy"] {
        let e = rel_diff(&flat(&b[key]), &flat(&a[key]));
        assert!(e < 1e-10, "{key}: {e:e}");
    }
    let fk_a = json(&["fk", "puma560", "--q", q, "--json"]);
    let fk_b = json(&["fk", s(&urdf), "--q", q, "--json"]);
    assert!(rel_diff(&flat(&fk_b["T"]), &flat(&fk_a["T"])) < 1e-12);
    assert!(rel_diff(&flat(&fk_b["J"]), &flat(&fk_a["J"])) < 1e-12);
}

#[test]
fn info_of_a_urdf_shows_the_table_limits_and_what_was_merged_and_locked() {
    let panda = urdf_data("panda.urdf");
    let text = ok(&["info", s(&panda), "--tip", "panda_hand"]);
    for needle in [
        "robot: panda (7 joints)",
        "modified DH",
        "DH table",
        "base",
        "tool:",
        "joint limits (velocity",
        "2.175", // panda_joint1's velocity limit
        "87",    // its effort limit
        "root link `panda_link0`",
        "tip link `panda_hand`",
        "merged (fixed joints on the chain): panda_joint8, panda_hand_joint",
        "locked at q = 0 (movable joints off the chain): panda_finger_joint1, panda_finger_joint2",
        "panda_leftfinger",
    ] {
        assert!(text.contains(needle), "info lacks `{needle}`:\n{text}");
    }
    let standard = ok(&["info", s(&panda), "--tip", "panda_hand", "--convention", "standard"]);
    assert!(standard.contains("standard DH"), "{standard}");
    // a DH robot has no URDF section
    assert!(!ok(&["info", "planar3"]).contains("URDF chain"));
}

/// A non-physical link fixed to the root (an antenna whose inertia has a negative principal
/// moment) loads: `info` and `convert`'s note name it in a warning; on a moving link it is
/// refused (exit 2) naming the link.
#[test]
fn a_non_physical_link_fixed_to_the_root_is_a_warning_in_info_and_convert() {
    let urdf = |parent: &str| {
        format!(
            r#"<robot name="r">
  <link name="base"/> <link name="l1"/> <link name="l2"/>
  <link name="antenna"><inertial><mass value="1e-6"/>
    <inertia ixx="-3.5e-8" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="fix" type="fixed"><parent link="{parent}"/><child link="antenna"/></joint>
</robot>"#
        )
    };
    let dir = fresh_dir("urdf-antenna");
    let (fixed, moving) = (dir.join("fixed.urdf"), dir.join("moving.urdf"));
    std::fs::write(&fixed, urdf("base")).unwrap();
    std::fs::write(&moving, urdf("l1")).unwrap();
    let text = ok(&["info", s(&fixed), "--tip", "l2"]);
    assert!(text.contains("warnings:") && text.contains("link `antenna`"), "{text}");
    let (code, _, err) = run(&["convert", s(&fixed), s(&dir.join("fixed.toml")), "--tip", "l2"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: link `antenna`"), "{err}");
    let (code, _, err) = run(&["info", s(&moving), "--tip", "l2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("antenna"), "{err}");
}

#[test]
fn urdf_flags_on_a_robot_that_is_no_urdf_are_usage_errors() {
    user_error(&["fk", "planar3", "--q", "0,0,0", "--tip", "x"], &["--tip", "URDF files only", "built-in"]);
    let file = reference("puma560.json");
    user_error(&["info", s(&file), "--convention", "standard"], &["--convention", "URDF files only", "DH robot file"]);
    user_error(
        &["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0,0", "--qdd", "0,0,0", "--root", "a", "--tip", "b"],
        &["--tip, --root apply to URDF files only"],
    );
    user_error(&["ik", "planar3", "--planar", "1,1,0", "--root", "a"], &["--root", "URDF files only"]);
    user_error(&["simulate", "pendulum1", "--duration", "0.1", "--dt", "0.01", "--tip", "a"], &["URDF files only"]);
    user_error(&["convert", "planar3", s(&tmp("never.urdf")), "--tip", "a"], &["URDF files only"]);
    assert!(!tmp("never.urdf").exists());
    // clap refuses a convention that does not exist
    let panda = urdf_data("panda.urdf");
    user_error(&["info", s(&panda), "--convention", "craig"], &["craig"]);
}

/// A URDF file with `body` in the scratch folder.
fn urdf_file(name: &str, body: &str) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn urdf_errors_exit_2_with_the_library_message() {
    let panda = urdf_data("panda.urdf");
    let p = s(&panda);
    // several leaves and no --tip: the message lists them
    let err = user_error(&["fk", p, "--q", "0,0,0,0,0,0,0"], &["choose the tip among", "panda_leftfinger"]);
    assert!(err.contains(&format!("URDF file `{p}`")), "{err}");
    user_error(&["info", p, "--tip", "nope"], &["tip link `nope` does not exist", "panda_hand"]);
    user_error(&["info", p, "--root", "nope", "--tip", "panda_hand"], &["root link `nope` does not exist"]);
    user_error(&["info", p, "--root", "panda_hand", "--tip", "panda_link3"], &["not below link `panda_hand`"]);
    let bad = urdf_file("not-xml.urdf", "this is <not xml");
    user_error(&["info", s(&bad)], &["URDF parse error"]);
    let floating = urdf_file(
        "floating.urdf",
        r#"<robot name="f"><link name="a"/><link name="b"/><link name="c"/>
           <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint>
           <joint name="j" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
           <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    );
    user_error(&["info", s(&floating)], &["joint `free` on the chain is `floating`"]);
    let zero_axis = urdf_file(
        "zero-axis.urdf",
        r#"<robot name="z"><link name="a"/><link name="b"/>
           <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint></robot>"#,
    );
    user_error(&["dynamics", s(&zero_axis), "--q", "0", "--qd", "0", "--qdd", "0"], &["joint `j`", "zero vector"]);
    let negative = urdf_file(
        "negative-mass.urdf",
        r#"<robot name="m"><link name="a"/><link name="b"><inertial><mass value="-1"/>
           <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
           <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>"#,
    );
    user_error(&["simulate", s(&negative), "--duration", "0.1", "--dt", "0.01"], &["link `b`", "negative"]);
    user_error(&["fk", s(&tmp("does-not-exist.urdf")), "--q", "0"], &["cannot read URDF file", "does-not-exist.urdf"]);
    // a folder named like a URDF is refused before it is read
    let folder = tmp("a-folder.urdf");
    std::fs::create_dir_all(&folder).unwrap();
    user_error(&["info", s(&folder)], &["not a regular file"]);
    // a kinematics-only URDF: fk works, forward dynamics says the mass matrix is singular
    let bare = urdf_file(
        "bare.urdf",
        r#"<robot name="bare"><link name="a"/><link name="b"/>
           <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>"#,
    );
    let v = json(&["fk", s(&bare), "--q", "0.5", "--json"]);
    assert!((v["T"][0][0].as_f64().unwrap() - 0.5f64.cos()).abs() < 1e-15);
    user_error(&["dynamics", s(&bare), "--q", "0", "--qd", "0", "--qdd", "0", "--tau", "1"], &["singular"]);
}

#[test]
fn convert_never_writes_over_its_input_or_an_existing_file_without_force() {
    let dir = fresh_dir("urdf-convert-paths");
    let robot = dir.join("two.toml");
    std::fs::write(&robot, TWO_LINK_TOML).unwrap();
    // OUT = IN, also spelled otherwise, also with --force
    for out in
        [s(&robot).to_string(), format!("{}/../{}/two.toml", dir.display(), dir.file_name().unwrap().to_str().unwrap())]
    {
        user_error(&["convert", s(&robot), &out], &["is the robot file IN", "never writes over its input"]);
        user_error(&["convert", s(&robot), &out, "--force"], &["never writes over its input"]);
    }
    let copy = dir.join("panda.urdf");
    std::fs::copy(urdf_data("panda.urdf"), &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    user_error(&["convert", s(&copy), s(&copy), "--tip", "panda_hand", "--force"], &["never writes over its input"]);
    assert_eq!(std::fs::read(&copy).unwrap(), before);
    assert_eq!(std::fs::read_to_string(&robot).unwrap(), TWO_LINK_TOML);

    // an existing OUT: refused without --force, replaced with it
    let out = dir.join("two.urdf");
    std::fs::write(&out, "keep me").unwrap();
    user_error(&["convert", s(&robot), s(&out)], &["exists already", "--force"]);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
    let (code, _, err) = run(&["convert", s(&robot), s(&out), "--force"]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&out).unwrap().contains("<robot name=\"two\""));

    // a link as OUT is refused even with --force; an unknown extension is a usage error
    #[cfg(unix)]
    {
        let target = dir.join("target.json");
        std::fs::write(&target, "{}").unwrap();
        let link = dir.join("link.json");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        user_error(&["convert", s(&robot), s(&link), "--force"], &["symbolic link"]);
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "{}");
    }
    user_error(&["convert", s(&robot), s(&dir.join("two.xml"))], &["unknown extension", ".urdf"]);
    // a bad IN writes nothing
    let bad = dir.join("bad.urdf");
    std::fs::write(&bad, "<robot").unwrap();
    user_error(&["convert", s(&bad), s(&dir.join("bad.toml"))], &["URDF parse error"]);
    assert!(!dir.join("bad.toml").exists() && !dir.join("two.xml").exists());
    assert!(entries(&dir).iter().all(|e| !e.contains("serialink-tmp")), "{:?}", entries(&dir));
}

/// Issue 28, items 1–3: a deep URDF through every command that reads one is refused with exit 2
/// (it aborted with a stack overflow, exit 134), also with a `version` or the namespace.
#[test]
fn deeply_nested_urdf_is_a_user_error_not_an_abort() {
    let dir = fresh_dir("urdf-deep");
    let head = r#"<robot name="r" version="1.0"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#;
    let deep = format!("{head}<!-- urn:serialink:urdf -->{}{}</robot>", "<x>".repeat(20_000), "</x>".repeat(20_000));
    let path = dir.join("deep.urdf");
    std::fs::write(&path, deep).unwrap();
    for args in [vec!["info", s(&path)], vec!["fk", s(&path), "--q", "0"], vec!["convert", s(&path), "deep.toml"]] {
        user_error_in(Some(&dir), &args, &["levels deep"]);
    }
    assert!(!dir.join("deep.toml").exists());
}

/// Issue 28, items 25 and 26: `convert` writes TOML a person can edit that reads back as the
/// same robot; the several-leaves error names `--tip`.
#[test]
fn converted_toml_is_short_and_the_leaves_error_names_the_flag() {
    let dir = fresh_dir("urdf-toml-layout");
    let out = dir.join("ur5.toml");
    ok(&["convert", s(&urdf_data("ur5.urdf")), s(&out), "--tip", "tool0"]);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.lines().count() <= 200 && text.contains("\ninertia = [\n    ["), "{text}");
    assert!(!text.contains("= -0.0\n") && !text.contains("-0.0,") && !text.contains("-0.0]"), "{text}");
    let q = "0.1,0.2,0.3,0.4,0.5,0.6";
    let urdf = json(&["fk", s(&urdf_data("ur5.urdf")), "--tip", "tool0", "--q", q, "--json"]);
    assert_eq!(json(&["fk", s(&out), "--q", q, "--json"])["T"], urdf["T"]);
    user_error(&["fk", s(&urdf_data("ur5.urdf")), "--q", q], &["choose the tip among", "`--tip`"]);
}

/// Issue 28, item 23: a URDF without the `.urdf` extension is a URDF for the command line too
/// (its text starts with `<`): `info` shows the URDF report and `--tip` applies, as for `ur5.urdf`.
#[test]
fn a_urdf_without_its_extension_takes_the_urdf_flags() {
    let dir = fresh_dir("urdf-no-extension-flags");
    let arm = dir.join("ur5");
    std::fs::write(&arm, format!("\u{feff}\n  {}", std::fs::read_to_string(urdf_data("ur5.urdf")).unwrap())).unwrap();
    let q = "0.1,0.2,0.3,0.4,0.5,0.6";
    let with_ext = json(&["fk", s(&urdf_data("ur5.urdf")), "--tip", "tool0", "--q", q, "--json"]);
    assert_eq!(json(&["fk", s(&arm), "--tip", "tool0", "--q", q, "--json"])["T"], with_ext["T"]);
    let (code, out, err) = run_in(Some(&dir), &["info", "./ur5", "--tip", "tool0"]);
    assert_eq!(code, 0, "{err}");
    let (_, reference, _) = run_in(Some(&dir), &["info", s(&urdf_data("ur5.urdf")), "--tip", "tool0"]);
    // the same report, but for the path it names
    let tail = |t: &str| t.lines().skip(1).map(str::to_owned).collect::<Vec<_>>();
    assert_eq!(tail(&out), tail(&reference), "{out}");
    // a TOML file is still no URDF, whatever its name
    std::fs::write(dir.join("two"), TWO_LINK_TOML).unwrap();
    user_error_in(Some(&dir), &["info", "./two", "--tip", "b"], &["URDF files only", "starts with `<`"]);
}
