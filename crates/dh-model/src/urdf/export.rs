//! DH robot → URDF text: one link per DH frame, the constant part of each DH transform as the
//! joint `<origin>`, the joint axis along z, drive data in `<serialink:drive>`.

use std::collections::HashSet;
use std::fmt::Write;

use linalg::{DAffine3, DVec3};

use super::ext::SERIALINK_NS;
use super::pose::{dh_transform, mat3_to_rpy};
use crate::{Convention, Joint, JointType, Robot, RotorModel};

/// XML attribute text.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// A number as the shortest text that reads back to the same f64.
fn num(v: f64) -> String {
    format!("{v:?}")
}

fn nums(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

fn origin(t: &DAffine3) -> String {
    format!("<origin xyz=\"{}\" rpy=\"{}\"/>", nums(&t.translation.to_array()), nums(&mat3_to_rpy(&t.matrix3)))
}

/// A name not used yet (suffixes `_2`, `_3` … where taken).
fn unique(taken: &mut HashSet<String>, base: &str) -> String {
    let mut name = base.to_string();
    let mut k = 2;
    while taken.contains(&name) {
        name = format!("{base}_{k}");
        k += 1;
    }
    taken.insert(name.clone());
    name
}

fn link(out: &mut String, name: &str, joint: Option<&Joint>) {
    let Some(l) = joint.map(Joint::link).filter(|l| l.mass != 0.0 || l.inertia != linalg::DMat3::ZERO) else {
        let _ = writeln!(out, "  <link name=\"{}\"/>", esc(name));
        return;
    };
    let i = l.inertia;
    let _ = writeln!(out, "  <link name=\"{}\">", esc(name));
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(out, "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>", nums(&l.com.to_array()));
    let _ = writeln!(out, "      <mass value=\"{}\"/>", num(l.mass));
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
        num(i.x_axis.x),
        num(i.y_axis.x),
        num(i.z_axis.x),
        num(i.y_axis.y),
        num(i.z_axis.y),
        num(i.z_axis.z)
    );
    let _ = writeln!(out, "    </inertial>");
    let _ = writeln!(out, "  </link>");
}

fn fixed(out: &mut String, name: &str, parent: &str, child: &str, t: &DAffine3) {
    let _ = writeln!(
        out,
        "  <joint name=\"{}\" type=\"fixed\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    {}\n  </joint>",
        esc(name),
        esc(parent),
        esc(child),
        origin(t)
    );
}

/// The `<serialink:drive>` attributes of a joint, empty when URDF says everything.
fn drive_attributes(j: &Joint) -> String {
    let d = j.drive();
    let mut a = String::new();
    if d.motor_inertia != 0.0 {
        let _ = write!(a, " motor_inertia=\"{}\"", num(d.motor_inertia));
    }
    if d.motor_mass != 0.0 {
        let _ = write!(a, " motor_mass=\"{}\"", num(d.motor_mass));
    }
    if d.gear_ratio != 1.0 {
        let _ = write!(a, " gear_ratio=\"{}\"", num(d.gear_ratio));
    }
    if d.viscous != 0.0 {
        let _ = write!(a, " viscous=\"{}\"", num(d.viscous));
    }
    if d.coulomb != [0.0, 0.0] {
        let _ = write!(a, " coulomb=\"{}\"", nums(&d.coulomb));
    }
    if d.link_coulomb[1] != -d.link_coulomb[0] {
        let _ = write!(a, " link_coulomb=\"{}\"", nums(&d.link_coulomb));
    }
    if let Some([lo, hi]) = j.qlim().filter(|[lo, hi]| lo == hi) {
        let _ = write!(a, " qlim=\"{}\"", nums(&[lo, hi]));
    }
    a
}

fn movable(out: &mut String, name: &str, j: &Joint, parent: &str, child: &str, t: &DAffine3) {
    let kind = match (j.kind(), j.qlim()) {
        (JointType::Prismatic, _) => "prismatic",
        (JointType::Revolute, Some(_)) => "revolute",
        (JointType::Revolute, None) => "continuous",
    };
    let _ = writeln!(out, "  <joint name=\"{}\" type=\"{kind}\">", esc(name));
    let _ = writeln!(out, "    <parent link=\"{}\"/>\n    <child link=\"{}\"/>", esc(parent), esc(child));
    let _ = writeln!(out, "    {}\n    <axis xyz=\"0 0 1\"/>", origin(t));
    let range = match j.qlim() {
        Some([lo, hi]) if lo < hi => format!(" lower=\"{}\" upper=\"{}\"", num(lo), num(hi)),
        _ => String::new(),
    };
    let (effort, velocity) = (j.effort_limit().unwrap_or(0.0), j.velocity_limit().unwrap_or(0.0));
    if kind != "continuous" || j.effort_limit().is_some() || j.velocity_limit().is_some() {
        let _ = writeln!(out, "    <limit{range} effort=\"{}\" velocity=\"{}\"/>", num(effort), num(velocity));
    }
    let d = j.drive();
    if d.link_viscous != 0.0 || d.link_coulomb != [0.0, 0.0] {
        let _ = writeln!(
            out,
            "    <dynamics damping=\"{}\" friction=\"{}\"/>",
            num(d.link_viscous),
            num(d.link_coulomb[0])
        );
    }
    let ext = drive_attributes(j);
    if !ext.is_empty() {
        let _ = writeln!(out, "    <serialink:drive{ext}/>");
    }
    let _ = writeln!(out, "  </joint>");
}

/// The URDF of a DH robot (see [`Robot::to_urdf`]).
pub(crate) fn to_urdf(robot: &Robot) -> String {
    let conv = robot.convention();
    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- Written by serialink from a {} DH table. Links link0 … link{n} are the DH frames {{0}} … {{{n}}}{}; \
         base_link is the world frame of T = base·A1⋯An·tool, tool the end effector.\n     \
         <serialink:…> elements carry what URDF has no element for (rotors, gear ratios, motor-side \
         friction, gravity); other URDF loaders ignore them and read the rigid model and <dynamics>. -->",
        match conv {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        },
        match conv {
            Convention::Standard => ", axisK the frame {K-1} turned by joint K",
            Convention::Modified => "",
        },
        n = robot.dof(),
    );
    let _ = writeln!(out, "<robot name=\"{}\" xmlns:serialink=\"{SERIALINK_NS}\">", esc(robot.name()));
    let g = robot.gravity();
    if g != DVec3::new(0.0, 0.0, -9.81) || robot.rotor_model() != RotorModel::Reflected {
        let rotor = match robot.rotor_model() {
            RotorModel::Reflected => "reflected",
            RotorModel::Full => "full",
        };
        let _ = writeln!(out, "  <serialink:model gravity=\"{}\" rotor_model=\"{rotor}\"/>", nums(&g.to_array()));
    }
    let mut joint_names = HashSet::new();
    let names: Vec<String> = robot.joints().iter().map(|j| unique(&mut joint_names, j.name())).collect();
    link(&mut out, "base_link", None);
    link(&mut out, "link0", None);
    let base_joint = unique(&mut joint_names, "base_joint");
    fixed(&mut out, &base_joint, "base_link", "link0", robot.base());
    for (i, j) in robot.joints().iter().enumerate() {
        let (parent, this) = (format!("link{i}"), format!("link{}", i + 1));
        let (theta, d) = j.dh_variables(0.0);
        let constant = dh_transform(conv, j.a(), j.alpha(), d, theta);
        match conv {
            Convention::Modified => movable(&mut out, &names[i], j, &parent, &this, &constant),
            Convention::Standard => {
                let axis = format!("axis{}", i + 1);
                movable(&mut out, &names[i], j, &parent, &axis, &DAffine3::IDENTITY);
                link(&mut out, &axis, None);
                let f = unique(&mut joint_names, &format!("{this}_fixed"));
                fixed(&mut out, &f, &axis, &this, &constant);
            }
        }
        link(&mut out, &this, Some(j));
    }
    let tool_joint = unique(&mut joint_names, "tool_joint");
    fixed(&mut out, &tool_joint, &format!("link{}", robot.dof()), "tool", robot.tool());
    link(&mut out, "tool", None);
    let _ = writeln!(out, "</robot>");
    out
}
