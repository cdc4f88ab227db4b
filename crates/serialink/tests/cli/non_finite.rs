//! Results that are not numbers (issue 11, item 3): finite inputs whose results overflow are
//! an error (exit code 2) that names the quantity, never a printed NaN or a JSON `null`.

use super::*;

/// Every case of the issue, with and without `--json`.
#[test]
fn overflowing_inputs_name_the_quantity_and_print_nothing() {
    let dir = fresh_dir("overflow");
    let big = dir.join("big.toml");
    std::fs::write(&big, "[[joints]]\nd = 1e308\n[[joints]]\nd = 1e308\n").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "dynamics",
                "planar3",
                "--q",
                "0,0,0",
                "--qd",
                "1e200,1e200,1e200",
                "--qdd",
                "0,0,0",
                "--tau",
                "0,0,0",
            ],
            "tau",
        ),
        (
            vec![
                "dynamics",
                "stanford",
                "--q",
                "0,0.5,1e160,0,0,0",
                "--qd",
                "0,0,0,0,0,0",
                "--qdd",
                "0,0,0,0,0,0",
                "--tau",
                "0,0,0,0,0,0",
            ],
            "M[",
        ),
        (vec!["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0,0", "--qdd", "1e308,1e308,1e308"], "tau"),
        (vec!["fk", s(&big), "--q", "0,0"], "T["),
        (vec!["simulate", "pendulum1", "--duration", "1", "--dt", "0.1", "--torque", "constant=1e160"], "energy"),
        (vec!["simulate", "pendulum1", "--duration", "1", "--dt", "0.1", "--qd0", "1e160"], "energy"),
        (vec!["ik", "planar3", "--position", "1e300,0,0"], "iterate"),
    ];
    for (args, quantity) in cases {
        for json_flag in [false, true] {
            let mut a = args.clone();
            if json_flag {
                a.push("--json");
            }
            let err = user_error(&a, &[quantity, "not a finite number", "the inputs overflow"]);
            assert!(!err.contains("null"), "{err}");
        }
    }
}

#[test]
fn a_simulation_whose_inputs_overflow_writes_no_file() {
    let dir = fresh_dir("overflow_files");
    let (csv, svg) = (dir.join("run.csv"), dir.join("run.svg"));
    user_error(
        &[
            "simulate",
            "pendulum1",
            "--duration",
            "1",
            "--dt",
            "0.1",
            "--torque",
            "constant=1e160",
            "--csv",
            s(&csv),
            "--plot",
            s(&svg),
        ],
        &["at the first step"],
    );
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
}

#[test]
fn large_but_finite_results_print_as_numbers() {
    // 1e150 squared is 1e300: finite, printed in exponent form and as JSON numbers
    let v = json(&["dynamics", "pendulum1", "--q", "0", "--qd", "1e150", "--qdd", "0", "--json"]);
    assert_finite_json(&v, "dynamics");
    assert!(v["kinetic_energy"].as_f64().unwrap() > 1e300);
    let out = ok(&["dynamics", "pendulum1", "--q", "0", "--qd", "1e150", "--qdd", "0"]);
    assert!(out.contains("kinetic_energy: 3.2"), "{out}");
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    assert!(out.lines().all(|l| l.len() < 200), "no 300-digit numbers:\n{out}");
}
