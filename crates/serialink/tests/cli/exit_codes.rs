//! Exit codes and messages (issue 11, item 5): 0 success, 1 ran but did not succeed (the
//! result still printed), 2 bad input; a closed stdout keeps the code; messages name joints
//! from 1, escape control characters, print huge numbers in exponent form.

use super::*;

#[test]
fn an_unreachable_target_prints_the_best_iterate_and_exits_1() {
    let (out, err) = not_succeeded(&["ik", "planar3", "--planar", "10,0,0"]);
    assert!(err.contains("did not reach the target") && err.contains("iteration limit"), "{err}");
    assert!(out.contains("status: iteration limit"), "the best iterate is still printed: {out}");
    // the best ‖e‖ in exponent form, also for a stalled solve
    assert!(err.contains("best ‖e‖ = 7.000000e0"), "{err}");
    let (out, _) = not_succeeded(&["ik", "puma560", "--position", "5,0,0", "--preset", "precise", "--json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_finite_json(&v, "ik");
    assert_eq!(v["converged"], false);
    assert!(v["status"] == "stalled" || v["status"] == "iteration_limit", "{v}");
    let (_, err) = not_succeeded(&["ik", "puma560", "--position", "5,0,0", "--preset", "precise"]);
    let e = err.split("best ‖e‖ = ").nth(1).unwrap();
    assert!(e.split_whitespace().next().unwrap().contains('e'), "exponent form: {err}");
}

#[test]
fn a_diverged_simulation_prints_its_last_sample_and_exits_1() {
    let dir = fresh_dir("diverged");
    let csv = dir.join("euler.csv");
    let args = [
        "simulate",
        "pendulum3",
        "--duration",
        "200",
        "--dt",
        "0.5",
        "--integrator",
        "euler",
        "--csv",
        s(&csv),
        "--json",
    ];
    let (out, err) = not_succeeded(&args);
    assert!(err.contains("simulation diverged") && err.contains("at step") && err.contains("smaller --dt"), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_finite_json(&v, "simulate");
    assert_eq!(v["status"], "diverged");
    // the samples before the divergence are in the CSV, every number finite
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().count() as u64, 1 + v["samples"].as_u64().unwrap());
    assert!(!rows.contains("NaN") && !rows.contains("inf"));
    let (out, _) = not_succeeded(&args[..8]);
    assert!(out.contains("status: diverged"), "{out}");
}

/// Spawns the binary with its stdout a pipe whose reader is already gone.
fn exit_code_with_closed_stdout(args: &[&str]) -> i32 {
    let mut child = Command::new(BIN).args(args).stdout(Stdio::piped()).stderr(Stdio::null()).spawn().unwrap();
    drop(child.stdout.take());
    child.wait().unwrap().code().expect("no signal: SIGPIPE is ignored")
}

#[test]
fn a_closed_stdout_keeps_the_exit_code() {
    // `ik planar3 --planar 5,0,0 | (exec <&-; sleep .5)` used to exit 0
    assert_eq!(exit_code_with_closed_stdout(&["ik", "planar3", "--planar", "5,0,0"]), 1);
    assert_eq!(exit_code_with_closed_stdout(&["ik", "planar3", "--planar", "2,2,0"]), 0);
    assert_eq!(exit_code_with_closed_stdout(&["fk", "planar3", "--q", "0,0,0", "--frames"]), 0);
    assert_eq!(exit_code_with_closed_stdout(&["fk", "planar3", "--q", "0,0"]), 2);
}

#[test]
fn joints_are_named_from_1() {
    // only joint 3 is massless: the articulated-body recursion and the Cholesky factor both
    // name joint 3
    let dir = fresh_dir("tipless");
    let tipless = dir.join("tipless.toml");
    std::fs::write(&tipless, format!("{TWO_LINK_TOML}[[joints]]\na = 1.0\n")).unwrap();
    let p = s(&tipless);
    user_error(&["simulate", p, "--duration", "0.1", "--dt", "0.01"], &["joint 3"]);
    user_error(&["simulate", p, "--duration", "0.1", "--dt", "0.01", "--integrator", "euler"], &["joint 3"]);
    let err =
        user_error(&["dynamics", p, "--q", "0,0,0", "--qd", "0,0,0", "--qdd", "0,0,0", "--tau", "0,0,0"], &["joint 3"]);
    assert!(!err.contains("pivot 2"), "{err}");
}

#[test]
fn rpy_only_goes_with_a_position_target() {
    user_error(&["ik", "planar3", "--planar", "1,1,0", "--rpy", "0,0,1"], &["`--rpy`", "--planar"]);
    user_error(&["ik", "planar3", "--target-q", "0,0,0", "--rpy", "0,0,1"], &["`--rpy`", "--target-q"]);
    // with --position it is a 6-D pose task
    let (code, out, err) =
        run(&["ik", "puma560", "--position", "0.4,0.2,0.3", "--rpy", "0,pi,0", "--preset", "precise"]);
    assert!(code == 0 || code == 1, "{err}");
    assert!(out.contains("target: pose: position (0.4, 0.2, 0.3) m, rpy (0, 3.141592653589793, 0) rad"), "{out}");
}

#[test]
fn q_des_help_is_true() {
    let help = ok(&["ik", "--help"]);
    assert!(help.contains("default: none, the secondary goal is off"), "{help}");
    let v = json(&["ik", "planar3", "--planar", "2,2,0", "--json"]);
    assert_eq!(v["secondary_goal"], false);
    let v = json(&["ik", "planar3", "--planar", "2,2,0", "--q-des", "0,1,0", "--json"]);
    assert_eq!(v["secondary_goal"], true);
}

#[test]
fn pi_is_accepted_as_pi_pi_and_greek() {
    let a = json(&["fk", "planar3", "--q", "pi,-pi/2,pi/4", "--json"]);
    for q in ["π,-π/2,π/4", "PI,-PI/2,PI/4", "Pi,-pi/2,π/4", "1*π,-π/2,3.141592653589793/4"] {
        assert_eq!(json(&["fk", "planar3", "--q", q, "--json"])["T"], a["T"], "{q}");
    }
    user_error(&["fk", "planar3", "--q", "2π,0,0"], &["entry 1"]);
}

#[test]
fn robot_arguments_follow_the_name_rule() {
    // a folder named like a built-in and a file without extension do not hide the built-ins
    let dir = fresh_dir("name_rule");
    std::fs::create_dir(dir.join("panda")).unwrap();
    std::fs::write(dir.join("planar3"), "not a robot").unwrap();
    std::fs::write(dir.join("mine"), TWO_LINK_TOML).unwrap();
    let d = Some(dir.as_path());
    let (code, out, err) = run_in(d, &["info", "panda"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("robot: panda (7 joints)"));
    let (code, _, err) = run_in(d, &["fk", "planar3", "--q", "0,0,0"]);
    assert_eq!(code, 0, "{err}");
    // with a path separator it is a file
    user_error_in(d, &["info", "./planar3"], &["./planar3"]);
    // an unknown name that is a file here says how to read it
    user_error_in(d, &["info", "mine"], &["unknown robot `mine`", "./mine"]);
    let help = ok(&["fk", "--help"]);
    assert!(help.contains("path separator") && help.contains(".urdf"), "{help}");
}

#[test]
fn control_characters_in_names_are_escaped() {
    let dir = fresh_dir("control_chars");
    let evil = dir.join("evil.toml");
    std::fs::write(&evil, "name = \"arm\\u001b[2J\\u0007\"\n[[joints]]\nname = \"j\\u001b[31m\"\na = 1.0\n").unwrap();
    // dh-model may refuse such names (issue 28, item 18); either way no raw control character
    // reaches the terminal
    for args in [vec!["info", s(&evil)], vec!["fk", s(&evil), "--q", "0"]] {
        let (code, out, err) = run(&args);
        let shown = match code {
            0 => out,
            2 => err,
            _ => panic!("{args:?}: exit code {code}: {err}"),
        };
        assert!(!shown.contains('\u{1b}') && !shown.contains('\u{7}'), "{args:?}: raw control characters:\n{shown:?}");
        assert!(shown.contains("arm\\u{1b}[2J\\u{7}"), "{shown}");
    }
    let (code, _, err) = run(&["info", "bad\u{1b}[2J.toml"]);
    assert_eq!(code, 2);
    assert!(!err.contains('\u{1b}') && err.contains("\\u{1b}"), "{err:?}");
    // JSON escapes them itself
    let (code, out, _) = run(&["fk", s(&evil), "--q", "0", "--json"]);
    if code == 0 {
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["robot"], "arm\u{1b}[2J\u{7}");
    }
}

#[test]
fn huge_numbers_print_in_exponent_form_and_counts_agree_in_number() {
    let (_, err) = not_succeeded(&["ik", "planar3", "--planar", "1e20,0,1e-7"]);
    assert!(err.contains("(1e20, 0, 0.000000)"), "{err}");
    user_error(&["simulate", "planar3", "--duration", "-1e300", "--dt", "0.01"], &["`--duration` = -1e300"]);
    for (_, out, err) in
        [run(&["ik", "planar3", "--planar", "1e250,1e250,0"]), run(&["fk", "planar3", "--q", "1e300,0,0"])]
    {
        let digits = out
            .chars()
            .chain(err.chars())
            .fold((0, 0), |(run, max), c| if c.is_ascii_digit() { (run + 1, max.max(run + 1)) } else { (0, max) });
        assert!(digits.1 < 20, "a number of {} digits in:\n{out}\n{err}", digits.1);
    }
    user_error(&["fk", "planar3", "--q", "0"], &["`--q` has 1 value, but robot `planar3` has 3 joints"]);
    user_error(&["fk", "pendulum1", "--q", "0,0"], &["has 2 values, but robot `pendulum1` has 1 joint"]);
}

#[test]
fn the_seed_preset_says_when_q_leaves_the_joint_limits() {
    let dir = fresh_dir("seed_limits");
    let limited = dir.join("limited.toml");
    std::fs::write(&limited, "[[joints]]\na = 1.0\nqlim = [-0.1, 0.1]\n[[joints]]\na = 1.0\n").unwrap();
    // (0, 2) needs q1 near π/2, far outside [-0.1, 0.1]
    let p = s(&limited);
    let out = ok(&["ik", p, "--position", "0,2,0"]);
    assert!(out.contains("limits: q is outside the joint limits at joint 1"), "{out}");
    assert!(out.contains("seed preset does not enforce limits"), "{out}");
    assert_eq!(json(&["ik", p, "--position", "0,2,0", "--json"])["within_limits"], false);
    assert_eq!(json(&["ik", p, "--position", "2,0,0", "--json"])["within_limits"], true);
}

#[test]
fn help_documents_the_exit_codes() {
    for args in [&["--help"][..], &["ik", "--help"], &["simulate", "--help"]] {
        let help = ok(args);
        assert!(help.contains("Exit codes:\n  0  success\n  1  the computation ran but did not succeed"), "{help}");
        assert!(help.contains("2  bad input or an I/O error"), "{args:?}: {help}");
    }
}

#[test]
fn bidi_and_other_format_characters_in_names_are_escaped() {
    // a right-to-left override in a name reversed the rest of the line (issue 28, item 18)
    let dir = fresh_dir("bidi_names");
    let evil = dir.join("bidi.toml");
    std::fs::write(
        &evil,
        "name = \"arm\\u202Elmth.exe\\u2066\\u200F\"\n[[joints]]\nname = \"j\\u202Ax\\u061C\\u200B\"\na = 1.0\nmass = 1.0\n",
    )
    .unwrap();
    let raw = ['\u{202e}', '\u{2066}', '\u{200f}', '\u{202a}', '\u{61c}', '\u{200b}'];
    let out_urdf = dir.join("out\u{202e}.urdf");
    for args in [
        vec!["info", s(&evil)],
        vec!["fk", s(&evil), "--q", "0"],
        vec!["fk", s(&evil), "--q", "0", "--json"],
        vec!["convert", s(&evil), s(&out_urdf)],
    ] {
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        for text in [&out, &err] {
            assert!(!text.contains(raw), "{args:?}: a raw format character in\n{text:?}");
        }
        assert!(out.contains("arm\\u{202e}lmth.exe") || out.contains("arm\\u202elmth.exe"), "{args:?}: {out}");
    }
    assert!(ok(&["info", s(&evil)]).contains("j\\u{202a}x\\u{61c}\\u{200b}"));
    // the JSON escapes stand for the characters themselves
    let v = json(&["fk", s(&evil), "--q", "0", "--json"]);
    assert_eq!(v["robot"], "arm\u{202e}lmth.exe\u{2066}\u{200f}");
}
