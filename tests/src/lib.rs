//! Helpers shared by the cross-crate integration tests (`tests/integration/`).

use std::path::PathBuf;

/// The directory of the reference data kept in the repository (`tests/data/reference`).
#[must_use]
pub fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/reference")
}

/// Every reference file (`*.json`) of [`reference_dir`], sorted by name.
#[must_use]
pub fn reference_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(reference_dir())
        .expect("tests/data/reference exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    v
}

/// Largest absolute difference between two slices (∞ if the lengths differ).
#[must_use]
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// The reference data's relative measure: `max|a − b| / (1 + max|b|)`.
#[must_use]
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    max_abs_diff(a, b) / (1.0 + scale)
}
