//! `serialink dynamics … --derivatives` (issue 13): every case of the derivative reference data
//! through `--json`, the text output against values solved by hand, the notes on stderr
//! (no `--tau`, Coulomb kinks), and errors.

use test_kit::max_err_over_max;
use test_kit::reference::{DERIVATIVE_QUANTITIES, derivative_data, derivative_tolerance};

use super::*;

/// `dynamics ROBOT --q Q --qd QD --qdd QDD [--tau TAU] --derivatives [extra…]`.
fn args<'a>(robot: &'a str, [q, qd, qdd]: [&'a str; 3], tau: Option<&'a str>, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec!["dynamics", robot, "--q", q, "--qd", qd, "--qdd", qdd];
    if let Some(t) = tau {
        a.extend(["--tau", t]);
    }
    a.push("--derivatives");
    a.extend(extra);
    a
}

#[test]
fn json_matches_every_case_of_the_derivative_reference() {
    let mut compared = 0;
    for d in derivative_data() {
        let stem = d.name.strip_suffix(".derivatives").unwrap();
        let path = reference(&format!("{stem}.json"));
        for case in d.cases() {
            let c = case.data;
            let (q, qd, qdd, tau) = (text(&c.q), text(&c.qd), text(&c.qdd), text(&c.tau_in));
            let v = json(&args(s(&path), [&q, &qd, &qdd], Some(&tau), &["--json"]));
            for key in DERIVATIVE_QUANTITIES {
                // every key is printed, also where the reference leaves it out (a Coulomb kink)
                let got = matrix(&v[*key]);
                assert_eq!(got.len(), case.robot.dof(), "{}", case.at(key));
                let Some(want) = case.expected(key) else { continue };
                let e = max_err_over_max(&got.concat(), &want.values);
                let tol = derivative_tolerance(case.robot, key);
                assert!(e < tol, "{}: {e:e} ≥ {tol:e}\n got  {got:?}\n want {:?}", case.at(key), want.values);
                compared += 1;
            }
            // the dynamics keys are still there
            assert!(v["tau"].is_array() && v["qdd_fd"].is_array(), "{}", case.at("tau"));
        }
    }
    // 8 files × 20 cases × 8 to 10 keys
    assert!(compared >= 8 * 20 * 8, "{compared}");
}

/// The one-link pendulum of the seed, by hand: τ = I·q̈ + m·g·l·cos q + b·q̇ + Tc·sign q̇ with
/// I = 10 + 5·1² + 100²·0.005 = 65 (links and rotor), 15 (links alone), m·g·l = 5·9.81·1 and
/// b = 0.05 link side; its rotor sits on the base, so its mass does not move.
#[test]
fn text_and_json_of_the_one_link_pendulum_are_its_hand_derivatives() {
    let (q, mgl, b) = (0.3f64, 5.0 * 9.81, 0.05);
    let want = [
        ("dtau_dq", -mgl * q.sin()),
        ("dtau_dqd", b),
        ("dqdd_dq", mgl * q.sin() / 65.0),
        ("dqdd_dqd", -b / 65.0),
        ("dqdd_dtau", 1.0 / 65.0),
        ("dtau_dq_rigid", -mgl * q.sin()),
        ("dtau_dqd_rigid", 0.0),
        ("dqdd_dq_rigid", mgl * q.sin() / 15.0),
        ("dqdd_dqd_rigid", 0.0),
        ("dqdd_dtau_rigid", 1.0 / 15.0),
    ];
    let a = args("pendulum1", ["0.3", "0.5", "0.2"], Some("1.5"), &[]);
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "no note away from the kink: {err}");
    assert!(out.contains("derivatives: row i = output i, column j = input j"), "{out}");
    let lines: Vec<&str> = out.lines().collect();
    for (key, x) in want {
        let title =
            lines.iter().position(|l| l.starts_with(&format!("{key} = "))).unwrap_or_else(|| panic!("{key}:\n{out}"));
        assert!(lines[title].ends_with(if key.ends_with("_rigid") {
            "(rigid links only):"
        } else {
            "(links and rotors, friction):"
        }));
        let printed: f64 = lines[title + 1].trim().parse().unwrap();
        assert!((printed - x).abs() < 1e-6 * (1.0 + x.abs()), "{key}: {printed} vs {x}");
    }
    assert!(!out.contains("not computed"), "{out}");
    let a = args("pendulum1", ["0.3", "0.5", "0.2"], Some("1.5"), &["--json"]);
    let v = json(&a);
    for (key, x) in want {
        let got = v[key][0][0].as_f64().unwrap();
        assert!((got - x).abs() < 1e-12 * (1.0 + x.abs()), "{key}: {got} vs {x}");
    }
}

#[test]
fn without_tau_the_qdd_derivatives_are_absent_and_said_so() {
    let a = args("planar3", ["0.1,0.2,0.3", "1,-1,0.5", "0,0,0"], None, &[]);
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("dtau_dq = ") && out.contains("dtau_dqd_rigid = "), "{out}");
    assert!(!out.contains("dqdd_dq = ") && !out.contains("dqdd_dtau_rigid = "), "{out}");
    assert!(out.contains("not computed without --tau"), "{out}");
    let (code, out, err) = run(&args("planar3", ["0.1,0.2,0.3", "1,-1,0.5", "0,0,0"], None, &["--json"]));
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(matrix(&v["dtau_dq"]).len(), 3);
    assert!(v.get("dqdd_dq").is_none() && v.get("dqdd_dtau_rigid").is_none(), "{out}");
    assert!(err.contains("not computed without --tau"), "{err}");
    // without --derivatives nothing of it
    let out = ok(&["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0,0", "--qdd", "0,0,0"]);
    assert!(!out.contains("dtau_dq") && !out.contains("derivatives"), "{out}");
}

#[test]
fn a_coulomb_kink_is_noted_on_stderr_with_its_joints() {
    // pendulum3: Coulomb friction 0.9 N·m on every joint; joints 1 and 3 at rest
    let a = args("pendulum3", ["0.1,0.2,0.3", "0,0.7,0", "0,0,0"], Some("0,0,0"), &["--json"]);
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("note: joints 1, 3: qd = 0 with Coulomb friction"), "{err}");
    assert!(err.contains("columns 1, 3 of dtau_dqd and dqdd_dqd hold the one-sided derivative"), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    // the one-sided value: the limit from either side, where the Coulomb part is flat
    let near = json(&args("pendulum3", ["0.1,0.2,0.3", "1e-9,0.7,-1e-9", "0,0,0"], Some("0,0,0"), &["--json"]));
    for key in ["dtau_dqd", "dqdd_dqd"] {
        let (at, by) = (matrix(&v[key]).concat(), matrix(&near[key]).concat());
        assert!(max_err_over_max(&at, &by) < 1e-7, "{key}: {at:?} vs {by:?}");
    }
    // planar3 without friction: no note
    let (_, _, err) = run(&args("planar3", ["0,0,0", "0,0,0", "0,0,0"], Some("0,0,0"), &[]));
    assert!(!err.contains("Coulomb"), "{err}");
    // without --tau the note names dtau_dqd alone
    let (_, _, err) = run(&args("pendulum1", ["0.1", "0", "0"], None, &[]));
    assert!(
        err.contains("note: joint 1: qd = 0 with Coulomb friction") && err.contains("column 1 of dtau_dqd hold"),
        "{err}"
    );
}

#[test]
fn bad_inputs_and_results_that_overflow_are_errors() {
    // a wrong length and a NaN, as without --derivatives
    user_error(&args("planar3", ["0,0", "0,0,0", "0,0,0"], None, &[]), &["q", "3"]);
    user_error(&args("planar3", ["0,0,0", "0,nan,0", "0,0,0"], Some("0,0,0"), &["--json"]), &["qd"]);
    // a link whose centre of mass sits 1e-150 m off the axis, inertia 2e-300 kg·m² about it,
    // gravity 1e161 m/s² along the link: τ, g, M and q̈ are finite (g(0) = 0 exactly), but
    // ∂q̈/∂q = −(m·g·r)/I = −1e11/2e-300 is not
    let dir = fresh_dir("derivatives_overflow");
    let tiny = dir.join("tiny.toml");
    std::fs::write(
        &tiny,
        "name = \"tiny\"\ngravity = [-1e161, 0.0, 0.0]\n[[joints]]\nmass = 1.0\ncom = [1e-150, 0.0, 0.0]\n\
         inertia = [1e-300, 1e-300, 1e-300]\n",
    )
    .unwrap();
    let ok_without = run(&["dynamics", s(&tiny), "--q", "0", "--qd", "0", "--qdd", "0", "--tau", "0"]);
    assert_eq!(ok_without.0, 0, "{}", ok_without.2);
    for extra in [&[][..], &["--json"][..]] {
        let err = user_error(&args(s(&tiny), ["0", "0", "0"], Some("0"), extra), &["dqdd_", "not a finite number"]);
        assert!(!err.contains("null"), "{err}");
    }
}

/// The `--derivatives` example of the CLI reference (`docs/cli.md`) is the command's real output.
#[test]
fn the_cli_reference_example_is_the_real_output() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/cli.md")).unwrap();
    let command = "$ serialink dynamics pendulum3 --q -pi/2,0.3,0 --qd 0.5,-0.5,1 --qdd 0,0,0 --tau 0,0,0 --derivatives | sed -n '/^derivatives/,$p'\n";
    let start = readme.find(command).expect("docs/cli.md shows the --derivatives example") + command.len();
    let shown = &readme[start..start + readme[start..].find("```").unwrap()];
    let out = ok(&args("pendulum3", ["-pi/2,0.3,0", "0.5,-0.5,1", "0,0,0"], Some("0,0,0"), &[]));
    let got = &out[out.find("derivatives: ").unwrap()..];
    assert_eq!(got, shown);
    assert!(readme.contains("serialink dynamics ROBOT --q Q --qd QD --qdd QDD [--tau TAU] [--derivatives] [--json]"));
}

#[cfg(target_os = "linux")]
#[test]
fn the_derivatives_of_a_long_chain_stream_in_bounded_memory() {
    // planar2000 --derivatives --json took 2.8 GB: every matrix became JSON values, then one
    // string (issue 28, item 5). Streamed row by row, planar1000 fits in a 300 MB data limit
    // (it needs about 200 MB); made as values and a string it needed over 450 MB and aborted.
    let zeros = vec!["0.1"; 1000].join(",");
    for extra in [&["--json"][..], &[]] {
        let mut args = vec!["dynamics", "planar1000", "--q", &zeros, "--qd", &zeros, "--qdd", &zeros, "--derivatives"];
        args.extend_from_slice(extra);
        let script = "ulimit -d 300000 && exec \"$0\" \"$@\"";
        let mut full = vec!["-c", script, BIN];
        full.extend_from_slice(&args);
        let out = Command::new("sh").args(&full).stdin(Stdio::null()).output().unwrap();
        let (code, stdout, err) = outcome(&full, &out);
        assert_eq!(code, 0, "{extra:?}: {err}");
        if extra.is_empty() {
            assert!(stdout.contains("dtau_dqd_rigid = ∂τ/∂qd (rigid links only):"), "{}", &stdout[..200]);
            assert_eq!(stdout.lines().count(), 6 * 1001 + 13, "every row of the six matrices");
        } else {
            let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
            assert_eq!(v["dtau_dq"].as_array().map(Vec::len), Some(1000));
            assert_eq!(v["M_rigid"][999].as_array().map(Vec::len), Some(1000));
        }
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_robot_too_large_for_the_memory_limit_is_an_error_not_an_abort() {
    // the n×n workspaces of planar1000 in a 100 MB data limit aborted with "memory allocation
    // of … bytes failed" (issue 28, item 5)
    let zeros = vec!["0.1"; 1000].join(",");
    let script = "ulimit -d 100000 && exec \"$0\" \"$@\"";
    let full =
        ["-c", script, BIN, "dynamics", "planar1000", "--q", &zeros, "--qd", &zeros, "--qdd", &zeros, "--derivatives"];
    let out = Command::new("sh").args(full).stdin(Stdio::null()).output().unwrap();
    let (code, stdout, err) = outcome(&full, &out);
    assert_eq!(code, 2, "{err}");
    assert!(stdout.is_empty() && err.starts_with("error: not enough memory for"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}
