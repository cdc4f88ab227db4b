//! `cargo xtask` right after `cargo test --workspace` reuses that build (issue 28, item 27).
//!
//! `cargo xtask` is `cargo run --profile test --package xtask`: cargo resolves the features of
//! xtask's dependencies for xtask alone, while `cargo test --workspace` resolves them for every
//! member and its dev-dependencies. A crate built with other features is a different build, so
//! every crate xtask builds must get no feature here that the test build did not give it, and
//! lack none it did (xtask/Cargo.toml requests the rest of the workspace's features for that).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

/// The feature lists of every package `cargo tree ARGS` lists, by `name version`: one list per
/// way the package is built (for the target, for the host), each list comma-separated.
fn features(args: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let out = Command::new(cargo)
        .arg("tree")
        .args(args)
        .args(["--offline", "--locked", "--prefix", "none", "--format", "{p} {f}"])
        .current_dir(root)
        .output()
        .unwrap();
    assert!(out.status.success(), "cargo tree {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let mut packages: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8(out.stdout).unwrap().lines() {
        let mut words = line.trim_end_matches(" (*)").split(' ');
        let (Some(name), Some(version)) = (words.next(), words.next()) else { continue };
        // after the version: a workspace member's path or `(proc-macro)`, then the features
        let features: Vec<&str> = words.filter(|w| !w.starts_with('(')).collect();
        packages.entry(format!("{name} {version}")).or_default().insert(features.join(" "));
    }
    packages
}

#[test]
fn cargo_xtask_builds_every_crate_with_the_features_of_the_workspace_test_build() {
    let workspace = features(&["--workspace", "--edges", "normal,build,dev"]);
    let xtask = features(&["--package", "xtask", "--edges", "normal,build"]);
    assert!(xtask.len() > 50 && workspace.len() > xtask.len(), "{} and {} packages", xtask.len(), workspace.len());
    let drift: Vec<String> = xtask
        .iter()
        .filter(|(package, lists)| workspace.get(*package).is_none_or(|w| !lists.is_subset(w)))
        .map(|(package, lists)| {
            format!("{package}: {lists:?} for xtask, {:?} in the workspace", workspace.get(package))
        })
        .collect();
    assert!(
        drift.is_empty(),
        "after cargo test --workspace, cargo xtask would build these crates again with other features; \
         request the workspace's features in xtask/Cargo.toml:\n{}",
        drift.join("\n")
    );
}
