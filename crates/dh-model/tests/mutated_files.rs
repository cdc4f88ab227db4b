//! Property test: mutated robot files (random edits of valid TOML and JSON text) either load
//! or return an error; the loader never panics.

use dh_model::{ModelError, Robot};
use proptest::prelude::*;
use proptest::test_runner::Config;
use test_kit::mutate::{self, Edit};

/// Valid robot files to mutate: every built-in written as TOML and as JSON, plus a reference
/// file as it is kept in the repository.
fn seeds() -> Vec<(bool, String)> {
    let mut v = Vec::new();
    for name in ["puma560", "stanford", "panda", "planar3", "pendulum3"] {
        let spec = Robot::builtin(name).unwrap().to_spec();
        v.push((true, spec.to_toml_string()));
        v.push((false, spec.to_json_string()));
    }
    let reference = test_kit::reference::reference_dir().join("planar3.json");
    v.push((false, std::fs::read_to_string(reference).unwrap()));
    v
}

const SPECIAL_NUMBERS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "NaN",
    "Infinity",
    "1e308",
    "1e400",
    "-1e999",
    "-1",
    "-0.0",
    "0",
    "1e-320",
    "9e99999",
    "-17.5",
    "18446744073709551616",
    "\"1.0\"",
    "true",
    "[]",
    "[1, 2]",
    "{}",
];

const INSERTS: &[&str] = &[
    "\n",
    ",",
    "[",
    "]",
    "{",
    "}",
    "\"",
    "=",
    ":",
    "masss = 1.0\n",
    "\"masss\": 1.0,",
    "[[joints]]\n",
    "{}",
    "null",
    "#",
    "\\",
    "\u{0}",
    "é",
    "1e9999",
    "nan",
    "-",
    ".",
    "type = \"helical\"\n",
];

fn edit_strategy() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64, 1usize..12).prop_map(|(at, len)| Edit::Delete { at, len }),
        (0.0..1.0f64, prop::sample::select(INSERTS)).prop_map(|(at, text)| Edit::Insert { at, text }),
        (0.0..1.0f64, prop::sample::select(&['0', '9', '-', '.', 'e', ' ', ',', '"', ']', '[', 'x'][..]))
            .prop_map(|(at, with)| Edit::Replace { at, with }),
        (0usize..400, prop::sample::select(SPECIAL_NUMBERS)).prop_map(|(which, with)| Edit::Number { which, with }),
        (0usize..200).prop_map(|which| Edit::DropKey { which }),
        (0usize..200).prop_map(|which| Edit::DuplicateLine { which }),
        (0.0..1.0f64).prop_map(|keep| Edit::Truncate { keep }),
    ]
}

/// Loads the text; what matters is that this returns. Checks what the result says.
fn load(toml: bool, text: &str) -> Result<Robot, ModelError> {
    let r = if toml { Robot::from_toml_str(text) } else { Robot::from_json_str(text) };
    match &r {
        Ok(robot) => {
            // a loaded robot is valid: finite everything, a joint at least, and it round-trips
            assert!(robot.dof() > 0);
            for j in robot.joints() {
                assert!(j.link().mass >= 0.0 && j.link().mass.is_finite());
                assert!(j.drive().gear_ratio != 0.0);
            }
            let spec = robot.to_spec();
            assert_eq!(&Robot::from_toml_str(&spec.to_toml_string()).unwrap(), robot);
        }
        Err(ModelError::Parse { line, column, .. }) => {
            // positions are 1-based and inside the text (line count + 1 for errors at the end)
            assert!(*line >= 1 && *line <= text.lines().count() + 1, "line {line} of {}", text.lines().count());
            assert!(*column >= 1, "column {column}: {}\n---\n{text}", r.as_ref().unwrap_err());
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
    r
}

proptest! {
    // a fixed seed keeps CI reproducible; change it locally to explore other mutations
    #![proptest_config(Config {
        cases: 3000,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5e71a11c),
        ..Config::default()
    })]

    /// 3000 files with 1 to 4 random edits each, TOML and JSON.
    #[test]
    fn mutated_robot_files_never_panic(
        seed in 0usize..11,
        edits in prop::collection::vec(edit_strategy(), 1..5),
    ) {
        let seeds = seeds_cached();
        let (toml, text) = &seeds[seed % seeds.len()];
        let mut t = text.clone();
        for e in &edits {
            t = mutate::apply(&t, e);
        }
        let _ = load(*toml, &t);
        // the same text through the other parser, too
        let _ = load(!*toml, &t);
    }
}

fn seeds_cached() -> &'static [(bool, String)] {
    static SEEDS: std::sync::OnceLock<Vec<(bool, String)>> = std::sync::OnceLock::new();
    SEEDS.get_or_init(seeds)
}

#[test]
fn seeds_are_valid_and_edits_do_something() {
    for (toml, text) in seeds_cached() {
        assert!(load(*toml, text).is_ok());
        // each kind of edit produces a file that is rejected at least for some positions
        let broken = mutate::apply(text, &Edit::Insert { at: 0.5, text: "\"masss\": 1.0,\nmasss = 1.0\n" });
        assert!(load(*toml, &broken).is_err());
        let nan = mutate::apply(text, &Edit::Number { which: 3, with: "nan" });
        assert_ne!(&nan, text);
        // half a JSON file is never a JSON file (half a TOML file may be a valid one)
        if !toml {
            assert!(load(false, &mutate::apply(text, &Edit::Truncate { keep: 0.5 })).is_err());
        }
    }
}
