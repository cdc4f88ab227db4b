//! What the documentation promises (issue 11, item 7): the Jacobian in the end-effector frame
//! from `fk`, help texts that say what they mean, and the README's instructions.

use super::*;

#[test]
fn fk_gives_the_jacobian_in_the_end_effector_frame() {
    let q = "0.1,0.7,-0.4,0.1,0.5,0.3";
    let world = json(&["fk", "puma560", "--q", q, "--json"]);
    let ee = json(&["fk", "puma560", "--q", q, "--frame", "ee", "--json"]);
    assert_eq!((world["J_frame"].as_str(), ee["J_frame"].as_str()), (Some("world"), Some("ee")));
    assert_eq!(world["T"], ee["T"]);
    // J_ee = [Rᵀ 0; 0 Rᵀ]·J_world, R the end-effector rotation
    let (t, jw, je) = (matrix(&world["T"]), matrix(&world["J"]), matrix(&ee["J"]));
    for col in 0..6 {
        for block in [0, 3] {
            for i in 0..3 {
                let rotated: f64 = (0..3).map(|k| t[k][i] * jw[block + k][col]).sum();
                assert!((rotated - je[block + i][col]).abs() < 1e-12, "row {} col {col}", block + i);
            }
        }
    }
    let text = ok(&["fk", "planar3", "--q", "0,pi/2,0", "--frame", "ee"]);
    assert!(text.contains("geometric, end-effector frame"), "{text}");
    user_error(&["fk", "planar3", "--q", "0,0,0", "--frame", "tool"], &["invalid value"]);
}

#[test]
fn fk_help_names_the_frames_without_placeholders() {
    let help = ok(&["fk", "--help"]);
    assert!(help.contains("--frames") && help.contains("from frame 0 (the base) to the last joint's frame"), "{help}");
    assert!(help.contains("--frame <FRAME>") && help.contains("end-effector frame"), "{help}");
    assert!(!help.contains("{0}") && !help.contains("{n}"), "{help}");
}

#[test]
fn the_readme_documents_exit_codes_names_and_output_safety() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap();
    for needle in [
        "cargo install --locked --path crates/serialink",
        "**Exit codes**",
        "path separator",
        "**Output files**",
        "fk --frame",
        "fn main() -> Result<(), Box<dyn std::error::Error>>",
        "use fdyn_sim::{Robot,",
    ] {
        assert!(readme.contains(needle), "README lacks `{needle}`");
    }
    assert!(!readme.contains("# Ok::<"), "the README shows complete programs, no rustdoc-hidden lines");
}
