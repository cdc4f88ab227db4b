//! Derivative reference files (`tests/data/reference/derivatives/*.derivatives.json`, format:
//! its `README.md`) against the workspace: a row per file and key (`dtau_dq`, `dqdd_dtau_rigid`
//! …), PASS or FAIL like the other reference rows, on the same measure
//! max|a − b| / (1 + max|b|), with the test kit's tolerance per key
//! ([`test_kit::reference::derivative_tolerance`]: 1e-10, 1e-9 for the full rotor model's
//! position and velocity derivatives). What computes each key is the test kit's map, the one
//! the crates' derivative tests use. A key the workspace does not know is MISSING.

use std::collections::BTreeSet;
use std::path::Path;

use test_kit::reference::{
    DERIVATIVE_QUANTITIES, Reference, derivative_files, derivative_tolerance, file_label, load_derivatives,
};

use super::reference::compare_keys;
use super::row::Row;

/// The keys present in any case of a derivative file, in [`DERIVATIVE_QUANTITIES`] order,
/// then unknown keys alphabetically.
#[must_use]
pub fn derivative_keys(data: &Reference) -> Vec<String> {
    let present: BTreeSet<&str> = data.file.cases.iter().flat_map(|c| c.values.keys().map(String::as_str)).collect();
    let mut keys: Vec<String> =
        DERIVATIVE_QUANTITIES.iter().filter(|k| present.contains(*k)).map(|k| k.to_string()).collect();
    keys.extend(present.iter().filter(|k| !DERIVATIVE_QUANTITIES.contains(k)).map(|k| k.to_string()));
    keys
}

/// The rows of every derivative file in `dir` (a reference directory's `derivatives/`): none
/// if `dir` does not exist (a reference directory without derivative data), one FAIL row if it
/// cannot be listed or holds no `*.derivatives.json` file, one FAIL row (`file`) per file that
/// does not load, else a row per key.
#[must_use]
pub fn validate_derivatives(dir: &Path) -> Vec<Row> {
    if !dir.exists() {
        return Vec::new();
    }
    let label = dir.display().to_string();
    let files = match derivative_files(dir) {
        Ok(f) => f,
        Err(e) => return vec![Row::failed(&label, "file", format!("cannot list {label}: {e}"))],
    };
    if files.is_empty() {
        return vec![Row::failed(&label, "file", "no *.derivatives.json file in the directory")];
    }
    files
        .iter()
        .flat_map(|path| match load_derivatives(path) {
            Ok(data) => {
                let robot = data.robot();
                compare_keys(&data.name, &data.file, derivative_keys(&data), |key| derivative_tolerance(robot, key))
            }
            Err(e) => vec![Row::failed(&file_label(path), "file", format!("cannot read {e}"))],
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::Status;
    use test_kit::reference::{DERIVATIVE_FILE_COUNT, derivatives_dir, reference_dir};

    #[test]
    fn every_key_of_every_repository_file_passes() {
        let rows = validate_derivatives(&derivatives_dir());
        assert_eq!(rows.len(), DERIVATIVE_FILE_COUNT * DERIVATIVE_QUANTITIES.len(), "{rows:#?}");
        for r in &rows {
            assert_eq!(r.status, Status::Pass, "{r:#?}");
            assert!(r.cases > 0 && r.cases <= 20, "{r:#?}");
        }
        let full = rows.iter().find(|r| r.robot == "pendulum3_rotor.derivatives" && r.quantity == "dtau_dq").unwrap();
        assert_eq!(full.tolerance, Some(1e-9));
    }

    /// A scratch reference directory with planar3 and its derivative file, edited.
    fn scratch(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("xtask-deriv-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("derivatives")).unwrap();
        std::fs::copy(reference_dir().join("planar3.json"), dir.join("planar3.json")).unwrap();
        let path = derivatives_dir().join("planar3.derivatives.json");
        let mut json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        edit(&mut json);
        std::fs::write(dir.join("derivatives/planar3.derivatives.json"), json.to_string()).unwrap();
        dir
    }

    #[test]
    fn a_perturbed_entry_fails_exactly_its_key_and_an_unknown_key_is_missing() {
        let dir = scratch("perturbed", |j| {
            let x = &mut j["cases"][4]["dqdd_dq"][1][2];
            *x = serde_json::json!(x.as_f64().unwrap() + 1e-6);
            j["cases"][0]["dtau_dqdd"] = serde_json::json!([[1.0]]);
        });
        let rows = validate_derivatives(&dir.join("derivatives"));
        assert_eq!(rows.len(), 11, "{rows:#?}");
        for r in &rows {
            let want = match r.quantity.as_str() {
                "dqdd_dq" => Status::Fail,
                "dtau_dqdd" => Status::Missing,
                _ => Status::Pass,
            };
            assert_eq!(r.status, want, "{r:#?}");
        }
        let failed = rows.iter().find(|r| r.quantity == "dqdd_dq").unwrap();
        assert!(failed.note.contains("worst case 4"), "{}", failed.note);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn unreadable_files_and_empty_or_absent_directories() {
        let dir = scratch("broken", |j| j["cases"] = serde_json::json!([]));
        let rows = validate_derivatives(&dir.join("derivatives"));
        assert_eq!(rows.len(), 1);
        assert_eq!((rows[0].quantity.as_str(), rows[0].status), ("file", Status::Fail));
        assert!(rows[0].note.contains("0 cases, 20 in planar3.json"), "{}", rows[0].note);
        std::fs::remove_file(dir.join("derivatives/planar3.derivatives.json")).unwrap();
        let rows = validate_derivatives(&dir.join("derivatives"));
        assert_eq!((rows.len(), rows[0].status), (1, Status::Fail));
        assert!(validate_derivatives(&dir.join("nope")).is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
