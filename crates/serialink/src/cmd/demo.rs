//! `serialink demo [--out DIR] [--format png|svg|both] [--quick]`: every experiment of the seed
//! report, reproduced with figures (PNG and/or SVG; animations as GIF and/or self-playing SVG),
//! the CSV behind each figure, and `report.md` that embeds them with captions and numbers.
//!
//! * Question 2, the 20-link planar arm (`planar20`, 1 m links) drawing letters: target
//!   (x, y, φ) = (0, 10, −π/4) from q₀ = 0 with the seed's DLS preset; q_des picks the letter
//!   (R, C, S), and with the secondary goal off the arm draws a half-heart (images A–D).
//! * Question 2, the 3-link comparison (`planar3`): target (2, 2, π/2), q_des = (0, π/2, 0),
//!   q₀ = 0, secondary goal off (image E) and on (image F).
//! * Question 4, the 1-link and 3-link pendulums (`pendulum1`, `pendulum3`) falling from
//!   q₀ = 0 under gravity with zero torque until they rest hanging down at q₁ = −π/2; their
//!   linearisation (`rnea_dynamics::linearize`) at rest and upright, with the eigenvalues of A.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use dh_model::Robot;
use fdyn_sim::{Integrator, SimError, SimOptions, Simulator, Trajectory, ZeroTorque};
use ik_solver::{IkOptions, IkResult, IkSolver, Target, task_error, wrap_angle};
use linalg::MatRef;
use rnea_dynamics::{DerivativesWorkspace, DynamicsWorkspace, Motors, RneaOptions, gravity_torques, linearize};

use crate::cli::{DemoArgs, FigureFormats};
use crate::error::CliError;
use crate::figures::{
    TargetMark, error_text, ik_figure, ik_trajectory_csv, sweep, trajectory_panels, wrapped_panel, write_figure,
};
use crate::legend::Marker;
use crate::outfile::{prepare_fresh_dir, write_atomic};
use crate::output::{diag, ik_status_text};
use crate::plot::{self, Format, Panel, PlotResult, Series, animation_gif, animation_svg, color};

/// Collects the report while the experiments run.
struct Demo {
    out: PathBuf,
    md: String,
    files: Vec<String>,
    formats: FigureFormats,
}

impl Demo {
    fn write(&mut self, name: &str, contents: &str) -> Result<(), CliError> {
        write_atomic(&self.out.join(name), contents.as_bytes())?;
        self.files.push(name.to_string());
        Ok(())
    }

    fn png(&self) -> bool {
        matches!(self.formats, FigureFormats::Png | FigureFormats::Both)
    }

    fn svg(&self) -> bool {
        matches!(self.formats, FigureFormats::Svg | FigureFormats::Both)
    }

    /// Draws figure `stem` in every chosen format: `stem.png`, `stem.svg`.
    fn figure(&mut self, stem: &str, draw: impl Fn(Format) -> PlotResult<Vec<u8>>) -> Result<(), CliError> {
        let formats = [(self.png(), Format::Png), (self.svg(), Format::Svg)];
        for format in formats.into_iter().filter_map(|(on, f)| on.then_some(f)) {
            let name = format!("{stem}.{}", format.extension());
            write_figure(&self.out.join(&name), draw(format))?;
            self.files.push(name);
        }
        Ok(())
    }

    /// Writes animation `stem` in every chosen format: `stem.gif`, and `stem.svg` (SMIL).
    fn animation(
        &mut self,
        stem: &str,
        gif: impl FnOnce() -> PlotResult<Vec<u8>>,
        svg: impl FnOnce() -> String,
    ) -> Result<(), CliError> {
        if self.png() {
            let name = format!("{stem}.gif");
            write_figure(&self.out.join(&name), gif())?;
            self.files.push(name);
        }
        if self.svg() {
            self.write(&format!("{stem}.svg"), &svg())?;
        }
        Ok(())
    }

    /// Markdown showing figure `stem`: the PNG (with a link to the SVG where there is one), or
    /// the SVG. With `animation`, the GIF in place of the PNG.
    fn shows(&self, alt: &str, stem: &str, animation: bool) -> String {
        let bitmap = if animation { "gif" } else { "png" };
        match self.formats {
            FigureFormats::Png => format!("![{alt}]({stem}.{bitmap})"),
            FigureFormats::Svg => format!("![{alt}]({stem}.svg)"),
            FigureFormats::Both => format!("![{alt}]({stem}.{bitmap}) ([SVG]({stem}.svg))"),
        }
    }
}

/// One IK experiment of Question 2.
struct IkRun {
    key: &'static str,
    name: &'static str,
    image: &'static str,
    robot: Robot,
    target: (f64, f64, f64),
    q_des: Vec<f64>,
    secondary: bool,
    result: IkResult,
    rows: Vec<Vec<f64>>,
}

impl IkRun {
    fn solve(
        key: &'static str,
        name: &'static str,
        image: &'static str,
        robot: &Robot,
        target: (f64, f64, f64),
        q_des: Vec<f64>,
        secondary: bool,
    ) -> Result<Self, CliError> {
        let options = IkOptions::seed().with_secondary_goal(secondary).with_trajectory(true);
        let mut solver = IkSolver::new(robot, options).map_err(|e| CliError::algorithm("inverse kinematics", e))?;
        let q0 = vec![0.0; robot.dof()];
        let t = Target::planar(target.0, target.1, target.2);
        let result = solver
            .solve_with_secondary(robot, &t, &q0, &q_des)
            .map_err(|e| CliError::algorithm("inverse kinematics", e))?;
        let rows = result.trajectory.as_ref().map(|t| t.to_rows()).unwrap_or_else(|| vec![q0, result.q.clone()]);
        Ok(Self { key, name, image, robot: robot.clone(), target, q_des, secondary, result, rows })
    }

    fn distance_to(&self, q_des: &[f64]) -> f64 {
        self.result.q.iter().zip(q_des).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt()
    }

    fn target(&self) -> Target {
        Target::planar(self.target.0, self.target.1, self.target.2)
    }
}

fn fmt_q(q: &[f64]) -> String {
    let items: Vec<String> = q.iter().map(|v| format!("{v:.3}")).collect();
    format!("[{}]", items.join(", "))
}

/// How long the demo simulates: the full runs until the pendulums rest, or short runs for
/// tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Length {
    /// Long enough for both pendulums to come to rest (hundreds of simulated seconds).
    Full,
    /// A few simulated seconds per pendulum: every file, figure and table, but no rest.
    Quick,
}

/// Runs the command: every experiment, everything written into `--out`.
pub fn run(args: &DemoArgs) -> Result<(), CliError> {
    let length = if args.quick { Length::Quick } else { Length::Full };
    refuse_linked_folder(&args.out)?;
    prepare_fresh_dir(&args.out, args.force || holds_earlier_demo(&args.out))?;
    run_all(&args.out, length, args.format)
}

/// Refuses an `--out` folder that is a symbolic link (to a folder, or dangling), with or
/// without `--force`: the demo never writes through a link. The path is looked at without its
/// trailing slashes and `.` components, which would make the system follow the link.
///
/// # Errors
/// [`CliError::OutputPath`] naming the path as given.
fn refuse_linked_folder(dir: &Path) -> Result<(), CliError> {
    let named: PathBuf = dir.components().collect();
    if std::fs::symlink_metadata(&named).is_ok_and(|m| m.file_type().is_symlink()) {
        return Err(CliError::OutputPath {
            path: dir.display().to_string(),
            reason: "is a symbolic link; the demo never writes through a link: give the folder itself".into(),
        });
    }
    Ok(())
}

/// The first line of every `report.md` the demo writes.
const REPORT_HEADING: &str = "# serialink demo: the seed report's experiments";

/// Whether `dir` holds an earlier demo's output: a regular file `report.md` (not a link) that
/// starts with the demo's heading. Such a folder is rewritten without `--force`.
fn holds_earlier_demo(dir: &Path) -> bool {
    let report = dir.join("report.md");
    std::fs::symlink_metadata(&report).is_ok_and(|m| m.is_file())
        && std::fs::read(&report).is_ok_and(|b| b.starts_with(REPORT_HEADING.as_bytes()))
}

/// Runs every experiment and writes everything into `out`, figures in `formats`.
fn run_all(out: &Path, length: Length, formats: FigureFormats) -> Result<(), CliError> {
    let started = Instant::now();
    let mut demo = Demo { out: out.to_path_buf(), md: String::new(), files: Vec::new(), formats };
    let files = match formats {
        FigureFormats::Png => "a PNG (1600 px wide; animations are GIFs)",
        FigureFormats::Svg => "an SVG (animations are self-playing SVGs: open them in a browser)",
        FigureFormats::Both => {
            "a PNG (1600 px wide) and an SVG (animations: a GIF and a self-playing SVG that opens in a browser)"
        }
    };
    let _ = writeln!(
        demo.md,
        "{REPORT_HEADING}\n\n\
         Written by `serialink demo` (`cargo run --release -p serialink -- demo`). Every figure is {files} \
         next to this file, and every figure has the CSV it was drawn from. Units: m, rad, s, J.\n"
    );
    letters(&mut demo)?;
    diag(&format!("demo: inverse-kinematics experiments done ({:.1} s)", started.elapsed().as_secs_f64()));
    pendulums(&mut demo, length)?;
    diag(&format!("demo: pendulum simulations done ({:.1} s)", started.elapsed().as_secs_f64()));
    linearisation(&mut demo)?;
    let _ = writeln!(
        demo.md,
        "\n---\nFiles: {}.\n\nRun time of the demo: {:.1} s.",
        demo.files.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", "),
        started.elapsed().as_secs_f64()
    );
    let md = std::mem::take(&mut demo.md);
    write_atomic(&out.join("report.md"), md.as_bytes())?;
    diag(&format!(
        "demo: wrote {} files and report.md to {} in {:.1} s",
        demo.files.len(),
        out.display(),
        started.elapsed().as_secs_f64()
    ));
    Ok(())
}

fn arm_figure(demo: &mut Demo, run: &IkRun, file: &str, title: String) -> Result<(), CliError> {
    let r = &run.result;
    // enough digits to show the stop rule holds (0.4996 < 0.5, not "0.500")
    let error = error_text(&r.error, &IkOptions::seed().tolerance);
    let sub = if run.secondary {
        format!("{}; {error}; ‖q − q_des‖ = {:.3}", ik_status_text(r), run.distance_to(&run.q_des))
    } else {
        format!("{}; {error}; secondary goal off", ik_status_text(r))
    };
    let (x, y, phi) = run.target;
    let fig = ik_figure(&run.robot, &run.rows, &run.result.q, TargetMark::Planar(x, y, phi), title, sub)?;
    demo.figure(file, |format| plot::arm(&fig, 820, 760, format))?;
    let csv = ik_trajectory_csv(&run.robot, &run.rows, &run.target())?;
    demo.write(&format!("{file}.csv"), &csv)
}

/// Question 2: letters with the 20-link arm, and the 3-link secondary-goal comparison.
fn letters(demo: &mut Demo) -> Result<(), CliError> {
    let arm20 = Robot::builtin("planar20").map_err(CliError::Robot)?;
    let target = (0.0, 10.0, -FRAC_PI_4);
    let mut r_des = vec![0.0; 20];
    r_des[0] = FRAC_PI_2;
    r_des[11] = -FRAC_PI_2;
    let mut c_des = vec![0.0; 20];
    c_des[0] = PI;
    let s_des = vec![0.0; 20];
    let runs = [
        IkRun::solve("R", "letter R", "A", &arm20, target, r_des, true)?,
        IkRun::solve("C", "letter C", "B", &arm20, target, c_des, true)?,
        IkRun::solve("S", "letter S", "C", &arm20, target, s_des, true)?,
        IkRun::solve("half_heart", "half-heart", "D", &arm20, target, vec![0.0; 20], false)?,
    ];
    let half = &runs[3];

    let _ = writeln!(
        demo.md,
        "## Question 2: the 20-link arm draws letters (images A–D)\n\n\
         `planar20` (20 revolute links of 1 m in the x–y plane) starts stretched along x (q₀ = 0) and moves its \
         end effector to (x, y, φ) = (0, 10, −π/4) with the seed's damped least squares: \
         q̇ = J*·e + (I − J*·J)·(q_des − q), J* = Jᵀ(J·Jᵀ + k²I)⁻¹, k = 0.3, K = I, Δt = 0.05, stop at ‖e‖ < 0.5. \
         The secondary goal q_des shapes the arm into a letter; without it the arm draws a half-heart. \
         Each figure shows the final posture to scale (joints as circles, end effector red), faded intermediate \
         iterates, the start posture (dashed), the end-effector trail with one dot per iteration, and the target \
         with its direction φ.\n"
    );
    for run in &runs {
        let file = format!("ik_{}", run.key);
        let title = format!("Image {}: {} (planar20, target (0, 10, −π/4))", run.image, run.name);
        arm_figure(demo, run, &file, title)?;
    }
    let _ = writeln!(
        demo.md,
        "| image | drawing | q_des | iterations | final ‖e‖ | ‖q − q_des‖ (goal on) | ‖q − q_des‖ (goal off) | final q₁ (rad) |"
    );
    let _ = writeln!(demo.md, "|---|---|---|---|---|---|---|---|");
    for run in &runs {
        let q_des_text = match run.key {
            "R" => "[π/2; 0×10; −π/2; 0×8]",
            "C" => "[π; 0×19]",
            "S" => "[0; 0×19]",
            _ => "— (goal off)",
        };
        let (on, off) = if run.secondary {
            (format!("{:.3}", run.distance_to(&run.q_des)), format!("{:.3}", half.distance_to(&run.q_des)))
        } else {
            ("—".into(), "—".into())
        };
        let _ = writeln!(
            demo.md,
            "| {} | {} | {} | {} | {:.4} | {on} | {off} | {:.3} |",
            run.image, run.name, q_des_text, run.result.iterations, run.result.error.norm, run.result.q[0]
        );
    }
    let _ = writeln!(
        demo.md,
        "\nThe column “goal off” measures the half-heart's final configuration against the same q_des: \
         with the secondary goal on, the arm ends closer to q_des for every letter.\n"
    );
    for run in &runs {
        let _ = writeln!(
            demo.md,
            "{shows}\n\n*Image {img} — {name}: {status}, final error ‖e‖ = {e:.4}. \
             Data: [`ik_{key}.csv`](ik_{key}.csv) (one row per iterate: q, end-effector x, y, z, ‖e‖).*\n",
            shows = demo.shows(&format!("Image {}: {}", run.image, run.name), &format!("ik_{}", run.key), false),
            img = run.image,
            name = run.name,
            key = run.key,
            status = ik_status_text(&run.result),
            e = run.result.error.norm
        );
    }

    // the 3-link comparison
    let arm3 = Robot::builtin("planar3").map_err(CliError::Robot)?;
    let t3 = (2.0, 2.0, FRAC_PI_2);
    let q_des3 = vec![0.0, FRAC_PI_2, 0.0];
    let e = IkRun::solve("E", "secondary goal off", "E", &arm3, t3, q_des3.clone(), false)?;
    let f = IkRun::solve("F", "secondary goal on", "F", &arm3, t3, q_des3.clone(), true)?;
    arm_figure(demo, &e, "ik_E_secondary_off", "Image E: planar3, secondary goal off".into())?;
    arm_figure(demo, &f, "ik_F_secondary_on", "Image F: planar3, secondary goal on, q_des = (0, π/2, 0)".into())?;
    let (de, df) = (e.distance_to(&q_des3), f.distance_to(&q_des3));
    let _ = writeln!(
        demo.md,
        "## Question 2: the secondary goal on the 3-link arm (images E and F)\n\n\
         `planar3` (three 1 m links), target (x, y, φ) = (2, 2, π/2), q₀ = 0, q_des = (0, π/2, 0): \
         the first link along x, the second at 90° to it, the third straight on. \
         The exact pose is out of reach (the wrist would sit √5 m from the base, beyond the two inner links), \
         so both runs stop inside the seed's threshold ‖e‖ < 0.5, at slightly different end-effector poses.\n\n\
         | image | secondary goal | iterations | final ‖e‖ | final q (rad) | ‖q − q_des‖ |\n|---|---|---|---|---|---|\n\
         | E | off | {} | {:.4} | {} | {de:.3} |\n| F | on | {} | {:.4} | {} | {df:.3} |\n\n\
         With the goal on, the arm ends {:.2} rad closer to q_des (the seed reports about 0.8 against 1.4).\n\n\
         {} {}\n\n\
         *Images E (goal off) and F (goal on): final postures to scale with the iterates and the end-effector trail. \
         Data: [`ik_E_secondary_off.csv`](ik_E_secondary_off.csv), [`ik_F_secondary_on.csv`](ik_F_secondary_on.csv).*\n",
        e.result.iterations,
        e.result.error.norm,
        fmt_q(&e.result.q),
        f.result.iterations,
        f.result.error.norm,
        fmt_q(&f.result.q),
        de - df,
        demo.shows("Image E", "ik_E_secondary_off", false),
        demo.shows("Image F", "ik_F_secondary_on", false)
    );

    // convergence of all six runs: C and D nearly coincide, so every curve has its own dash
    // pattern and marker (markers on different iterations), and D is drawn dashed over a wider C
    let all: Vec<&IkRun> = runs.iter().chain([&e, &f]).collect();
    let mut series = Vec::new();
    let mut csv = String::from("iteration");
    let longest = all.iter().map(|r| r.rows.len()).max().unwrap_or(0);
    let mut errors = Vec::new();
    for (i, run) in all.iter().enumerate() {
        let sw = sweep(&run.robot, &run.rows)?;
        let target = run.target();
        let errs: Vec<f64> = sw.poses.iter().map(|t| task_error(&target, t).norm).collect();
        let s = Series::new(
            format!("{} ({})", run.image, run.name),
            errs.iter().enumerate().map(|(k, &v)| (k as f64, v)).collect(),
            color(i),
        );
        series.push(convergence_style(s, i));
        let _ = write!(csv, ",{}", run.key);
        errors.push(errs);
    }
    csv.push('\n');
    for k in 0..longest {
        let _ = write!(csv, "{k}");
        for errs in &errors {
            match errs.get(k) {
                Some(v) => {
                    let _ = write!(csv, ",{v}");
                }
                None => csv.push(','),
            }
        }
        csv.push('\n');
    }
    let mut panel = Panel::new("task error of every iterate", "iteration", "‖e‖ (m and rad)", series);
    panel.hlines.push((0.5, "stop rule: ‖e‖ < 0.5".into()));
    panel.log_y = true;
    let title = "Inverse kinematics: convergence (seed preset)";
    demo.figure("ik_convergence", |format| plot::chart(title, std::slice::from_ref(&panel), 900, 480, format))?;
    demo.write("ik_convergence.csv", &csv)?;
    let _ = writeln!(
        demo.md,
        "\n{}\n\n*Task error ‖e‖ of every iterate for images A–F; each run stops \
         at the first iterate below the threshold 0.5. Data: [`ik_convergence.csv`](ik_convergence.csv).*\n",
        demo.shows("IK convergence", "ik_convergence", false)
    );

    // animation of the letter R being drawn
    let sw = sweep(&runs[0].robot, &runs[0].rows)?;
    let frames: Vec<Vec<(f64, f64)>> = sw.chains.iter().map(|c| c.iter().map(|p| (p.x, p.y)).collect()).collect();
    let times: Vec<f64> = (0..frames.len()).map(|k| k as f64 * 0.05).collect();
    let title = "planar20 drawing the letter R (IK iterates, Δt = 0.05)";
    let axes = ("x (m)", "y (m)");
    // hold the letter for a second before the loop starts again
    demo.animation(
        "ik_R_animation",
        || animation_gif(title, &frames, &times, axes, 1.0),
        || {
            let (mut frames, mut times) = (frames.clone(), times.clone());
            if let (Some(f), Some(&t)) = (frames.last().cloned(), times.last()) {
                frames.push(f);
                times.push(t + 1.0);
            }
            animation_svg(title, &frames, &times, axes)
        },
    )?;
    let _ = writeln!(
        demo.md,
        "{}\n\n*Animation: the iterates of image A, one frame per iteration at the seed's Δt = 0.05 s, holding the \
         letter for a second. Data: [`ik_R.csv`](ik_R.csv).*\n",
        demo.shows("Animation of the letter R", "ik_R_animation", true)
    );
    Ok(())
}

/// The style of the `i`-th convergence curve: its own dash pattern and marker, the markers of
/// different curves on different iterations (curves C and D nearly coincide: D is drawn dashed
/// over a wider C).
fn convergence_style(s: Series, i: usize) -> Series {
    let s = s.with_marker(
        [Marker::Circle, Marker::Square, Marker::Triangle, Marker::HollowCircle, Marker::Diamond, Marker::HollowSquare]
            [i % 6],
        6,
        i,
    );
    match i % 6 {
        0 => s,
        1 => s.with_dash(8.0, 4.0),
        2 => s.with_width(4.0),
        3 => s.with_dash(6.0, 4.0),
        4 => s.with_dash(2.0, 3.0).with_width(2.5),
        _ => s.with_dash(14.0, 4.0),
    }
}

/// One pendulum run of Question 4.
struct PendulumRun {
    robot: Robot,
    traj: Trajectory,
    /// Time from which every joint velocity stays exactly 0 (stick–slip holds it), if any.
    rest_from: Option<f64>,
}

impl PendulumRun {
    /// Simulates from rest at q₀ = 0 with zero torque; a run that stops is reported with the
    /// simulator's own message.
    fn try_simulate(name: &str, opts: SimOptions) -> Result<Result<Self, SimError>, CliError> {
        let robot = Robot::builtin(name).map_err(CliError::Robot)?;
        let zeros = vec![0.0; robot.dof()];
        let run = Simulator::new(&robot, opts).and_then(|mut sim| sim.simulate(&zeros, &zeros, &mut ZeroTorque));
        let traj = match run {
            Ok(t) => t,
            Err(e) => return Ok(Err(e)),
        };
        let mut rest_from = None;
        for k in 0..traj.len() {
            if traj.qd(k).iter().all(|v| *v == 0.0) && k > 0 {
                rest_from.get_or_insert(traj.time(k));
            } else {
                rest_from = None;
            }
        }
        Ok(Ok(Self { robot, traj, rest_from }))
    }

    fn simulate(name: &str, opts: SimOptions) -> Result<Self, CliError> {
        Self::try_simulate(name, opts)?.map_err(|e| CliError::Simulation(format!("{name}: {e}")))
    }

    fn final_q(&self) -> &[f64] {
        self.traj.q(self.traj.last())
    }

    /// Final q with every angle wrapped to (−π, π].
    fn final_q_wrapped(&self) -> Vec<f64> {
        self.final_q().iter().map(|&v| wrap_angle(v)).collect()
    }

    /// Largest |g_i(q)| at the final configuration (N·m): below the Coulomb level 0.9 N·m the
    /// arm can rest there.
    fn holding_torque(&self) -> Result<f64, CliError> {
        let mut ws = DynamicsWorkspace::new(&self.robot);
        let g = gravity_torques(&self.robot, &mut ws, self.final_q(), Motors::Model)
            .map_err(|e| CliError::algorithm("dynamics", e))?;
        Ok(g.iter().fold(0.0f64, |m, v| m.max(v.abs())))
    }
}

/// Question 4: the 1-link and 3-link pendulums fall from q₀ = 0 and come to rest.
fn pendulums(demo: &mut Demo, length: Length) -> Result<(), CliError> {
    let (d1, d3) = match length {
        Length::Full => (300.0, 1000.0),
        Length::Quick => (8.0, 8.0),
    };
    let opts = |duration| SimOptions {
        integrator: Integrator::Rk4,
        dt: 0.002,
        duration,
        record_every: 10,
        ..SimOptions::default()
    };
    let runs = [PendulumRun::simulate("pendulum1", opts(d1))?, PendulumRun::simulate("pendulum3", opts(d3))?];
    let _ = writeln!(
        demo.md,
        "## Question 4: the pendulums fall and come to rest\n\n\
         `pendulum1` and `pendulum3`: links of L = 2 m, m = 5 kg, I = 10 kg·m² about the centre of mass at mid-link, \
         rotors I_m = 0.005 kg·m², m_m = 5 kg, k_r = 100 (Siciliano's full rotor model), viscous friction 0.05 N·m·s/rad \
         and Coulomb friction 0.9 N·m per joint, gravity (0, −9.81, 0) m/s². Both start horizontal and at rest \
         (q₀ = 0, q̇₀ = 0) with zero actuator torque and fall under gravity. Integration: RK4, Δt = 2 ms, \
         the fdyn-sim stick–slip model for Coulomb friction (a joint sticks when the torque on it stays inside \
         the Coulomb band), so the arm comes exactly to rest instead of chattering. An arm can rest wherever \
         the gravity torque at every joint is within the Coulomb level 0.9 N·m: that is the band around q₁ = −π/2.\n"
    );
    let _ = writeln!(
        demo.md,
        "| robot | simulated | at rest from | final q (rad) | final q wrapped to (−π, π] | q₁ + π/2 | max \\|g(q)\\| (N·m) | energy dissipated (J) | energy balance error (J) |"
    );
    let _ = writeln!(demo.md, "|---|---|---|---|---|---|---|---|---|");
    for run in &runs {
        let last = run.traj.last();
        let wrapped = run.final_q_wrapped();
        let balance = run.traj.total_energy(0) - (run.traj.total_energy(last) + run.traj.dissipated(last));
        let _ = writeln!(
            demo.md,
            "| {} | {} s | {} | {} | {} | {:+.2e} | {:.3} | {:.3} | {:.1e} |",
            run.robot.name(),
            run.traj.time(last),
            run.rest_from.map_or("not yet".to_string(), |t| format!("{t:.1} s")),
            fmt_q(run.final_q()),
            fmt_q(&wrapped),
            wrapped[0] + FRAC_PI_2,
            run.holding_torque()?,
            run.traj.dissipated(last),
            balance
        );
    }
    let _ = writeln!(
        demo.md,
        "\nThe energy balance error is the initial energy minus the final kinetic, potential and dissipated energy: \
         what the integrator lost or gained. A joint angle that ends a multiple of 2π away from 0 has swung over \
         the top on the way down.\n"
    );
    for run in &runs {
        let name = run.robot.name().to_string();
        let panels = trajectory_panels(&run.traj, &name);
        let [mut joints, energy] = <[_; 2]>::try_from(panels)
            .map_err(|_| CliError::Plot { path: name.clone(), message: "two panels expected".into() })?;
        let title = format!("{name}: zero torque from q₀ = 0 (RK4, Δt = 2 ms)");
        joints.hlines.push((-FRAC_PI_2, "−π/2 (hanging down)".into()));
        let joint_panels =
            if run.robot.dof() > 1 { vec![joints, wrapped_panel(&run.traj, &name)] } else { vec![joints] };
        demo.figure(&format!("{name}_joints"), |format| plot::chart(&title, &joint_panels, 960, 420, format))?;
        demo.figure(&format!("{name}_energy"), |format| {
            plot::chart(&title, std::slice::from_ref(&energy), 960, 460, format)
        })?;
        demo.write(&format!("{name}.csv"), &run.traj.to_csv_string())?;
        let _ = writeln!(
            demo.md,
            "{joints_md}\n\n*{name}: joint coordinates over time, falling from q₀ = 0 to rest \
             hanging down (q₁ = −π/2{straight}).{wrap} Data: [`{name}.csv`]({name}.csv) (the fdyn-sim trajectory columns \
             t, q, q̇, q̈, τ, kinetic, potential, dissipated).*\n\n\
             {energy_md}\n\n*{name}: kinetic, potential and dissipated energy; \
             kinetic + potential falls by what friction dissipates, and their sum with the dissipated energy \
             (black, dashed, drawn over the other curves) stays at the initial value. Data: [`{name}.csv`]({name}.csv).*\n",
            joints_md = demo.shows(&format!("{name} joint angles"), &format!("{name}_joints"), false),
            energy_md = demo.shows(&format!("{name} energy"), &format!("{name}_energy"), false),
            straight = if run.robot.dof() > 1 { ", the other joints straight" } else { "" },
            wrap = if run.robot.dof() > 1 {
                " The lower panel wraps the angles to (−π, π]: a joint that swung over the top several times ends a multiple of 2π from where it rests."
            } else {
                ""
            }
        );
    }

    // animation of the 3-link pendulum's first seconds, real time at 20 frames per second
    let p3 = &runs[1];
    let horizon = p3.traj.time(p3.traj.last()).min(30.0);
    let samples: Vec<usize> = {
        let mut v = Vec::new();
        let mut next = 0.0;
        for k in 0..p3.traj.len() {
            let t = p3.traj.time(k);
            if t > horizon + 1e-9 {
                break;
            }
            if t + 1e-9 >= next {
                v.push(k);
                next += 0.05;
            }
        }
        v
    };
    let rows: Vec<Vec<f64>> = samples.iter().map(|&k| p3.traj.q(k).to_vec()).collect();
    let sw = sweep(&p3.robot, &rows)?;
    let frames: Vec<Vec<(f64, f64)>> = sw.chains.iter().map(|c| c.iter().map(|p| (p.x, p.y)).collect()).collect();
    let times: Vec<f64> = samples.iter().map(|&k| p3.traj.time(k)).collect();
    let title = format!("pendulum3 falling from q₀ = 0: first {horizon:.0} s in real time");
    let axes = ("x (m)", "y (m)");
    // the GIF shows every other frame (10 per second): half the file, still smooth
    let (gif_frames, gif_times): (Vec<_>, Vec<_>) =
        frames.iter().cloned().zip(times.iter().copied()).step_by(2).unzip();
    demo.animation(
        "pendulum3_animation",
        || animation_gif(&title, &gif_frames, &gif_times, axes, 0.0),
        || animation_svg(&title, &frames, &times, axes),
    )?;
    let _ = writeln!(
        demo.md,
        "{}\n\n*Animation: pendulum3's first {horizon:.0} s, drawn to scale in real time \
         (the SVG at 20 frames per second of simulated time, the GIF at 10). Data: [`pendulum3.csv`](pendulum3.csv).*\n",
        demo.shows("pendulum3 animation", "pendulum3_animation", true)
    );

    // the seed's own integration step
    let mut seed_lines = String::new();
    for name in ["pendulum1", "pendulum3"] {
        let duration = match length {
            Length::Full => 200.0,
            Length::Quick => 20.0,
        };
        let line = match PendulumRun::try_simulate(name, SimOptions { record_every: 1, ..SimOptions::seed(duration) })?
        {
            Ok(run) => {
                let wrapped = run.final_q_wrapped();
                let rest = run.rest_from.map_or("still moving".to_string(), |t| format!("at rest from {t:.1} s"));
                format!("| {name} | {duration} s | stable, {rest}, final q wrapped {} |", fmt_q(&wrapped))
            }
            Err(e) => format!("| {name} | {duration} s | diverged: {e} |"),
        };
        let _ = writeln!(seed_lines, "{line}");
    }
    let _ = writeln!(
        demo.md,
        "### The seed's step: semi-implicit Euler with Δt = 0.5 s\n\n\
         The seed integrated with its semi-implicit Euler loop (q̇ first, then q with the new q̇) and Δt = 0.5 s. \
         The same runs here (forward dynamics from RNEA columns, the seed's method):\n\n\
         | robot | simulated | outcome |\n|---|---|---|\n{seed_lines}"
    );
    Ok(())
}

/// The eigenvalues of a dense square matrix (faer's real Schur decomposition) as (re, im),
/// sorted by real part, largest first, then by imaginary part.
///
/// # Errors
/// [`CliError::Algorithm`] if the iteration does not converge or a value is not finite.
pub fn eigenvalues(a: MatRef<'_>) -> Result<Vec<(f64, f64)>, CliError> {
    let values = a.eigenvalues().map_err(|e| CliError::algorithm("eigenvalues", format!("{e:?}")))?;
    // + 0.0 turns −0 into 0, so that ±0 sort as one value
    let mut v: Vec<(f64, f64)> = values.iter().map(|z| (z.re + 0.0, z.im + 0.0)).collect();
    if v.iter().any(|(re, im)| !re.is_finite() || !im.is_finite()) {
        return Err(CliError::algorithm("eigenvalues", "not a finite number"));
    }
    v.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.total_cmp(&y.1)));
    Ok(v)
}

/// An eigenvalue in the report: `-0.00038 ± 0.869i` style, one sign per conjugate pair.
fn fmt_eigenvalue((re, im): (f64, f64)) -> String {
    let re = if re.abs() < 5e-13 { 0.0 } else { re };
    if im.abs() < 5e-13 { format!("{re:.4}") } else { format!("{re:.2e} ± {:.4}i", im.abs()) }
}

/// The eigenvalues of A, conjugate pairs shown once (the member with im > 0).
fn eigen_text(values: &[(f64, f64)]) -> String {
    values.iter().filter(|(_, im)| *im > -5e-13).map(|&z| fmt_eigenvalue(z)).collect::<Vec<_>>().join(", ")
}

/// Linearises `robot` at q with q̇ = 0 and the holding torque τ = g(q) (an equilibrium; the
/// Coulomb friction's kink at q̇ = 0 taken one-sided, viscous friction only): the eigenvalues
/// of the state-space A (2n of them), largest real part first.
fn equilibrium_eigenvalues(robot: &Robot, q: &[f64]) -> Result<Vec<(f64, f64)>, CliError> {
    let mut dynamics = DynamicsWorkspace::new(robot);
    let tau = gravity_torques(robot, &mut dynamics, q, Motors::Model)
        .map_err(|e| CliError::algorithm("gravity torques", e))?
        .to_vec();
    let qd = vec![0.0; robot.dof()];
    let mut ws = DerivativesWorkspace::new(robot);
    let lin = linearize(robot, &mut ws, q, &qd, &tau, RneaOptions::FULL)
        .map_err(|e| CliError::algorithm("linearisation", e))?;
    eigenvalues(lin.a)
}

/// The pendulums of Question 4 linearised at rest (q₁ = −π/2) and upright (q₁ = +π/2), the
/// other joints straight: the eigenvalues of A in a table.
fn linearisation(demo: &mut Demo) -> Result<(), CliError> {
    let _ = writeln!(
        demo.md,
        "### Linearisation at rest and upright\n\n\
         `rnea_dynamics::linearize` gives ẋ ≈ A·δx + B·δτ for the state x = (q, q̇), from the analytic derivatives \
         of the forward dynamics, at q̇ = 0 with the holding torque τ = g(q) (zero at both points: the arm is \
         vertical). Hanging down every eigenvalue of A has a negative real part: the pendulum oscillates, \
         damped by the viscous friction; upright one eigenvalue is positive: it falls. At q̇ = 0 Coulomb \
         friction has no derivative (its torque jumps across q̇ = 0); the linearisation takes the one-sided \
         value, viscous friction only.\n\n\
         | robot | point | q (rad) | eigenvalues of A (1/s; a complex pair once, as re ± im·i) | max Re λ (1/s) | stable |\n\
         |---|---|---|---|---|---|"
    );
    for name in ["pendulum1", "pendulum3"] {
        let robot = Robot::builtin(name).map_err(|e| CliError::algorithm("demo", e))?;
        for (point, q1) in [("at rest", -FRAC_PI_2), ("upright", FRAC_PI_2)] {
            let mut q = vec![0.0; robot.dof()];
            q[0] = q1;
            let values = equilibrium_eigenvalues(&robot, &q)?;
            let max_re = values.first().map_or(0.0, |z| z.0);
            let _ = writeln!(
                demo.md,
                "| {name} | {point} | {} | {} | {max_re:+.3e} | {} |",
                fmt_q(&q),
                eigen_text(&values),
                if max_re < 0.0 { "yes" } else { "no" },
            );
        }
    }
    let _ = writeln!(demo.md);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use dh_model::{CoulombSpec, pendulum_spec};
    use linalg::Mat;

    fn close(a: (f64, f64), b: (f64, f64)) -> bool {
        (a.0 - b.0).abs() < 1e-10 && (a.1 - b.1).abs() < 1e-10
    }

    #[test]
    fn eigenvalues_of_matrices_solved_by_hand() {
        // λ² = 4: ±2; λ² + 2λ + 5 = 0: −1 ± 2i; a triangular matrix: its diagonal
        let a = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [4.0, 0.0]][i][j]);
        let v = eigenvalues(a.as_ref()).unwrap();
        assert!(close(v[0], (2.0, 0.0)) && close(v[1], (-2.0, 0.0)), "{v:?}");
        let a = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-5.0, -2.0]][i][j]);
        let v = eigenvalues(a.as_ref()).unwrap();
        assert!(close(v[0], (-1.0, -2.0)) && close(v[1], (-1.0, 2.0)), "{v:?}");
        assert_eq!(eigen_text(&v), "-1.00e0 ± 2.0000i");
        let a = Mat::from_fn(3, 3, |i, j| if j >= i { [3.0, -1.0, 0.5][i] + j as f64 } else { 0.0 });
        let v = eigenvalues(a.as_ref()).unwrap();
        assert!(close(v[0], (3.0, 0.0)) && close(v[1], (2.5, 0.0)) && close(v[2], (0.0, 0.0)), "{v:?}");
    }

    /// The 1-link pendulum without friction: I·q̈ = −m·g·l·cos q, so at q = ∓π/2
    /// λ = ±i·sqrt(m·g·l / I) hanging and ±sqrt(m·g·l / I) upright, with I = 10 + 5·1² (link
    /// about the joint) + 100²·0.005 (rotor) = 65 kg·m², m·g·l = 5·9.81·1.
    #[test]
    fn the_frictionless_pendulum_has_the_textbook_eigenvalues() {
        let mut spec = pendulum_spec(1);
        spec.joints[0].link_viscous = 0.0;
        spec.joints[0].link_coulomb = CoulombSpec::Symmetric(0.0);
        let robot = Robot::new(&spec).unwrap();
        let w = (5.0 * 9.81 / 65.0f64).sqrt();
        let up = equilibrium_eigenvalues(&robot, &[FRAC_PI_2]).unwrap();
        assert!(close(up[0], (w, 0.0)) && close(up[1], (-w, 0.0)), "{up:?} vs ±{w}");
        let down = equilibrium_eigenvalues(&robot, &[-FRAC_PI_2]).unwrap();
        // real parts ±0 up to rounding: in either order
        assert_eq!(down.len(), 2);
        assert!(down.iter().any(|&z| close(z, (0.0, -w))) && down.iter().any(|&z| close(z, (0.0, w))), "{down:?}");
        // with the seed's viscous friction 0.05 N·m·s/rad: λ² + (0.05/65)·λ + w² = 0
        let robot = Robot::builtin("pendulum1").unwrap();
        let c = 0.05 / 65.0;
        let im = (w * w - c * c / 4.0).sqrt();
        let down = equilibrium_eigenvalues(&robot, &[-FRAC_PI_2]).unwrap();
        assert!(close(down[0], (-c / 2.0, -im)) && close(down[1], (-c / 2.0, im)), "{down:?}");
        let up = equilibrium_eigenvalues(&robot, &[FRAC_PI_2]).unwrap();
        let r = (w * w + c * c / 4.0).sqrt();
        assert!(close(up[0], (-c / 2.0 + r, 0.0)) && close(up[1], (-c / 2.0 - r, 0.0)), "{up:?}");
    }
}
