//! `cargo xtask validate` end to end: the repository's reference data passes, a perturbed copy
//! fails on exactly the perturbed quantity, and an unreadable file fails with its reason.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use xtask::validate::{Status, ValidateOptions, validate};

fn reference_dir() -> PathBuf {
    xtask::workspace_root().join("tests/data/reference")
}

/// A fresh, empty directory under cargo's per-target temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("xtask-{name}-{}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn reference_only(dir: &Path) -> ValidateOptions {
    ValidateOptions { reference_dir: dir.to_path_buf(), checks: false }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Copies `file` into a scratch directory, applies `edit` to the JSON, returns the directory.
fn perturbed_copy(name: &str, file: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let dir = scratch(name);
    let mut json = read_json(&reference_dir().join(file));
    edit(&mut json);
    std::fs::write(dir.join(file), serde_json::to_string(&json).unwrap()).unwrap();
    dir
}

#[test]
fn repository_reference_data_has_no_failure() {
    let report = validate(&reference_only(&reference_dir())).unwrap();
    let failures: Vec<_> = report.failures().collect();
    assert!(failures.is_empty(), "{failures:#?}");
    let pass = report.rows.iter().filter(|r| r.status == Status::Pass).count();
    // T and J of eight files at least
    assert!(pass >= 16, "{pass} PASS rows");
}

#[test]
fn unperturbed_copy_passes_and_a_perturbed_value_fails_exactly_its_quantity() {
    // the untouched copy passes
    let clean = perturbed_copy("clean", "puma560.json", |_| {});
    let report = validate(&reference_only(&clean)).unwrap();
    assert!(report.passed(false), "{:#?}", report.failures().collect::<Vec<_>>());

    // one entry of T in one case, by 1e-6 (far above the 1e-10 tolerance)
    let dir = perturbed_copy("perturbed-T", "puma560.json", |j| {
        let x = &mut j["cases"][7]["T"][1][3];
        *x = Value::from(x.as_f64().unwrap() + 1e-6);
    });
    let report = validate(&reference_only(&dir)).unwrap();
    let failures: Vec<_> = report.failures().collect();
    assert_eq!(failures.len(), 1, "{failures:#?}");
    assert_eq!((failures[0].robot.as_str(), failures[0].quantity.as_str()), ("puma560", "T"));
    assert!(failures[0].note.contains("case 7"), "{}", failures[0].note);
    assert!(failures[0].max_abs.unwrap() > 0.9e-6);
    assert!(!report.passed(false));
}

#[test]
fn one_perturbed_torque_fails_exactly_tau() {
    let dir = perturbed_copy("perturbed-tau", "puma560_rotor.json", |j| {
        let x = &mut j["cases"][11]["tau"][2];
        *x = Value::from(x.as_f64().unwrap() * (1.0 + 1e-8));
    });
    let report = validate(&reference_only(&dir)).unwrap();
    let failures: Vec<_> = report.failures().collect();
    assert_eq!(failures.len(), 1, "{failures:#?}");
    assert_eq!((failures[0].robot.as_str(), failures[0].quantity.as_str()), ("puma560_rotor", "tau"));
    assert!(failures[0].note.contains("case 11"), "{}", failures[0].note);
    // every other quantity of the file is still compared and passes
    let tau_rigid = report.rows.iter().find(|r| r.quantity == "tau_rigid").unwrap();
    assert_eq!((tau_rigid.status, tau_rigid.cases), (Status::Pass, 20));
}

#[test]
fn a_quantity_unknown_to_the_workspace_is_missing_and_fails_unless_allowed() {
    let dir = perturbed_copy("unknown-key", "planar3.json", |j| {
        j["cases"][2]["jerk"] = serde_json::json!([1.0, 2.0, 3.0]);
    });
    let report = validate(&reference_only(&dir)).unwrap();
    let missing: Vec<_> = report.rows.iter().filter(|r| r.status == Status::Missing).collect();
    assert_eq!(missing.len(), 1, "{missing:#?}");
    assert_eq!(missing[0].quantity, "jerk");
    assert_eq!(report.failures().count(), 0);
    assert!(!report.passed(false), "MISSING fails the run by default");
    assert!(report.passed(true), "--allow-missing");

    let run = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(["validate", "--no-checks", "--reference"])
            .arg(&dir)
            .args(extra)
            .output()
            .unwrap()
    };
    let out = run(&[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("MISSING planar3 jerk"));
    assert!(run(&["--allow-missing"]).status.success());
}

#[test]
fn repository_data_and_checks_pass_with_no_missing_row() {
    let report = validate(&ValidateOptions::default()).unwrap();
    let c = report.counts();
    assert_eq!(
        (c.fail, c.missing),
        (0, 0),
        "{:#?}",
        report.rows.iter().filter(|r| r.status != Status::Pass).collect::<Vec<_>>()
    );
    // every known quantity of every file, and every check on every robot
    for q in xtask::validate::KNOWN_QUANTITIES {
        assert!(report.rows.iter().any(|r| r.quantity == *q), "{q}");
    }
    for check in [
        "jacobian_fd",
        "crba_vs_rnea_columns",
        "kinetic_energy_vs_bodies",
        "fd_methods_agree",
        "rnea_fd_round_trip",
        "ik_fk_round_trip",
        "lagrangian_3link_vs_rnea",
        "rk4_energy_conservation",
    ] {
        let rows = report.rows.iter().filter(|r| r.quantity == format!("check:{check}")).count();
        assert!(rows >= 3, "{check}: {rows} rows");
    }
}

#[test]
fn malformed_and_unreadable_files_fail_with_the_reason() {
    let dir = scratch("malformed");
    std::fs::write(dir.join("broken.json"), "{ \"name\": \"broken\", \"joints\": [").unwrap();
    // a directory named like a reference file cannot be read as one
    std::fs::create_dir(dir.join("folder.json")).unwrap();
    let report = validate(&reference_only(&dir)).unwrap();
    assert_eq!(report.rows.len(), 2, "{:#?}", report.rows);
    for row in &report.rows {
        assert_eq!((row.quantity.as_str(), row.status), ("file", Status::Fail));
        assert!(row.note.starts_with("cannot read"), "{}", row.note);
    }
    let broken = report.rows.iter().find(|r| r.robot == "broken").unwrap();
    assert!(broken.note.contains("EOF") || broken.note.contains("line"), "{}", broken.note);
    assert!(!report.passed(true));
}

#[test]
fn empty_reference_directory_fails() {
    let report = validate(&reference_only(&scratch("empty"))).unwrap();
    assert_eq!(report.rows.len(), 1);
    assert_eq!(report.rows[0].status, Status::Fail);
}

#[test]
fn missing_reference_directory_is_an_error() {
    let err = validate(&reference_only(Path::new("/nonexistent/reference"))).unwrap_err();
    assert!(err.to_string().contains("/nonexistent/reference"), "{err}");
}

#[test]
fn binary_exits_non_zero_on_a_perturbed_file_and_writes_json_rows() {
    let dir = perturbed_copy("cli", "planar3.json", |j| {
        let x = &mut j["cases"][3]["J"][0][1];
        *x = Value::from(x.as_f64().unwrap() * (1.0 + 1e-7) + 1e-7);
    });
    let json = dir.join("rows.json.out");
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--no-checks", "--reference"])
        .arg(&dir)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("FAILED"), "{stdout}");
    let rows = read_json(&json);
    let failing: Vec<&Value> = rows["rows"].as_array().unwrap().iter().filter(|r| r["status"] == "FAIL").collect();
    assert_eq!(failing.len(), 1);
    assert_eq!(failing[0]["quantity"], "J");
    assert_eq!(rows["fail"], 1);

    // the clean directory exits 0
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--no-checks", "--reference"])
        .arg(reference_dir())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn binary_rejects_bad_arguments() {
    let out = Command::new(env!("CARGO_BIN_EXE_xtask")).args(["validate", "--bogus"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--bogus"));
}
