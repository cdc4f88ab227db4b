//! The Pinocchio anchor: timings of Pinocchio 4.1.0 (C++) on the same robots and algorithms,
//! read from the JSON lines of its benchmark script.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::calib::Calibration;
use crate::XtaskError;

/// The build of the anchor the report compares against (the fastest one).
pub const ANCHOR_BUILD: &str = "O3-march-native";

/// The Pinocchio algorithm timed like a serialink benchmark group, if any.
#[must_use]
pub fn pinocchio_algo(group: &str) -> Option<&'static str> {
    Some(match group {
        "fk" => "fk",
        "fk_jacobian" => "fk_jacobian",
        "rnea" => "rnea",
        "mass_rnea_columns" => "mass_by_n_rnea",
        "mass_crba" => "crba_sym",
        "bias" => "nle",
        "fd_aba" => "aba",
        "fd_crba" => "fd_crba_chol",
        "rnea_derivatives" => "rnea_derivatives",
        "fd_derivatives" => "aba_derivatives",
        _ => return None,
    })
}

#[derive(Deserialize)]
struct Line {
    lib: Option<String>,
    robot: Option<String>,
    algo: Option<String>,
    ns_median: Option<f64>,
    build: Option<String>,
}

/// Pinocchio medians (ns) by (algo, robot), for one build.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Anchor {
    /// Library and version (`pinocchio-4.1.0`).
    pub lib: String,
    /// Where the numbers come from.
    pub source: PathBuf,
    /// Median ns by (algo, robot).
    pub ns: BTreeMap<(String, String), f64>,
    /// The machine's `cpu_calib` figures recorded in the file (its `{"calib": …}` lines), if any.
    pub calib: Calibration,
}

impl Anchor {
    /// Parses the JSON lines of the anchor script, keeping `build`; calibration lines
    /// (`{"calib": …}`) go to [`Anchor::calib`], blank lines are skipped.
    ///
    /// # Errors
    /// [`XtaskError::Json`] naming the line that does not parse; [`XtaskError::CalibOutput`]
    /// for a calibration line without a numeric value.
    pub fn parse(text: &str, build: &str, source: &Path) -> Result<Self, XtaskError> {
        let mut anchor = Anchor { source: source.to_path_buf(), ..Anchor::default() };
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let l: Line = serde_json::from_str(line).map_err(|e| XtaskError::Json {
                path: source.to_path_buf(),
                message: format!("line {}: {e}", i + 1),
            })?;
            let (Some(robot), Some(algo), Some(ns), Some(b)) = (l.robot, l.algo, l.ns_median, l.build) else {
                continue;
            };
            if b != build {
                continue;
            }
            if let Some(lib) = l.lib {
                anchor.lib = lib;
            }
            anchor.ns.insert((algo, robot), ns);
        }
        anchor.calib = Calibration::parse(text, &source.display().to_string())?;
        Ok(anchor)
    }

    /// Reads an anchor file.
    ///
    /// # Errors
    /// [`XtaskError::Io`], or as [`Anchor::parse`].
    pub fn load(path: &Path, build: &str) -> Result<Self, XtaskError> {
        let text = std::fs::read_to_string(path).map_err(|e| XtaskError::io(path, &e))?;
        Self::parse(&text, build, path)
    }

    /// Pinocchio's median for a serialink group on a robot.
    #[must_use]
    pub fn for_group(&self, group: &str, robot: &str) -> Option<f64> {
        let algo = pinocchio_algo(group)?;
        self.ns.get(&(algo.to_string(), robot.to_string())).copied()
    }
}

/// The anchor file to use: the committed copy `benches/anchors/pinocchio_results_cpp.jsonl`,
/// else the shared folder's `anchors/pinocchio/results_cpp.jsonl` beside the checkout.
#[must_use]
pub fn default_anchor_path(root: &Path) -> Option<PathBuf> {
    let committed = root.join("benches/anchors/pinocchio_results_cpp.jsonl");
    let shared = root.join("../shared/anchors/pinocchio/results_cpp.jsonl");
    [committed, shared].into_iter().find(|p| p.is_file())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_one_build_and_maps_groups() {
        let text = r#"{"calib":"effective_clock_GHz","value":3.5}
{"lib":"pinocchio-4.1.0","robot":"puma560","dof":6,"algo":"crba_sym","ns_median":343.1,"build":"O3-march-native"}
{"lib":"pinocchio-4.1.0","robot":"puma560","dof":6,"algo":"crba_sym","ns_median":500.0,"build":"O3-generic"}

{"lib":"pinocchio-4.1.0","robot":"planar3","dof":3,"algo":"mass_by_n_rnea","ns_median":900.5,"build":"O3-march-native"}"#;
        let a = Anchor::parse(text, ANCHOR_BUILD, Path::new("x")).unwrap();
        assert_eq!(a.lib, "pinocchio-4.1.0");
        assert_eq!(a.calib.clock_ghz, Some(3.5));
        assert_eq!(a.for_group("mass_crba", "puma560"), Some(343.1));
        assert_eq!(a.for_group("mass_rnea_columns", "planar3"), Some(900.5));
        assert_eq!(a.for_group("ik_dls", "puma560"), None);
        let text = r#"{"lib":"pinocchio-4.1.0","robot":"panda","dof":7,"algo":"aba_derivatives","ns_median":2100.0,"build":"O3-march-native"}
{"lib":"pinocchio-4.1.0","robot":"panda","dof":7,"algo":"rnea_derivatives","ns_median":1500.0,"build":"O3-march-native"}"#;
        let a = Anchor::parse(text, ANCHOR_BUILD, Path::new("x")).unwrap();
        assert_eq!(a.for_group("fd_derivatives", "panda"), Some(2100.0));
        assert_eq!(a.for_group("rnea_derivatives", "panda"), Some(1500.0));
        assert!(Anchor::parse("{oops", ANCHOR_BUILD, Path::new("x")).unwrap_err().to_string().contains("line 1"));
    }

    #[test]
    fn the_committed_copy_is_found_and_has_every_mapped_algorithm() {
        let root = crate::workspace_root();
        let path = default_anchor_path(&root).unwrap();
        assert!(path.ends_with("benches/anchors/pinocchio_results_cpp.jsonl"), "{}", path.display());
        let a = Anchor::load(&path, ANCHOR_BUILD).unwrap();
        for group in ["fk", "fk_jacobian", "rnea", "mass_rnea_columns", "mass_crba", "bias", "fd_aba", "fd_crba"] {
            for robot in ["puma560", "panda", "planar3", "planar100"] {
                assert!(a.for_group(group, robot).is_some(), "{group}/{robot}");
            }
        }
    }
}
