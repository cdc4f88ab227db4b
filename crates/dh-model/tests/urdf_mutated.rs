//! Property test: mutated URDFs (random edits of real, random and exported URDF text) either
//! load as a valid robot or return an error; the loader never panics.

use dh_model::{Convention, Robot, UrdfOptions};
use proptest::prelude::*;
use proptest::test_runner::Config;
use test_kit::mutate::{self, Edit};

/// URDFs to mutate, each with the tip to ask for: the URDF reference files and URDFs exported
/// from DH robots with rotors (so that the `<serialink:…>` elements get mutated too).
fn seeds() -> Vec<(String, Option<String>)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/urdf");
    let mut v = Vec::new();
    for (name, tip) in [
        ("double_pendulum", "link2"),
        ("ur5", "tool0"),
        ("panda", "panda_hand"),
        ("random_urdf0", "tool"),
        ("random_urdf1", "tool"),
    ] {
        v.push((std::fs::read_to_string(dir.join(format!("{name}.urdf"))).unwrap(), Some(tip.to_string())));
    }
    for name in ["puma560", "stanford"] {
        v.push((Robot::builtin(name).unwrap().to_urdf(), None));
    }
    v
}

fn seeds_cached() -> &'static [(String, Option<String>)] {
    static SEEDS: std::sync::OnceLock<Vec<(String, Option<String>)>> = std::sync::OnceLock::new();
    SEEDS.get_or_init(seeds)
}

const SPECIAL_NUMBERS: &[&str] = &[
    "nan", "NaN", "inf", "-inf", "1e308", "1e400", "-1e999", "-1", "0", "-0.0", "1e-320", "3.14159", "1 2", "", "x",
    "1e20", "-7",
];

const ATTRIBUTES: &[&str] = &[
    "floating",
    "planar",
    "fixed",
    "continuous",
    "prismatic",
    "spherical",
    "0 0 0",
    "nan 0 0",
    "0 0 1",
    "1e300 1e300 1e300",
    "panda_link0",
    "base_link",
    "link1",
    "tool",
    "",
    "-1",
    "a b c",
    "0 -1 0",
];

const INSERTS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "&",
    "&amp;",
    "</joint>",
    "</link>",
    "<link name=\"extra\"/>",
    "<joint name=\"x\" type=\"floating\"><parent link=\"tool\"/><child link=\"extra\"/></joint>",
    "<mimic joint=\"j1\"/>",
    "<axis xyz=\"0 0 0\"/>",
    "<origin xyz=\"nan 0 0\"/>",
    "<serialink:drive gear_ratio=\"0\"/>",
    "<serialink:drive motor_mass=\"1\" coulomb=\"1 -1\"/>",
    "<serialink:model gravity=\"0 0\"/>",
    "<foo:bar/>",
    " xmlns:foo=\"urn:x\" ",
    " xml:lang=\"en\" ",
    "<!-- c -->",
    "<![CDATA[x]]>",
    "<?pi x?>",
    "\u{0}",
    "é",
    "<inertial><mass value=\"-1\"/></inertial>",
    "<dynamics damping=\"-1\"/>",
    "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>",
];

fn edit_strategy() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64, 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (0.0..1.0f64, prop::sample::select(INSERTS)).prop_map(|(at, text)| Edit::Insert { at, text }),
        (0usize..2000, prop::sample::select(SPECIAL_NUMBERS)).prop_map(|(which, with)| Edit::Number { which, with }),
        (0usize..2000, prop::sample::select(ATTRIBUTES)).prop_map(|(which, with)| Edit::Attribute { which, with }),
        (0usize..400).prop_map(|which| Edit::DropLine { which }),
        (0usize..400).prop_map(|which| Edit::DuplicateLine { which }),
        (0.0..1.0f64).prop_map(|keep| Edit::Truncate { keep }),
    ]
}

/// Loads the text; what matters is that this returns. A robot that loads is valid and
/// round-trips through its own URDF.
fn load(text: &str, tip: &Option<String>, convention: Convention) {
    let opts = UrdfOptions { tip: tip.clone(), convention, ..UrdfOptions::default() };
    match Robot::from_urdf_str(text, &opts) {
        Ok(robot) => {
            assert!(robot.dof() > 0);
            for j in robot.joints() {
                let l = j.link();
                assert!(l.mass.is_finite() && l.mass >= 0.0);
                assert!(l.com.is_finite() && l.inertia.is_finite());
                assert!(j.a().is_finite() && j.alpha().is_finite() && j.d().is_finite() && j.offset().is_finite());
            }
            assert!(robot.base().is_finite() && robot.tool().is_finite());
            let back = Robot::from_urdf_str(&robot.to_urdf(), &UrdfOptions { convention, ..UrdfOptions::default() });
            assert!(back.is_ok(), "{:?}", back.unwrap_err());
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

proptest! {
    // a fixed seed keeps CI reproducible; change it locally to explore other mutations
    #![proptest_config(Config {
        cases: 3000,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0072_6466),
        ..Config::default()
    })]

    /// 3000 URDFs with 1 to 4 random edits each, both conventions.
    #[test]
    fn mutated_urdfs_never_panic(
        seed in 0usize..7,
        edits in prop::collection::vec(edit_strategy(), 1..5),
        standard in any::<bool>(),
    ) {
        let (text, tip) = &seeds_cached()[seed];
        let mut t = text.clone();
        for e in &edits {
            t = mutate::apply(&t, e);
        }
        let convention = if standard { Convention::Standard } else { Convention::Modified };
        load(&t, tip, convention);
        // and without a tip: the leaves are listed, or the single leaf is taken
        load(&t, &None, convention);
    }
}

#[test]
fn seeds_load_and_edits_break_them_sometimes() {
    let mut broken = 0;
    for (text, tip) in seeds_cached() {
        for convention in [Convention::Standard, Convention::Modified] {
            let opts = UrdfOptions { tip: tip.clone(), convention, ..UrdfOptions::default() };
            assert!(Robot::from_urdf_str(text, &opts).is_ok());
        }
        for with in ATTRIBUTES {
            let mut t = text.clone();
            mutate::replace_nth(&mut t, &mutate::quoted(text), 7, with);
            let opts = UrdfOptions { tip: tip.clone(), ..UrdfOptions::default() };
            broken += usize::from(Robot::from_urdf_str(&t, &opts).is_err());
        }
    }
    assert!(broken > 20, "{broken}");
}
