//! The URDF reference data (`tests/data/urdf/*.json`, format: its `README.md`): real and
//! random URDF arms with Pinocchio's values straight from the XML. Each file names its URDF
//! and tip link; its cases are read as [`ReferenceCase`]s, so the quantities are computed
//! through the same key map as the DH reference data ([`crate::quantity`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use dh_model::{Convention, RefValue, ReferenceCase, Robot, UrdfError, UrdfImport, UrdfOptions, load_urdf};
use serde::Deserialize;

use crate::reference::{Case, file_label, json_files};

/// The quantities of the URDF reference data, in the order of its README.
pub const URDF_QUANTITIES: &[&str] =
    &["T", "J", "tau_rigid", "M_rigid", "gravity_torque", "coriolis_torque", "qdd_fd_rigid", "kinetic_energy"];

/// Files in the repository's URDF reference data.
pub const URDF_REFERENCE_FILE_COUNT: usize = 5;

/// The repository's URDF reference directory, `tests/data/urdf`.
#[must_use]
pub fn urdf_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/urdf")
}

/// One URDF reference file.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfReference {
    /// The file's stem (`panda`).
    pub name: String,
    /// The URDF file beside it.
    pub urdf: PathBuf,
    /// The tip link of the chain the values are for.
    pub tip: String,
    /// The URDF joints of the chain, in order (the DH joints 1..n).
    pub joints: Vec<String>,
    /// The cases: inputs and every quantity.
    pub cases: Vec<ReferenceCase>,
}

#[derive(Deserialize)]
struct Raw {
    urdf: String,
    tip: String,
    joints: Vec<String>,
    cases: Vec<BTreeMap<String, RefValue>>,
}

impl UrdfReference {
    /// The options that load the chain of the values, in `convention`.
    #[must_use]
    pub fn options(&self, convention: Convention) -> UrdfOptions {
        UrdfOptions::default().with_tip(self.tip.clone()).with_convention(convention)
    }

    /// The URDF loaded as the chain of the values.
    ///
    /// # Errors
    /// The loader's.
    pub fn load(&self, convention: Convention) -> Result<UrdfImport, UrdfError> {
        load_urdf(&self.urdf, &self.options(convention))
    }

    /// The cases, each with where it comes from (`label` names the file in messages), for
    /// `robot` (the URDF's robot, loaded in either convention or through a DH file).
    pub fn cases<'a>(&'a self, label: &'a str, robot: &'a Robot) -> impl Iterator<Item = Case<'a>> {
        self.cases.iter().enumerate().map(move |(index, data)| Case { file: label, index, robot, data })
    }
}

/// Parses a URDF reference file (`path` names the URDF beside it and the messages).
///
/// # Errors
/// The reason, for text that is not such a file or cases without `q`, `qd`, `qdd`, `tau_in`
/// of the chain's length.
pub fn parse_urdf_reference(path: &Path, text: &str) -> Result<UrdfReference, String> {
    let raw: Raw = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let n = raw.joints.len();
    let cases = raw
        .cases
        .into_iter()
        .enumerate()
        .map(|(i, c)| ReferenceCase::from_values(c, i, n).map_err(|e| e.to_string()))
        .collect::<Result<_, String>>()?;
    let dir = path.parent().unwrap_or(Path::new("."));
    Ok(UrdfReference { name: file_label(path), urdf: dir.join(raw.urdf), tip: raw.tip, joints: raw.joints, cases })
}

/// Reads a URDF reference file.
///
/// # Errors
/// The reason, naming nothing but what is wrong (the caller names the file).
pub fn load_urdf_reference(path: &Path) -> Result<UrdfReference, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    parse_urdf_reference(path, &text)
}

/// The URDF reference files of `dir` ([`json_files`]), each loaded or the reason it does not.
///
/// # Errors
/// The I/O error if `dir` cannot be listed.
pub fn urdf_reference_files(dir: &Path) -> std::io::Result<Vec<(PathBuf, Result<UrdfReference, String>)>> {
    Ok(json_files(dir)?.into_iter().map(|p| (p.clone(), load_urdf_reference(&p))).collect())
}

/// Every repository URDF reference file, loaded, sorted by name.
///
/// # Panics
/// If the directory cannot be listed, a file does not load (naming it), or the directory does
/// not hold [`URDF_REFERENCE_FILE_COUNT`] files.
#[must_use]
pub fn urdf_references() -> Vec<UrdfReference> {
    let dir = urdf_dir();
    let files = urdf_reference_files(&dir).unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()));
    assert_eq!(files.len(), URDF_REFERENCE_FILE_COUNT, "URDF reference files in {}", dir.display());
    files.into_iter().map(|(p, r)| r.unwrap_or_else(|e| panic!("{}: {e}", p.display()))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_has_its_urdf_tip_and_inputs_of_the_chain_length() {
        for r in urdf_references() {
            assert!(r.urdf.is_file(), "{}", r.urdf.display());
            assert!(!r.cases.is_empty(), "{}", r.name);
            for c in &r.cases {
                assert_eq!(c.q.len(), r.joints.len());
                assert!(URDF_QUANTITIES.iter().take(6).all(|k| c.values.contains_key(*k)), "{}", r.name);
            }
        }
    }

    #[test]
    fn bad_files_say_why() {
        let p = Path::new("/x/a.json");
        assert!(parse_urdf_reference(p, "{").is_err());
        let e =
            parse_urdf_reference(p, r#"{"urdf":"a.urdf","tip":"t","joints":["j"],"cases":[{"q":[0,1]}]}"#).unwrap_err();
        assert!(e.contains("case 0: `q` has 2 entries"), "{e}");
        let ok = parse_urdf_reference(
            p,
            r#"{"urdf":"a.urdf","tip":"t","joints":["j"],"cases":[{"q":[0],"qd":[0],"qdd":[0],"tau_in":[0],"T":1}]}"#,
        )
        .unwrap();
        assert_eq!(ok.urdf, Path::new("/x/a.urdf"));
        assert_eq!(ok.cases[0].values.len(), 1);
    }
}
