//! `serialink info ROBOT`: the DH table, base and tool, joint limits, link inertias, drives and
//! load-time warnings; for a URDF also the chain and which links were merged or locked.

use std::fmt::Write as _;

use dh_model::{Convention, JointType, Robot, RotorModel, UrdfReport};
use linalg::DAffine3;

use crate::args::load_robot_with;
use crate::cli::InfoArgs;
use crate::error::CliError;
use crate::output::{emit, matrix_text, robot_line, transform_rows};

/// Runs the command.
pub fn run(args: &InfoArgs) -> Result<(), CliError> {
    let loaded = load_robot_with(&args.robot.robot, &args.robot.urdf)?;
    let mut text = describe(&loaded.robot);
    if let Some(report) = &loaded.urdf {
        text.push_str(&urdf_section(report));
    }
    emit(&text)
}

/// What a URDF load did: the chain, the URDF joints behind the DH joints, the fixed joints
/// merged, the joints locked off the chain, and which links ride on which DH link.
pub fn urdf_section(r: &UrdfReport) -> String {
    let esc = |x: &str| crate::output::escape_control(x, false).into_owned();
    let list = |v: &[String]| {
        if v.is_empty() { "none".to_string() } else { v.iter().map(|x| esc(x)).collect::<Vec<_>>().join(", ") }
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nURDF chain: root link `{}` (frame of T and gravity) → tip link `{}` (the tool frame)",
        esc(&r.root),
        esc(&r.tip)
    );
    let _ = writeln!(s, "  DH joints 1..{}: {}", r.joints.len(), list(&r.joints));
    let _ = writeln!(s, "  merged (fixed joints on the chain): {}", list(&r.merged_fixed_joints));
    let _ = writeln!(s, "  locked at q = 0 (movable joints off the chain): {}", list(&r.locked_joints));
    let _ = writeln!(s, "  links by the DH link they ride on:");
    let fixed: Vec<String> = r.links.iter().filter(|(_, b)| b.is_none()).map(|(l, _)| l.clone()).collect();
    if !fixed.is_empty() {
        let _ = writeln!(s, "    base (fixed to the root): {}", list(&fixed));
    }
    for k in 0..r.joints.len() {
        let on: Vec<String> = r.links.iter().filter(|(_, b)| *b == Some(k)).map(|(l, _)| l.clone()).collect();
        let _ = writeln!(s, "    link {}: {}", k + 1, list(&on));
    }
    if !r.ignored_links.is_empty() {
        let _ = writeln!(s, "  ignored (not below the root): {}", list(&r.ignored_links));
    }
    if !r.warnings.is_empty() {
        let _ = writeln!(s, "  warnings:");
        for w in &r.warnings {
            let _ = writeln!(s, "    {}", esc(&w.to_string()));
        }
    }
    s
}

/// A short form of a number: at most 6 decimals, trailing zeros dropped, tiny values in
/// scientific notation.
fn short(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if x.abs() < 1e-3 || x.abs() >= 1e6 {
        return format!("{x:.3e}");
    }
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// Right-aligned table with a header row.
fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &mut dyn Iterator<Item = String>| {
        let mut s = String::from(" ");
        for (c, w) in cells.zip(&width) {
            let pad = w.saturating_sub(c.chars().count());
            let _ = write!(s, " {}{}", " ".repeat(pad), c);
        }
        s.push('\n');
        s
    };
    let mut out = line(&mut header.iter().map(|h| h.to_string()));
    for r in rows {
        out.push_str(&line(&mut r.iter().cloned()));
    }
    out
}

fn transform_line(name: &str, t: &DAffine3) -> String {
    if *t == DAffine3::IDENTITY {
        format!("{name}: identity\n")
    } else {
        format!("{name}:\n{}", matrix_text(&transform_rows(t), None, 2))
    }
}

/// The whole description.
pub fn describe(robot: &Robot) -> String {
    let mut s = String::new();
    let conv = match robot.convention() {
        Convention::Standard => "standard DH: A_i = Rz(theta)·Tz(d)·Tx(a)·Rx(alpha)",
        Convention::Modified => "modified DH (Craig): A_i = Tx(a)·Rx(alpha)·Rz(theta)·Tz(d)",
    };
    let rotor = match robot.rotor_model() {
        RotorModel::Reflected => "reflected (G²·Jm on the diagonal)",
        RotorModel::Full => "full (Siciliano: rotor spin coupled with link i−1)",
    };
    let g = robot.gravity();
    let _ = writeln!(s, "{}", robot_line(robot));
    let _ = writeln!(s, "convention: {conv}");
    let _ = writeln!(s, "rotor model: {rotor}");
    let _ = writeln!(s, "gravity: [{}, {}, {}] m/s²", short(g.x), short(g.y), short(g.z));
    s.push_str(&transform_line("base", robot.base()));
    s.push_str(&transform_line("tool", robot.tool()));

    let _ = writeln!(s, "\nDH table (m, rad; `q` marks the joint variable, offset is added to it):");
    let rows: Vec<Vec<String>> = robot
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let (theta, d) = match j.kind() {
                JointType::Revolute => ("q".to_string(), short(j.d())),
                JointType::Prismatic => (short(j.theta()), "q".to_string()),
            };
            let qlim = j.qlim().map_or("none".to_string(), |[lo, hi]| format!("[{}, {}]", short(lo), short(hi)));
            let kind = if j.is_revolute() { "revolute" } else { "prismatic" };
            vec![
                (i + 1).to_string(),
                crate::output::escape_control(j.name(), false).into_owned(),
                kind.into(),
                short(j.a()),
                short(j.alpha()),
                d,
                theta,
                short(j.offset()),
                qlim,
            ]
        })
        .collect();
    s.push_str(&table(&["j", "name", "type", "a", "alpha", "d", "theta", "offset", "qlim"], &rows));

    if robot.joints().iter().any(|j| j.velocity_limit().is_some() || j.effort_limit().is_some()) {
        let _ = writeln!(s, "\njoint limits (velocity rad/s or m/s, effort N·m or N; `none`: not given):");
        let rows: Vec<Vec<String>> = robot
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let opt = |v: Option<f64>| v.map_or("none".to_string(), short);
                vec![(i + 1).to_string(), opt(j.velocity_limit()), opt(j.effort_limit())]
            })
            .collect();
        s.push_str(&table(&["j", "velocity", "effort"], &rows));
    }

    let _ = writeln!(s, "\nlinks (kg, m, kg·m²; com in frame {{i}}, inertia about the com):");
    let rows: Vec<Vec<String>> = robot
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let l = j.link();
            let m = l.inertia;
            vec![
                (i + 1).to_string(),
                short(l.mass),
                short(l.com.x),
                short(l.com.y),
                short(l.com.z),
                short(m.x_axis.x),
                short(m.y_axis.y),
                short(m.z_axis.z),
                short(m.y_axis.x),
                short(m.z_axis.x),
                short(m.z_axis.y),
            ]
        })
        .collect();
    s.push_str(&table(&["j", "mass", "com_x", "com_y", "com_z", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"], &rows));

    let _ = writeln!(s, "\ndrives (Jm, B, Tc motor side; B_link, Tc_link link side; link-side totals last):");
    let rows: Vec<Vec<String>> = robot
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let d = j.drive();
            let [cp, cn] = j.coulomb_link_side();
            vec![
                (i + 1).to_string(),
                short(d.motor_inertia),
                short(d.motor_mass),
                short(d.gear_ratio),
                short(d.viscous),
                short(d.coulomb[0]),
                short(d.coulomb[1]),
                short(d.link_viscous),
                short(d.link_coulomb[0]),
                short(d.link_coulomb[1]),
                short(j.reflected_inertia()),
                short(j.viscous_link_side()),
                format!("[{}, {}]", short(cp), short(cn)),
            ]
        })
        .collect();
    s.push_str(&table(
        &["j", "Jm", "m_m", "G", "B", "Tc+", "Tc-", "B_link", "Tc+_link", "Tc-_link", "G²Jm", "B_total", "Tc_total"],
        &rows,
    ));

    let _ = writeln!(s, "\nwarnings:");
    if robot.warnings().is_empty() {
        let _ = writeln!(s, "  none");
    }
    for w in robot.warnings() {
        let _ = writeln!(s, "  {}", crate::output::escape_control(&w.to_string(), false));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers() {
        assert_eq!(short(0.6718299999999999), "0.67183");
        assert_eq!(short(-62.6111), "-62.6111");
        assert_eq!(short(0.0002), "2.000e-4");
        assert_eq!(short(1.0), "1");
        assert_eq!(short(0.0), "0");
    }

    #[test]
    fn puma_has_its_warnings_and_rows() {
        let text = describe(&Robot::builtin("puma560").unwrap());
        assert!(text.contains("robot: puma560 (6 joints)"));
        assert_eq!(text.matches("triangle inequality").count(), 2);
        assert!(text.contains("-62.6111"));
    }
}
