//! The URDF reference data (`tests/data/urdf`, format: its `README.md`) against the workspace:
//! every quantity of every case, to `REFERENCE_TOLERANCE` (1e-10), for three robots per file:
//!
//! * `NAME.urdf`: the URDF loaded as the chain of the values (modified DH, the default);
//! * `NAME.urdf standard`: the same chain extracted in standard DH;
//! * `NAME.urdf→toml`: the DH robot file the export path writes (`serialink convert NAME.urdf
//!   NAME.toml`: the robot's spec as TOML text), loaded back.
//!
//! The rows are those of `compare_file`: the quantities are computed through the test kit's
//! key map ([`test_kit::quantity::Evaluator`]), so a key it cannot compute is MISSING, never a
//! pass.

use std::path::Path;

use dh_model::{Convention, ReferenceFile, Robot};
use test_kit::urdf::{UrdfReference, urdf_reference_files};

use super::reference::compare_file;
use super::row::Row;

/// The three robots of one URDF reference file: `(label, robot)`, or the reason a robot
/// could not be built.
fn robots(r: &UrdfReference) -> Vec<(String, Result<Robot, String>)> {
    let file = r.urdf.display();
    let load = |c: Convention| r.load(c).map(|i| i.robot).map_err(|e| format!("cannot load {file}: {e}"));
    let via_toml = load(Convention::Modified).and_then(|robot| {
        Robot::from_toml_str(&robot.to_spec().to_toml_string())
            .map_err(|e| format!("the DH file exported from {file} does not load back: {e}"))
    });
    vec![
        (format!("{}.urdf", r.name), load(Convention::Modified)),
        (format!("{}.urdf standard", r.name), load(Convention::Standard)),
        (format!("{}.urdf→toml", r.name), via_toml),
    ]
}

/// The rows of every URDF reference file of `dir` (sorted by name); a file or robot that
/// cannot be read or built is one FAIL row with the reason, an empty directory one FAIL row.
#[must_use]
pub fn validate_urdf_dir(dir: &Path) -> Vec<Row> {
    let shown = dir.display().to_string();
    let files = match urdf_reference_files(dir) {
        Ok(f) if f.is_empty() => return vec![Row::failed(&shown, "file", "no *.json URDF reference file")],
        Ok(f) => f,
        Err(e) => return vec![Row::failed(&shown, "file", format!("cannot list the folder: {e}"))],
    };
    let mut rows = Vec::new();
    for (path, reference) in files {
        let reference = match reference {
            Ok(r) => r,
            Err(e) => {
                let label = test_kit::reference::file_label(&path);
                rows.push(Row::failed(&label, "file", format!("cannot read {}: {e}", path.display())));
                continue;
            }
        };
        for (label, robot) in robots(&reference) {
            match robot {
                Ok(robot) => {
                    let file = ReferenceFile { robot, cases: reference.cases.clone() };
                    rows.extend(compare_file(&label, &file));
                }
                Err(e) => rows.push(Row::failed(&label, "file", e)),
            }
        }
    }
    rows
}

/// The rows of the repository's URDF reference data, `tests/data/urdf`.
#[must_use]
pub fn validate_urdf() -> Vec<Row> {
    validate_urdf_dir(&crate::workspace_root().join("tests/data/urdf"))
}

#[cfg(test)]
mod tests {
    use super::super::Status;
    use super::*;
    use test_kit::urdf::{URDF_QUANTITIES, URDF_REFERENCE_FILE_COUNT};

    #[test]
    fn every_quantity_of_every_urdf_file_passes_for_the_urdf_and_its_dh_file() {
        let rows = validate_urdf();
        let bad: Vec<&Row> = rows.iter().filter(|r| r.status != Status::Pass).collect();
        assert!(bad.is_empty(), "{bad:#?}");
        assert_eq!(rows.len(), URDF_REFERENCE_FILE_COUNT * 3 * URDF_QUANTITIES.len());
        for label in ["panda.urdf", "panda.urdf standard", "panda.urdf→toml", "ur5.urdf→toml"] {
            for q in URDF_QUANTITIES {
                let row = rows.iter().find(|r| r.robot == label && r.quantity == *q).unwrap();
                assert_eq!(row.cases, 12, "{label} {q}");
            }
        }
    }

    #[test]
    fn a_wrong_value_fails_and_a_broken_file_says_why() {
        let dir = std::env::temp_dir().join(format!("xtask-urdf-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let src = crate::workspace_root().join("tests/data/urdf");
        std::fs::copy(src.join("double_pendulum.urdf"), dir.join("double_pendulum.urdf")).unwrap();
        let text = std::fs::read_to_string(src.join("double_pendulum.json")).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let m = &mut v["cases"][3]["M_rigid"][0][0];
        *m = serde_json::json!(m.as_f64().unwrap() + 1e-6);
        std::fs::write(dir.join("double_pendulum.json"), v.to_string()).unwrap();
        std::fs::write(dir.join("broken.json"), "{").unwrap();
        let rows = validate_urdf_dir(&dir);
        let broken = rows.iter().find(|r| r.robot == "broken").unwrap();
        assert_eq!((broken.quantity.as_str(), broken.status), ("file", Status::Fail));
        for label in ["double_pendulum.urdf", "double_pendulum.urdf standard", "double_pendulum.urdf→toml"] {
            let m = rows.iter().find(|r| r.robot == label && r.quantity == "M_rigid").unwrap();
            assert_eq!(m.status, Status::Fail, "{m:?}");
            let t = rows.iter().find(|r| r.robot == label && r.quantity == "T").unwrap();
            assert_eq!(t.status, Status::Pass, "{t:?}");
        }
        let empty = dir.join("empty");
        std::fs::create_dir_all(&empty).unwrap();
        assert_eq!(validate_urdf_dir(&empty)[0].status, Status::Fail);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
