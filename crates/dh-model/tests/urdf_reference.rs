//! The URDF reference files (`tests/data/urdf/`): the extracted DH model's forward kinematics,
//! computed here by plain DH composition, against Pinocchio's tip poses, both conventions.

use std::path::PathBuf;

use dh_model::{Convention, Robot, UrdfOptions, load_urdf};
use linalg::{DAffine3, DMat3, DVec3};

fn urdf_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/urdf")
}

/// A reference file: the URDF it describes, its tip, joints and cases (q and T only here).
struct Reference {
    urdf: PathBuf,
    tip: String,
    joints: Vec<String>,
    cases: Vec<(Vec<f64>, [[f64; 4]; 4])>,
}

fn references() -> Vec<Reference> {
    let mut names: Vec<PathBuf> = std::fs::read_dir(urdf_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    names.sort();
    names
        .iter()
        .map(|p| {
            let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
            let strings = |x: &serde_json::Value| -> Vec<String> {
                x.as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect()
            };
            let cases = v["cases"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| {
                    let q = c["q"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
                    let mut t = [[0.0; 4]; 4];
                    for (r, row) in c["T"].as_array().unwrap().iter().enumerate() {
                        for (k, x) in row.as_array().unwrap().iter().enumerate() {
                            t[r][k] = x.as_f64().unwrap();
                        }
                    }
                    (q, t)
                })
                .collect();
            Reference {
                urdf: urdf_dir().join(v["urdf"].as_str().unwrap()),
                tip: v["tip"].as_str().unwrap().to_string(),
                joints: strings(&v["joints"]),
                cases,
            }
        })
        .collect()
}

/// `base · A_1(q_1) ⋯ A_n(q_n) · tool` by the textbook products, independent of any crate's FK.
fn dh_fk(robot: &Robot, q: &[f64]) -> DAffine3 {
    let mut t = *robot.base();
    for (j, &qi) in robot.joints().iter().zip(q) {
        let (theta, d) = j.dh_variables(qi);
        let rz = DAffine3::from_rotation_z(theta);
        let tz = DAffine3::from_translation(DVec3::Z * d);
        let tx = DAffine3::from_translation(DVec3::X * j.a());
        let rx = DAffine3::from_rotation_x(j.alpha());
        t *= match robot.convention() {
            Convention::Standard => rz * tz * tx * rx,
            Convention::Modified => tx * rx * rz * tz,
        };
    }
    t * *robot.tool()
}

fn max_diff(t: &DAffine3, want: &[[f64; 4]; 4]) -> f64 {
    let r: DMat3 = t.matrix3;
    let mut e = 0.0f64;
    for i in 0..3 {
        for k in 0..3 {
            e = e.max((r.col(k)[i] - want[i][k]).abs());
        }
        e = e.max((t.translation[i] - want[i][3]).abs());
    }
    e
}

#[test]
fn every_urdf_reference_pose_to_1e_10_in_both_conventions() {
    let refs = references();
    assert_eq!(refs.len(), 5);
    let mut worst = 0.0f64;
    for r in &refs {
        for convention in [Convention::Standard, Convention::Modified] {
            let opts = UrdfOptions::default().with_tip(&r.tip).with_convention(convention);
            let import = load_urdf(&r.urdf, &opts).unwrap_or_else(|e| panic!("{}: {e}", r.urdf.display()));
            let robot = &import.robot;
            assert_eq!(import.report.joints, r.joints, "{}", r.urdf.display());
            let names: Vec<&str> = robot.joints().iter().map(|j| j.name()).collect();
            assert_eq!(names, r.joints);
            for (q, t) in &r.cases {
                let e = max_diff(&dh_fk(robot, q), t);
                assert!(e < 1e-10, "{} {convention:?} q = {q:?}: {e:e}", r.urdf.display());
                worst = worst.max(e);
            }
        }
    }
    eprintln!("worst |T − T_pinocchio| over every URDF reference case: {worst:e}");
}

#[test]
fn panda_without_a_tip_lists_the_leaves() {
    let e = Robot::from_urdf(urdf_dir().join("panda.urdf"), &UrdfOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("panda_leftfinger") && msg.contains("panda_hand_tcp"), "{msg}");
}

#[test]
fn panda_report_locks_the_fingers_and_merges_the_hand() {
    let opts = UrdfOptions::default().with_tip("panda_hand");
    let import = load_urdf(urdf_dir().join("panda.urdf"), &opts).unwrap();
    let rep = &import.report;
    assert_eq!(rep.locked_joints, ["panda_finger_joint1", "panda_finger_joint2"]);
    assert!(rep.merged_fixed_joints.contains(&"panda_hand_joint".to_string()));
    let on = |l: &str| rep.links.iter().find(|(n, _)| n == l).unwrap().1;
    assert_eq!(on("panda_link0"), None);
    assert_eq!(on("panda_leftfinger"), Some(6));
    assert_eq!(on("panda_hand_tcp"), Some(6));
    // Panda's axes give the modified DH table of its data sheet
    let r = &import.robot;
    let a: Vec<f64> = r.joints().iter().map(|j| j.a()).collect();
    let d: Vec<f64> = r.joints().iter().map(|j| j.d()).collect();
    let want_a: [f64; 7] = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let want_d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.107]; // d7: the flange panda_link8 is frame {7}
    for k in 0..7 {
        assert!((a[k].abs() - want_a[k].abs()).abs() < 1e-12 && (d[k] - want_d[k]).abs() < 1e-12, "{a:?} {d:?}");
    }
    assert_eq!(*r.base(), DAffine3::IDENTITY);
}
