//! The figures of the commands and of the demo, and the CSV behind them, built from robots,
//! IK iterates and simulation trajectories on top of the drawing primitives of
//! [`super::chart`] and [`super::arm`]. `ik` and `demo` draw IK runs with [`ik_figure`] and write their iterates
//! with [`ik_trajectory_csv`]; `simulate` and `demo` chart trajectories with
//! [`trajectory_panels`] and [`wrapped_panel`]. Every figure file is written by
//! [`write_figure`], and subtitles print errors with [`error_text`].

use std::fmt::Write as _;
use std::path::Path;

use dh_model::Robot;
use fdyn_sim::Trajectory;
use ik_solver::{Target, TaskError, Tolerance, task_error, wrap_angle};
use kinematics::{KinematicsWorkspace, forward_kinematics};
use linalg::{DAffine3, DVec3};
use plotters::style::RGBColor;

use super::arm::{ArmFigure, Posture};
use super::chart::{Panel, Series};
use super::style::{PlotResult, color};
use crate::error::CliError;
use crate::outfile::write_atomic;

/// Writes the bytes of a figure (SVG, PNG or GIF) to `path`, or reports the drawing error of
/// `figure` naming the path. Every figure file goes through here.
pub fn write_figure(path: &Path, figure: PlotResult<Vec<u8>>) -> Result<(), CliError> {
    let bytes = figure.map_err(|message| CliError::Plot { path: path.display().to_string(), message })?;
    write_atomic(path, &bytes)
}

/// `value` with enough digits that it compares with `limit` as the value itself does: at least
/// three significant digits, more while rounding would cross the limit (0.4996 against 0.5
/// prints `0.4996`, not `0.500`). Fixed notation from 1e-3 to 1e4, exponent form outside.
#[must_use]
pub fn digits_against(value: f64, limit: f64) -> String {
    if !value.is_finite() || value == 0.0 {
        return format!("{value}");
    }
    let exponent = value.abs() >= 1e4 || value.abs() < 1e-3;
    let magnitude = value.abs().log10().floor() as i32;
    let text = |significant: i32| {
        if exponent {
            format!("{:.*e}", (significant - 1) as usize, value)
        } else {
            format!("{:.*}", (significant - 1 - magnitude).max(0) as usize, value)
        }
    };
    for significant in 3..=17 {
        let s = text(significant);
        let shown: f64 = s.parse().unwrap_or(value);
        if (shown < limit) == (value < limit) {
            return s;
        }
    }
    text(17)
}

/// A limit as a short number: `0.5`, `1e-9`.
fn limit_text(limit: f64) -> String {
    if limit != 0.0 && (limit.abs() < 1e-3 || limit.abs() >= 1e4) { format!("{limit:e}") } else { format!("{limit}") }
}

/// The task error against the stop rule, e.g. `‖e‖ = 0.4996 < 0.5` or `‖e‖ = 0.71 ≥ 0.5`;
/// for separate tolerances the position (m) and orientation (rad) errors against theirs. Every
/// number is printed with enough digits to show on which side of its limit it lies.
#[must_use]
pub fn error_text(error: &TaskError, tolerance: &Tolerance) -> String {
    let against = |what: &str, value: f64, limit: f64, unit: &str| {
        let rel = if value < limit { "<" } else { "≥" };
        format!("{what} = {}{unit} {rel} {}{unit}", digits_against(value, limit), limit_text(limit))
    };
    match *tolerance {
        Tolerance::ErrorNorm(t) => against("‖e‖", error.norm, t, ""),
        Tolerance::Separate { position, orientation } => format!(
            "{}, {}",
            against("position error", error.position, position, " m"),
            against("orientation error", error.orientation, orientation, " rad")
        ),
    }
}

/// World positions of the chain at `q`: base, every frame origin {1}..{n}, and the tool origin
/// when the tool transform moves it. Repeated points (zero-length links) are kept: the
/// chain is drawn as it is.
pub fn chain_points(robot: &Robot, ws: &mut KinematicsWorkspace, q: &[f64]) -> Result<Vec<DVec3>, CliError> {
    let ee = *forward_kinematics(robot, ws, q).map_err(|e| CliError::algorithm("forward kinematics", e))?;
    let mut pts: Vec<DVec3> = ws.frames().iter().map(|f| f.translation).collect();
    if robot.tool().translation != DVec3::ZERO {
        pts.push(ee.translation);
    }
    Ok(pts)
}

/// Which two world axes a figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Projection {
    /// Index (0 = x, 1 = y, 2 = z) of the horizontal axis.
    pub h: usize,
    /// Index of the vertical axis.
    pub v: usize,
}

impl Projection {
    /// The x–y plane (planar arms).
    pub const XY: Self = Self { h: 0, v: 1 };

    /// The plane of the two axes along which `points` spread most (x–y for a planar arm that
    /// moves in that plane; x–z, y–z … for a spatial arm).
    pub fn best(points: impl Iterator<Item = DVec3>) -> Self {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for p in points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let spread = (hi - lo).to_array();
        let mut axes = [0usize, 1, 2];
        axes.sort_by(|&a, &b| spread[b].total_cmp(&spread[a]));
        let (a, b) = (axes[0].min(axes[1]), axes[0].max(axes[1]));
        if spread[2] <= 1e-9 * (1.0 + spread[0] + spread[1]) { Self::XY } else { Self { h: a, v: b } }
    }

    /// The 2-D coordinates of a point.
    pub fn apply(self, p: DVec3) -> (f64, f64) {
        let a = p.to_array();
        (a[self.h], a[self.v])
    }

    /// Axis labels with units.
    pub fn labels(self) -> (String, String) {
        let n = ["x", "y", "z"];
        (format!("{} (m)", n[self.h]), format!("{} (m)", n[self.v]))
    }

    /// Angle of a direction in the plane (rad), for the x–y plane φ about z.
    pub fn angle(self, d: DVec3) -> f64 {
        let (x, y) = self.apply(d);
        y.atan2(x)
    }
}

/// The chain and end-effector pose of every iterate.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Chain points of each iterate.
    pub chains: Vec<Vec<DVec3>>,
    /// End-effector pose of each iterate.
    pub poses: Vec<DAffine3>,
}

/// FK of every row of `rows`.
pub fn sweep(robot: &Robot, rows: &[Vec<f64>]) -> Result<Sweep, CliError> {
    let mut ws = KinematicsWorkspace::new(robot);
    let mut chains = Vec::with_capacity(rows.len());
    let mut poses = Vec::with_capacity(rows.len());
    for q in rows {
        chains.push(chain_points(robot, &mut ws, q)?);
        poses.push(*ws.end_effector());
    }
    Ok(Sweep { chains, poses })
}

/// What the IK figure marks as the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TargetMark {
    /// A planar target (x, y, φ).
    Planar(f64, f64, f64),
    /// A target position (m), world frame.
    Point(DVec3),
}

/// The IK figure: the solution `q` to scale, faded iterates, end-effector trail and target.
/// `rows` are the iterates (the start first); `q` is the returned solution, which is the best
/// iterate and need not be the last one.
pub fn ik_figure(
    robot: &Robot,
    rows: &[Vec<f64>],
    q: &[f64],
    target: TargetMark,
    title: String,
    subtitle: String,
) -> Result<ArmFigure, CliError> {
    let sw = sweep(robot, rows)?;
    let solution = sweep(robot, &[q.to_vec()])?;
    let proj = match target {
        TargetMark::Planar(..) => Projection::XY,
        TargetMark::Point(_) => Projection::best(sw.chains.iter().flatten().copied()),
    };
    let to2d = |c: &Vec<DVec3>| Posture { points: c.iter().map(|&p| proj.apply(p)).collect() };
    let last = sw.chains.len().saturating_sub(1);
    let every = (last / 12).max(1);
    let ghosts: Vec<Posture> = (1..last).filter(|i| i % every == 0).map(|i| to2d(&sw.chains[i])).collect();
    let ghost_label =
        if every == 1 { "every iterate".to_string() } else { format!("every {} iterate", ordinal(every)) };
    let target = Some(match target {
        TargetMark::Planar(x, y, phi) => (x, y, Some(phi)),
        TargetMark::Point(p) => {
            let (x, y) = proj.apply(p);
            (x, y, None)
        }
    });
    let final_angle = solution.poses.first().map(|t| proj.angle(t.matrix3.x_axis));
    let title = if proj == Projection::XY || matches!(target, Some((_, _, Some(_)))) {
        title
    } else {
        let (h, v) = proj.labels();
        format!("{title} (projection onto the {}–{} plane)", &h[..1], &v[..1])
    };
    Ok(ArmFigure {
        title,
        subtitle,
        axis_labels: proj.labels(),
        posture: to2d(&solution.chains[0]),
        start: sw.chains.first().filter(|_| last > 0).map(to2d),
        ghosts,
        ghost_label,
        trail: sw.poses.iter().map(|t| proj.apply(t.translation)).collect(),
        target,
        final_angle: matches!(target, Some((_, _, Some(_)))).then_some(final_angle).flatten(),
    })
}

/// The IK iterates `rows` as CSV: `iteration,q1..qn,x,y,z,error` (end-effector position in m,
/// task error ‖e‖ as the solver measures it, [`task_error`]).
pub fn ik_trajectory_csv(robot: &Robot, rows: &[Vec<f64>], target: &Target) -> Result<String, CliError> {
    let sw = sweep(robot, rows)?;
    let n = robot.dof();
    let mut s = String::from("iteration");
    for i in 1..=n {
        let _ = write!(s, ",q{i}");
    }
    s.push_str(",x,y,z,error\n");
    for (k, (q, t)) in rows.iter().zip(&sw.poses).enumerate() {
        let _ = write!(s, "{k}");
        for v in q {
            let _ = write!(s, ",{v}");
        }
        let p = t.translation;
        let _ = writeln!(s, ",{},{},{},{}", p.x, p.y, p.z, task_error(target, t).norm);
    }
    Ok(s)
}

/// Sample indices for drawing: at most about `max` of them, first and last included.
fn thin(len: usize, max: usize) -> Vec<usize> {
    let stride = len.div_ceil(max.max(1)).max(1);
    let mut v: Vec<usize> = (0..len).step_by(stride).collect();
    if len > 0 && v.last() != Some(&(len - 1)) {
        v.push(len - 1);
    }
    v
}

/// The colour of the total energy's curve: black, which no other energy curve uses.
const TOTAL_ENERGY_COLOR: RGBColor = RGBColor(0, 0, 0);

/// Joint angles and energies over time: panels `[joints, energy]`.
pub fn trajectory_panels(traj: &Trajectory, name: &str) -> Vec<Panel> {
    let n = traj.dof();
    let ks = thin(traj.len(), 4000);
    let curve = |f: &dyn Fn(usize) -> f64| ks.iter().map(|&k| (traj.time(k), f(k))).collect::<Vec<_>>();
    let joints: Vec<Series> =
        (0..n).map(|i| Series::new(format!("q{}", i + 1), curve(&|k| traj.q(k)[i]), color(i))).collect();
    let e0 = traj.total_energy(0);
    let energies = vec![
        Series::new("kinetic", curve(&|k| traj.kinetic(k)), color(0)),
        Series::new("potential", curve(&|k| traj.potential(k)), color(1)),
        Series::new("dissipated by friction", curve(&|k| traj.dissipated(k)), color(3)),
        Series::new("kinetic + potential", curve(&|k| traj.total_energy(k)), color(2)),
        // last, so drawn over the others, and black and wider than them: it runs along the
        // kinetic curve wherever the arm is at rest with the total at 0 J (a pendulum that
        // starts at rest from the horizontal)
        Series::new(
            "total: kinetic + potential + dissipated − work",
            curve(&|k| traj.total_energy(k) + traj.dissipated(k) - traj.actuator_work(k)),
            TOTAL_ENERGY_COLOR,
        )
        .dashed()
        .with_width(3.0),
    ];
    vec![
        Panel::new(format!("{name}: joint coordinates"), "t (s)", "q (rad or m)", joints),
        Panel::new(format!("{name}: energy (initial total {e0:.3} J)"), "t (s)", "energy (J)", energies),
    ]
}

/// Revolute joint angles wrapped to (−π, π] over time, each curve split where it wraps (no
/// vertical jumps), with the hanging-down reference −π/2.
pub fn wrapped_panel(traj: &Trajectory, name: &str) -> Panel {
    let ks = thin(traj.len(), 4000);
    let mut series = Vec::new();
    for i in 0..traj.dof() {
        let mut piece: Vec<(f64, f64)> = Vec::new();
        let mut first = true;
        for &k in &ks {
            let v = wrap_angle(traj.q(k)[i]);
            if let Some(&(_, prev)) = piece.last()
                && (v - prev).abs() > std::f64::consts::PI
            {
                let label = if first { format!("q{}", i + 1) } else { String::new() };
                series.push(Series::new(label, std::mem::take(&mut piece), color(i)));
                first = false;
            }
            piece.push((traj.time(k), v));
        }
        let label = if first { format!("q{}", i + 1) } else { String::new() };
        series.push(Series::new(label, piece, color(i)));
    }
    let mut p = Panel::new(format!("{name}: joint angles wrapped to (−π, π]"), "t (s)", "q (rad)", series);
    p.hlines.push((-std::f64::consts::FRAC_PI_2, "−π/2 (hanging down)".into()));
    p
}

fn ordinal(k: usize) -> String {
    match k {
        1 => "1st".into(),
        2 => "2nd".into(),
        3 => "3rd".into(),
        k => format!("{k}th"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_arm_projects_onto_xy() {
        let robot = Robot::builtin("planar3").unwrap();
        let sw = sweep(&robot, &[vec![0.0, 0.5, 0.5], vec![1.0, 0.0, 0.0]]).unwrap();
        assert_eq!(sw.chains[0].len(), 4);
        assert!((sw.chains[1][3] - DVec3::new(3.0 * 1f64.cos(), 3.0 * 1f64.sin(), 0.0)).length() < 1e-12);
        assert_eq!(Projection::best(sw.chains.iter().flatten().copied()), Projection::XY);
    }

    #[test]
    fn iterate_csv_error_is_the_solvers_norm() {
        // a 6-D pose mixes position and orientation rows: the column must be the solver's own ‖e‖
        let robot = Robot::builtin("panda").unwrap();
        let goal = kinematics::end_effector_pose(&robot, &[0.3, -0.8, 0.6, -2.0, 0.9, 1.4, 0.2]).unwrap();
        let target = Target::pose(goal);
        let options = ik_solver::IkOptions::seed().with_trajectory(true);
        let r = ik_solver::IkSolver::new(&robot, options).unwrap().solve(&robot, &target, &[0.0; 7]).unwrap();
        let rows = r.trajectory.as_ref().unwrap().to_rows();
        assert_eq!(rows.last(), Some(&r.q));
        let csv = ik_trajectory_csv(&robot, &rows, &target).unwrap();
        assert_eq!(csv.lines().count(), rows.len() + 1);
        let last: f64 = csv.lines().last().unwrap().rsplit(',').next().unwrap().parse().unwrap();
        assert_eq!(last, r.error.norm);
    }

    #[test]
    fn error_text_shows_which_side_of_the_stop_rule_it_is() {
        // image E: 0.4996 rounds to 0.500 at three digits, which reads as a failed rule
        assert_eq!(digits_against(0.499_6, 0.5), "0.4996");
        assert_eq!(digits_against(0.486_564_9, 0.5), "0.487");
        assert_eq!(digits_against(0.499_999_97, 0.5), "0.49999997");
        assert_eq!(digits_against(0.5, 0.5), "0.500");
        assert_eq!(digits_against(0.500_04, 0.5), "0.500");
        assert_eq!(digits_against(9.999_6e-10, 1e-9), "9.9996e-10");
        assert_eq!(digits_against(123_456.0, 0.5), "1.23e5");
        assert_eq!(digits_against(0.0, 0.5), "0");
        for v in [0.499_6, 0.499_999, 0.5, 0.500_001, 0.123, 1e-7, 4.999_999_9e-10] {
            for limit in [0.5, 1e-9, 0.123] {
                let shown: f64 = digits_against(v, limit).parse().unwrap();
                assert_eq!(shown < limit, v < limit, "{v} against {limit}");
            }
        }
        let e = TaskError { norm: 0.499_6, position: 0.3, orientation: 0.39 };
        assert_eq!(error_text(&e, &Tolerance::ErrorNorm(0.5)), "‖e‖ = 0.4996 < 0.5");
        let e = TaskError { norm: 1.0, position: 2e-10, orientation: 1.5e-9 };
        assert_eq!(
            error_text(&e, &Tolerance::Separate { position: 1e-9, orientation: 1e-9 }),
            "position error = 2.00e-10 m < 1e-9 m, orientation error = 1.50e-9 rad ≥ 1e-9 rad"
        );
    }

    #[test]
    fn the_total_energy_is_drawn_over_the_kinetic_curve_in_a_style_of_its_own() {
        // pendulum1 from the horizontal at rest: the total stays at 0 J, where the kinetic
        // curve starts (and ends, at rest)
        let robot = Robot::builtin("pendulum1").unwrap();
        let options = fdyn_sim::SimOptions { duration: 1.0, dt: 0.01, ..fdyn_sim::SimOptions::default() };
        let traj = fdyn_sim::Simulator::new(&robot, options)
            .unwrap()
            .simulate(&[0.0], &[0.0], &mut fdyn_sim::ZeroTorque)
            .unwrap();
        let energy = trajectory_panels(&traj, "pendulum1").remove(1);
        let (total, others) = energy.series.split_last().unwrap();
        assert!(total.label.starts_with("total"), "{}", total.label);
        assert!(total.dash.is_some(), "dashed");
        for s in others {
            assert_ne!(s.color, total.color, "{} has the total's colour", s.label);
            assert!(total.width > s.width, "the total is no wider than {}", s.label);
        }
        assert!(total.points.iter().all(|p| p.1.abs() < 1e-6), "the total stays at 0 J");
        // in the SVG the total's first stroke comes after the first stroke of every other curve
        let svg = String::from_utf8(
            crate::figures::chart::chart(
                "e",
                std::slice::from_ref(&energy),
                900,
                400,
                crate::figures::style::Format::Svg,
            )
            .unwrap(),
        )
        .unwrap();
        let first = |c: RGBColor, w: f64| {
            let style = format!(r##"stroke="#{:02X}{:02X}{:02X}" stroke-width="{w}""##, c.0, c.1, c.2);
            svg.find(&style).unwrap_or_else(|| panic!("no `{style}` in the SVG"))
        };
        let at = first(total.color, total.width);
        for s in others {
            assert!(first(s.color, s.width) < at, "{} is drawn over the total", s.label);
        }
    }

    #[test]
    fn spatial_arm_picks_its_widest_plane() {
        let p = Projection::best([DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.01, 2.0)].into_iter());
        assert_eq!(p, Projection { h: 0, v: 2 });
        assert_eq!(p.labels().1, "z (m)");
    }
}
