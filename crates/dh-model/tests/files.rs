use dh_model::{Convention, ModelError, Robot, RotorModel};
use test_kit::reference::{reference_dir, reference_files};

#[test]
fn every_reference_file_loads() {
    // eight files (`reference_files` checks the count), each a robot file
    for path in reference_files() {
        let robot = Robot::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(robot.dof() > 0);
    }
}

#[test]
fn builtins_equal_reference_files() {
    for name in ["puma560", "stanford", "panda", "planar3"] {
        let file = Robot::from_file(reference_dir().join(format!("{name}.json"))).unwrap();
        // every field: DH rows, inertias, drives, limits, gravity, base, tool, name, warnings
        assert_eq!(Robot::builtin(name).unwrap(), file, "{name}");
    }
    // pendulums: link-side friction in the built-in, motor-side in the files: same effective law
    for (name, file) in [("pendulum1", "pendulum1_rotor"), ("pendulum3", "pendulum3_rotor")] {
        let f = Robot::from_file(reference_dir().join(format!("{file}.json"))).unwrap();
        let b = Robot::builtin(name).unwrap();
        assert_eq!(b.rotor_model(), RotorModel::Full);
        assert_eq!(f.dof(), b.dof());
        for (jf, jb) in f.joints().iter().zip(b.joints()) {
            assert_eq!(jf.link(), jb.link());
            assert_eq!(jf.reflected_inertia(), jb.reflected_inertia());
            assert_eq!(jf.drive().motor_mass, jb.drive().motor_mass);
            for qd in [-1.3, -1e-9, 0.0, 2e-7, 0.7] {
                assert!((jf.friction(qd) - jb.friction(qd)).abs() < 1e-12, "{name} qd={qd}");
            }
        }
        assert_eq!(f.gravity(), b.gravity());
    }
}

#[test]
fn modified_and_prismatic_are_read() {
    let panda = Robot::builtin("panda").unwrap();
    assert_eq!(panda.convention(), Convention::Modified);
    let stanford = Robot::builtin("stanford").unwrap();
    assert!(!stanford.joints()[2].is_revolute());
    assert_eq!(stanford.warnings().len(), 1);
}

#[test]
fn toml_and_json_round_trip() {
    for name in ["puma560", "stanford", "panda", "pendulum3", "planar7"] {
        let r = Robot::builtin(name).unwrap();
        let spec = r.to_spec();
        assert_eq!(Robot::from_toml_str(&spec.to_toml_string()).unwrap(), r, "{name} toml");
        assert_eq!(Robot::from_json_str(&spec.to_json_string()).unwrap(), r, "{name} json");
    }
}

#[test]
fn unknown_builtin_lists_names() {
    let e = Robot::builtin("puma650").unwrap_err();
    assert!(matches!(e, ModelError::UnknownRobot { .. }));
    assert!(e.to_string().contains("puma560"));
    assert_eq!(Robot::builtin("planar20").unwrap().dof(), 20);
    assert!(Robot::builtin("planar0").is_err());
}
