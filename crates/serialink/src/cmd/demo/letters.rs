//! Question 2: the 20-link arm drawing letters (images A–D), the 3-link secondary-goal
//! comparison (images E and F), the convergence of all six runs and the animation of the
//! letter R.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::fmt::Write as _;

use dh_model::Robot;
use ik_solver::{IkOptions, IkResult, IkSolver, Target, task_error};

use super::report::{Demo, fmt_q};
use crate::error::CliError;
use crate::figures::{
    self, Marker, Panel, Series, TargetMark, animation_gif, animation_svg, color, error_text, ik_figure,
    ik_trajectory_csv, sweep,
};
use crate::output::ik_status_text;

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
    demo.figure(file, |format| figures::arm(&fig, 820, 760, format))?;
    let csv = ik_trajectory_csv(&run.robot, &run.rows, &run.target())?;
    demo.write(&format!("{file}.csv"), &csv)
}

/// Question 2: letters with the 20-link arm, and the 3-link secondary-goal comparison.
pub(super) fn letters(demo: &mut Demo) -> Result<(), CliError> {
    let runs = letter_runs()?;
    letter_figures(demo, &runs)?;
    letters_table(demo, &runs);
    let [e, f] = secondary_goal_comparison(demo)?;
    // convergence of all six runs: C and D nearly coincide, so every curve has its own dash
    // pattern and marker (markers on different iterations), and D is drawn dashed over a wider C
    let all: Vec<&IkRun> = runs.iter().chain([&e, &f]).collect();
    convergence(demo, &all)?;
    letter_r_animation(demo, &runs[0])
}

/// The four runs of the 20-link arm: the letters R, C, S (secondary goal on) and the
/// half-heart (goal off), all to the target (0, 10, −π/4).
fn letter_runs() -> Result<[IkRun; 4], CliError> {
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
    Ok(runs)
}

/// The introduction of images A–D and their arm figures with the CSV of their iterates.
fn letter_figures(demo: &mut Demo, runs: &[IkRun]) -> Result<(), CliError> {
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
    for run in runs {
        let file = format!("ik_{}", run.key);
        let title = format!("Image {}: {} (planar20, target (0, 10, −π/4))", run.image, run.name);
        arm_figure(demo, run, &file, title)?;
    }
    Ok(())
}

/// The table of images A–D (each letter's distance to its q_des with the goal on and off)
/// and the figures' captions.
fn letters_table(demo: &mut Demo, runs: &[IkRun; 4]) {
    let half = &runs[3];
    let _ = writeln!(
        demo.md,
        "| image | drawing | q_des | iterations | final ‖e‖ | ‖q − q_des‖ (goal on) | ‖q − q_des‖ (goal off) | final q₁ (rad) |"
    );
    let _ = writeln!(demo.md, "|---|---|---|---|---|---|---|---|");
    for run in runs {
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
    for run in runs {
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
}

/// Images E and F: the 3-link arm with the secondary goal off and on; both runs.
fn secondary_goal_comparison(demo: &mut Demo) -> Result<[IkRun; 2], CliError> {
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
    Ok([e, f])
}

/// The task error of every iterate of `all` on a log axis, with the CSV behind it.
fn convergence(demo: &mut Demo, all: &[&IkRun]) -> Result<(), CliError> {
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
    demo.figure("ik_convergence", |format| figures::chart(title, std::slice::from_ref(&panel), 900, 480, format))?;
    demo.write("ik_convergence.csv", &csv)?;
    let _ = writeln!(
        demo.md,
        "\n{}\n\n*Task error ‖e‖ of every iterate for images A–F; each run stops \
         at the first iterate below the threshold 0.5. Data: [`ik_convergence.csv`](ik_convergence.csv).*\n",
        demo.shows("IK convergence", "ik_convergence", false)
    );
    Ok(())
}

/// The animation of `run` (image A) drawing the letter R, one frame per iteration.
fn letter_r_animation(demo: &mut Demo, run: &IkRun) -> Result<(), CliError> {
    let sw = sweep(&run.robot, &run.rows)?;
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
