//! Reference files (format: `tests/data/reference/README.md`) against the workspace.
//!
//! Every key of every case is compared, with the tolerance [`REFERENCE_TOLERANCE`] on the
//! README's measure max|a − b| / (1 + max|b|). A key the workspace cannot compute, or does not
//! know, gives a MISSING row: never a pass. What computes each key is the test kit's map
//! ([`test_kit::quantity::Evaluator`]), the one the crates' reference tests use.

use std::collections::BTreeSet;
use std::path::Path;

use dh_model::{ReferenceFile, load_reference};
use test_kit::quantity::{Evaluator, NotComputed};
use test_kit::reference::{KNOWN_QUANTITIES, file_label, flatten};

use super::row::{ErrorStats, Row};

/// Relative tolerance of every reference quantity.
pub const REFERENCE_TOLERANCE: f64 = 1e-10;

/// The keys present in any case, known quantities first (in [`KNOWN_QUANTITIES`] order),
/// then unknown keys alphabetically.
#[must_use]
pub fn quantity_keys(file: &ReferenceFile) -> Vec<String> {
    let present: BTreeSet<&str> = file.cases.iter().flat_map(|c| c.values.keys().map(String::as_str)).collect();
    let mut keys: Vec<String> =
        KNOWN_QUANTITIES.iter().filter(|k| present.contains(*k)).map(|k| k.to_string()).collect();
    keys.extend(present.iter().filter(|k| !KNOWN_QUANTITIES.contains(k)).map(|k| k.to_string()));
    keys
}

/// Compares one loaded reference file: a row per quantity present.
#[must_use]
pub fn compare_file(label: &str, file: &ReferenceFile) -> Vec<Row> {
    compare_keys(label, file, quantity_keys(file), |_| REFERENCE_TOLERANCE)
}

/// A row per key of `keys` over the cases of `file` that have it, with the tolerance
/// `tolerance(key)`; the computation is the test kit's ([`Evaluator::compute`]).
pub(super) fn compare_keys(
    label: &str,
    file: &ReferenceFile,
    keys: Vec<String>,
    tolerance: impl Fn(&str) -> f64,
) -> Vec<Row> {
    if file.cases.is_empty() {
        return vec![Row::failed(label, "cases", "the file has no cases")];
    }
    let mut eval = Evaluator::new(&file.robot);
    let mut rows = Vec::new();
    for key in keys {
        let mut stats = ErrorStats::new(tolerance(&key));
        let mut missing = None;
        for (index, case) in file.cases.iter().enumerate() {
            let Some(value) = case.values.get(&key) else { continue };
            let Some(reference) = flatten(value) else {
                stats.fail(index, format!("case {index}: ragged matrix"));
                continue;
            };
            match eval.compute(&key, case) {
                Ok(c) if c.shape != reference.shape => {
                    stats.cases += 1;
                    stats.fail(
                        index,
                        format!(
                            "case {index}: computed {}×{}, reference {}×{}",
                            c.shape.0, c.shape.1, reference.shape.0, reference.shape.1
                        ),
                    );
                }
                Ok(c) => stats.add(index, &c.values, &reference.values),
                Err(NotComputed::Missing(why)) => {
                    missing = Some(why);
                    break;
                }
                Err(NotComputed::Error(e) | NotComputed::Unsupported(e)) => {
                    stats.cases += 1;
                    stats.fail(index, format!("case {index}: {e}"));
                }
            }
        }
        rows.push(match missing {
            Some(why) => Row::missing(label, &key, why),
            None => stats.into_row(label, &key, ""),
        });
    }
    rows
}

/// Loads and compares one reference file; a file that cannot be read or parsed gives one
/// FAIL row (`file`) with the reason.
#[must_use]
pub fn validate_file(path: &Path) -> Vec<Row> {
    let label = file_label(path);
    match load_reference(path) {
        Ok(file) => compare_file(&label, &file),
        Err(e) => vec![Row::failed(&label, "file", format!("cannot read {}: {e}", path.display()))],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dh_model::parse_reference;

    #[test]
    fn unknown_keys_are_missing_never_passing() {
        let text = r#"{"name":"one","joints":[{"a":1.0}],
            "cases":[{"q":[0.0],"qd":[0.0],"qdd":[0.0],"tau_in":[0.0],
                      "T":[[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]],"jerk":[1.0]}]}"#;
        let file = parse_reference(text).unwrap();
        let rows = compare_file("one", &file);
        assert_eq!(rows.len(), 2);
        assert_eq!((rows[0].quantity.as_str(), rows[0].status), ("T", super::super::Status::Pass));
        assert_eq!((rows[1].quantity.as_str(), rows[1].status), ("jerk", super::super::Status::Missing));
    }

    #[test]
    fn shape_mismatch_fails() {
        let text = r#"{"name":"one","joints":[{"a":1.0}],
            "cases":[{"q":[0.0],"qd":[0.0],"qdd":[0.0],"tau_in":[0.0],"J":[[1,0,0,0,0,0]]}]}"#;
        let rows = compare_file("one", &parse_reference(text).unwrap());
        assert_eq!(rows[0].status, super::super::Status::Fail);
        assert!(rows[0].note.contains("6×1"), "{}", rows[0].note);
    }
}
