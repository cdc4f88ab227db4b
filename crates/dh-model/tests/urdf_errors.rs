//! Bad URDFs: each a clear error naming the element, never a panic; and the URDFs that look
//! odd but are fine (joints off the chain of any type, no inertials at all).

use dh_model::{Convention, Robot, UrdfError, UrdfOptions, UrdfWarning, load_urdf_str};

/// Three links a → b → c, revolute joints `j1`, `j2`, with `{J1}`/`{J2}` replaced.
fn arm(j1: &str, j2: &str) -> String {
    format!(
        r#"<robot name="arm">
  <link name="a"/>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="c"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j1" {j1}><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="j2" {j2}><parent link="b"/><child link="c"/><origin xyz="0.4 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>"#
    )
}

fn good() -> String {
    arm("type=\"revolute\"", "type=\"revolute\"")
}

/// The one place that calls the loader: `text` with `opts` fails, and the message contains
/// every string of `expected`.
fn check(text: &str, opts: &UrdfOptions, expected: &[&str]) -> UrdfError {
    let e = load_urdf_str(text, opts).expect_err(text);
    let msg = e.to_string();
    for want in expected {
        assert!(msg.contains(want), "`{msg}` does not say `{want}`");
    }
    e
}

fn fails(text: &str, expected: &[&str]) -> UrdfError {
    check(text, &UrdfOptions::default(), expected)
}

#[test]
fn the_good_arm_loads() {
    let r = Robot::from_urdf_str(&good(), &UrdfOptions::default()).unwrap();
    assert_eq!(r.dof(), 2);
    assert_eq!(r.joints()[0].qlim(), Some([-1.0, 1.0]));
    assert_eq!((r.joints()[1].velocity_limit(), r.joints()[1].effort_limit()), (Some(2.0), Some(10.0)));
}

#[test]
fn not_a_urdf() {
    fails("this is not XML", &["URDF parse error"]);
    fails("<robot name=\"r\"><link name=\"a\"></robot>", &["URDF parse error"]);
    fails("", &["URDF parse error"]);
    fails(&good().replace("xyz=\"0 0 0.3\"", "xyz=\"0 0\""), &["URDF parse error"]);
    fails(&good().replace("<mass value=\"1\"/>", "<mass value=\"heavy\"/>"), &["URDF parse error"]);
}

#[test]
fn broken_trees() {
    fails("<robot name=\"empty\"/>", &["no <link>"]);
    fails("<robot name=\"r\"><link name=\"a\"/><link name=\"a\"/></robot>", &["two <link> named `a`"]);
    let two_roots = good().replace("<link name=\"a\"/>", "<link name=\"a\"/><link name=\"z\"/>");
    fails(&two_roots, &["2 root links", "a, z"]);
    let cycle = good().replace(
        "</robot>",
        "<joint name=\"back\" type=\"fixed\"><parent link=\"c\"/><child link=\"a\"/></joint></robot>",
    );
    fails(&cycle, &["cycle"]);
    let side_cycle = good().replace(
        "</robot>",
        "<link name=\"x\"/><link name=\"y\"/>\
         <joint name=\"xy\" type=\"fixed\"><parent link=\"x\"/><child link=\"y\"/></joint>\
         <joint name=\"yx\" type=\"fixed\"><parent link=\"y\"/><child link=\"x\"/></joint></robot>",
    );
    fails(&side_cycle, &["cycle", "x, y"]);
    let two_parents = good().replace(
        "</robot>",
        "<joint name=\"again\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint></robot>",
    );
    fails(&two_parents, &["link `c` is the child of two joints", "`j2`", "`again`"]);
    fails(
        &good().replace("<child link=\"c\"/>", "<child link=\"d\"/>"),
        &["joint `j2`", "child link `d` does not exist"],
    );
    fails(&good().replace("<child link=\"c\"/>", "<child link=\"b\"/>"), &["joint `j2`", "both parent and child"]);
    fails(&good().replace("name=\"j2\"", "name=\"j1\""), &["two <joint> named `j1`"]);
}

#[test]
fn chains_that_do_not_exist() {
    let opts = UrdfOptions::default().with_tip("nope");
    check(&good(), &opts, &["tip link `nope` does not exist", "a, b, c"]);
    check(&good(), &UrdfOptions::default().with_root("nope"), &["root link `nope` does not exist"]);
    check(&good(), &UrdfOptions::default().with_root("c").with_tip("b"), &["`b` is not below link `c`"]);
    check(&good(), &UrdfOptions::default().with_root("c"), &["no movable joint"]);
    let branched = good().replace(
        "</robot>",
        "<link name=\"d\"/><joint name=\"j3\" type=\"fixed\"><parent link=\"b\"/><child link=\"d\"/></joint></robot>",
    );
    fails(&branched, &["2 leaf links", "c, d"]);
    assert!(Robot::from_urdf_str(&branched, &UrdfOptions::default().with_tip("c")).is_ok());
    fails(&arm("type=\"fixed\"", "type=\"fixed\""), &["no movable joint"]);
}

#[test]
fn joints_a_dh_row_cannot_express() {
    fails(&arm("type=\"floating\"", "type=\"revolute\""), &["joint `j1` on the chain is `floating`"]);
    fails(&arm("type=\"revolute\"", "type=\"planar\""), &["joint `j2` on the chain is `planar`"]);
    let mimic = good().replace("<axis xyz=\"0 0 1\"/><limit", "<axis xyz=\"0 0 1\"/><mimic joint=\"j1\"/><limit");
    fails(&mimic, &["joint `j2` on the chain mimics `j1`"]);
    fails(&arm("type=\"helical\"", "type=\"revolute\""), &["URDF parse error"]);
}

#[test]
fn numbers_out_of_range() {
    fails(
        &good().replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>", 1),
        &["joint `j1`", "<axis xyz> is the zero vector"],
    );
    fails(&good().replace("xyz=\"0 0 0.3\"", "xyz=\"0 NaN 0.3\""), &["joint `j1` <origin xyz>", "not finite"]);
    fails(
        &good().replace("rpy=\"1.5707963267948966 0 0\"", "rpy=\"inf 0 0\""),
        &["joint `j2` <origin rpy>", "not finite"],
    );
    fails(
        &good().replacen("<mass value=\"1\"/>", "<mass value=\"-2\"/>", 1),
        &["link `b`", "<mass value> is negative"],
    );
    fails(&good().replacen("ixy=\"0\"", "ixy=\"0.5\"", 1), &["link `b`", "negative principal moment"]);
    fails(&good().replacen("ixx=\"0.1\"", "ixx=\"nan\"", 1), &["link `b` <inertia ixx>", "not finite"]);
    fails(
        &good().replacen("lower=\"-1\"", "lower=\"2\"", 1),
        &["joint `j1` <limit lower> = 2", "greater than <limit upper>"],
    );
    let damping = good().replacen("</joint>", "<dynamics damping=\"-1\"/></joint>", 1);
    fails(&damping, &["joint `j1` <dynamics damping>", "must be >= 0"]);
    let friction = good().replacen("</joint>", "<dynamics friction=\"nan\"/></joint>", 1);
    fails(&friction, &["joint `j1` <dynamics friction>", "not finite"]);
}

#[test]
fn bad_extension_elements() {
    let with =
        |drive: &str| {
            good()
                .replace("<robot name=\"arm\">", "<robot name=\"arm\" xmlns:serialink=\"urn:serialink:urdf\">")
                .replacen("</joint>", &format!("{drive}</joint>"), 1)
        };
    fails(
        &with("<serialink:drive gear_ratio=\"abc\"/>"),
        &["joint `j1` <serialink:drive>", "gear_ratio", "not a number"],
    );
    fails(&with("<serialink:drive coulomb=\"1\"/>"), &["coulomb", "too few numbers"]);
    fails(&with("<serialink:drive gear_ratio=\"0\"/>"), &["invalid", "gear_ratio"]);
    fails(&with("<serialink:drive motor_inertia=\"-1\"/>"), &["motor_inertia"]);
    let model = good().replace(
        "<robot name=\"arm\">",
        "<robot name=\"arm\" xmlns:serialink=\"urn:serialink:urdf\"><serialink:model rotor_model=\"spinning\"/>",
    );
    fails(&model, &["rotor_model", "reflected"]);
    let ok = with("<serialink:drive gear_ratio=\"-50\" motor_inertia=\"1e-4\" coulomb=\"0.3 -0.2\"/>");
    let r = Robot::from_urdf_str(&ok, &UrdfOptions::default()).unwrap();
    assert_eq!(r.joints()[0].drive().gear_ratio, -50.0);
    assert_eq!(r.joints()[0].drive().coulomb, [0.3, -0.2]);
}

#[test]
fn odd_but_fine() {
    // off the chain, any joint type is locked at 0
    let extra = good().replace(
        "</robot>",
        "<link name=\"f\"><inertial><mass value=\"2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\
         <link name=\"g\"/>\
         <joint name=\"free\" type=\"floating\"><parent link=\"b\"/><child link=\"f\"/><origin xyz=\"0.1 0 0\"/></joint>\
         <joint name=\"copy\" type=\"revolute\"><parent link=\"c\"/><child link=\"g\"/><axis xyz=\"1 0 0\"/>\
         <mimic joint=\"j2\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>",
    );
    let import = load_urdf_str(&extra, &UrdfOptions::default().with_tip("c")).unwrap();
    assert_eq!(import.report.locked_joints, ["free", "copy"]);
    // link b and the floating f ride on joint 1: 1 + 2 kg
    assert_eq!(import.robot.joints()[0].link().mass, 3.0);
    // a kinematics-only URDF: every link massless
    let bare = good().replace(
        "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial>",
        "",
    );
    for convention in [Convention::Standard, Convention::Modified] {
        let r = Robot::from_urdf_str(&bare, &UrdfOptions::default().with_convention(convention)).unwrap();
        assert!(r.joints().iter().all(|j| j.link().mass == 0.0));
    }
    // continuous joints and lower = upper (what exporters write for "unset") have no limits
    let r = Robot::from_urdf_str(&arm("type=\"continuous\"", "type=\"revolute\""), &UrdfOptions::default()).unwrap();
    assert_eq!(r.joints()[0].qlim(), None);
    let unset = good().replace(
        "lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"",
        "lower=\"0\" upper=\"0\" effort=\"0\" velocity=\"0\"",
    );
    let r = Robot::from_urdf_str(&unset, &UrdfOptions::default()).unwrap();
    assert_eq!(
        (r.joints()[0].qlim(), r.joints()[0].velocity_limit(), r.joints()[0].effort_limit()),
        (None, None, None)
    );
    // a non-unit axis is normalised: same robot
    let long = good().replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 7.5\"/>", 1);
    let (a, b) = (
        Robot::from_urdf_str(&good(), &UrdfOptions::default()).unwrap(),
        Robot::from_urdf_str(&long, &UrdfOptions::default()).unwrap(),
    );
    assert_eq!(a, b);
}

/// j2's axis is j2-frame x turned by the pitch of its origin: at pitch π/2 anti-parallel to j1.
fn near_parallel(pitch: &str) -> String {
    good().replace("rpy=\"1.5707963267948966 0 0\"", &format!("rpy=\"0 {pitch} 0\"")).replacen(
        "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/></joint>\n</robot>",
        "<axis xyz=\"1 0 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/></joint>\n</robot>",
        1,
    )
}

#[test]
fn pi_with_twelve_digits_makes_parallel_axes() {
    // xacro writes π/2 as 1.57079632679: the axes are 5e-12 rad from anti-parallel
    let text = near_parallel("1.57079632679");
    assert!(text.contains("<axis xyz=\"1 0 0\"/>"));
    for convention in [Convention::Standard, Convention::Modified] {
        let r = Robot::from_urdf_str(&text, &UrdfOptions::default().with_convention(convention)).unwrap();
        let alpha = match convention {
            Convention::Standard => r.joints()[0].alpha(),
            Convention::Modified => r.joints()[1].alpha(),
        };
        assert!((alpha.abs() - std::f64::consts::PI).abs() < 1e-15, "{convention:?}: α = {alpha}");
    }
}

#[test]
fn axes_a_few_nanoradians_from_parallel_load_exactly_or_say_why() {
    // no DH table represents these accurately: the common normal lies kilometres away
    for pitch in ["1.570796322", "1.5707963", "1.570796", "1.5708"] {
        match Robot::from_urdf_str(&near_parallel(pitch), &UrdfOptions::default()) {
            Ok(r) => {
                eprintln!("pitch {pitch}: loads, d = {:?}", r.joints().iter().map(|j| j.d()).collect::<Vec<_>>());
                assert_eq!(r.dof(), 2);
            }
            Err(e) => {
                eprintln!("pitch {pitch}: {e}");
                assert!(matches!(e, UrdfError::IllConditioned { .. }), "{pitch}: {e}");
                assert!(e.to_string().contains("`j1` and `j2`"), "{e}");
            }
        }
    }
}

/// `j1` about x at the root, `j2` about z 0.3 m up, `j3` 0.5 m along x from `j2` about z tilted
/// by `tilt` rad towards x: `j2` and `j3` are nearly parallel in one plane, `j1` is
/// perpendicular to both.
fn nearly_parallel_second_pair(tilt: f64) -> String {
    let joint = |name: &str, parent: &str, child: &str, xyz: &str, axis: &str| {
        format!(
            "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"{xyz}\"/><axis xyz=\"{axis}\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
        )
    };
    format!(
        "<robot name=\"three\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>{}{}{}</robot>",
        joint("j1", "a", "b", "0 0 0", "1 0 0"),
        joint("j2", "b", "c", "0 0 0.3", "0 0 1"),
        joint("j3", "c", "d", "0.5 0 0", &format!("{:?} 0 {:?}", tilt.sin(), tilt.cos())),
    )
}

#[test]
fn an_ill_conditioned_refusal_names_the_nearly_parallel_pair() {
    let text = nearly_parallel_second_pair(1e-8);
    for convention in [Convention::Standard, Convention::Modified] {
        let opts = UrdfOptions::default().with_convention(convention);
        let e = check(&text, &opts, &["`j2` and `j3`", "too close to parallel"]);
        match e {
            UrdfError::IllConditioned { joint, next, angle, .. } => {
                assert_eq!((joint.as_str(), next.as_str()), ("j2", "j3"), "{convention:?}");
                assert!((angle - 1e-8).abs() < 1e-15, "{convention:?}: angle {angle:e}");
            }
            other => panic!("{convention:?}: {other}"),
        }
    }
    // the same chain with the pair parallel or well apart loads
    for tilt in [0.0, 0.3] {
        assert_eq!(Robot::from_urdf_str(&nearly_parallel_second_pair(tilt), &UrdfOptions::default()).unwrap().dof(), 3);
    }
}

/// The good arm with a link `antenna` of `inertial` (an `<inertial>` element) hanging from
/// link `parent` by a joint of `kind` (`fixed`, or `revolute`: locked off the chain).
fn with_antenna(parent: &str, kind: &str, inertial: &str) -> String {
    good().replace(
        "</robot>",
        &format!(
            "<link name=\"antenna\">{inertial}</link><joint name=\"mount\" type=\"{kind}\"><parent link=\"{parent}\"/>\
             <child link=\"antenna\"/><origin xyz=\"0.1 0 0.05\"/><axis xyz=\"0 1 0\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>"
        ),
    )
}

/// A 1 mg antenna whose inertia has the principal moment 1e-7 − 1.35e-7 = −3.5e-8 kg·m².
const BAD_ANTENNA: &str = "<inertial><mass value=\"1e-6\"/>\
    <inertia ixx=\"1e-7\" ixy=\"1.35e-7\" ixz=\"0\" iyy=\"1e-7\" iyz=\"0\" izz=\"1e-7\"/></inertial>";

#[test]
fn a_non_physical_link_fixed_to_the_root_loads_with_a_warning() {
    let opts = UrdfOptions::default().with_tip("c");
    let without = Robot::from_urdf_str(&good(), &opts).unwrap();
    let negative_mass = BAD_ANTENNA.replace("1e-6", "-1e-9").replace("1.35e-7", "0");
    for kind in ["fixed", "revolute"] {
        let import = load_urdf_str(&with_antenna("a", kind, BAD_ANTENNA), &opts).unwrap();
        assert_eq!(import.robot, without, "{kind}: the antenna takes no part in the model");
        assert_eq!(import.report.links.iter().find(|(l, _)| l == "antenna"), Some(&("antenna".to_string(), None)));
        match import.report.warnings.as_slice() {
            [w @ UrdfWarning::StaticInertiaNotPositiveSemidefinite { link, eigenvalue }] => {
                assert_eq!(link, "antenna");
                assert!((eigenvalue + 3.5e-8).abs() < 1e-20, "{eigenvalue:e}");
                assert!(w.to_string().contains("link `antenna`") && w.to_string().contains("-3.5"), "{w}");
            }
            other => panic!("{kind}: {other:?}"),
        }
        let import = load_urdf_str(&with_antenna("a", kind, &negative_mass), &opts).unwrap();
        assert_eq!(import.robot, without);
        assert_eq!(import.report.warnings, [UrdfWarning::StaticNegativeMass { link: "antenna".into(), mass: -1e-9 }]);
    }
    // a physical robot has no warnings
    assert!(load_urdf_str(&good(), &opts).unwrap().report.warnings.is_empty());
}

#[test]
fn a_non_physical_link_that_moves_is_refused_naming_it() {
    let opts = UrdfOptions::default().with_tip("c");
    for (parent, kind) in [("b", "fixed"), ("c", "fixed"), ("b", "revolute")] {
        let e =
            check(&with_antenna(parent, kind, BAD_ANTENNA), &opts, &["link `antenna`", "negative principal moment"]);
        assert!(matches!(e, UrdfError::InertiaNotPositiveSemidefinite { .. }), "{parent} {kind}: {e}");
        let negative_mass = BAD_ANTENNA.replace("1e-6", "-1e-9");
        let e = check(&with_antenna(parent, kind, &negative_mass), &opts, &["link `antenna`"]);
        assert_eq!(e, UrdfError::NegativeMass { link: "antenna".into(), mass: -1e-9 });
    }
    // rounding (a moment of −1e-13 of the largest entry) is no refusal and no warning
    let rounding = BAD_ANTENNA.replace("1.35e-7", "1.00000000000001e-7");
    let import = load_urdf_str(&with_antenna("c", "fixed", &rounding), &opts).unwrap();
    assert!(import.report.warnings.is_empty(), "{:?}", import.report.warnings);
}

#[test]
fn a_link_fixed_to_the_root_still_needs_finite_numbers() {
    let opts = UrdfOptions::default().with_tip("c");
    for (attribute, value) in [("ixy=\"1.35e-7\"", "ixy=\"NaN\""), ("value=\"1e-6\"", "value=\"inf\"")] {
        let text = with_antenna("a", "fixed", &BAD_ANTENNA.replace(attribute, value));
        let e = check(&text, &opts, &["link `antenna`", "not finite"]);
        assert!(matches!(e, UrdfError::NonFinite { .. }), "{e}");
    }
}
