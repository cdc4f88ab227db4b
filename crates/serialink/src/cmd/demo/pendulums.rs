//! Question 4: the 1-link and 3-link pendulums fall from q₀ = 0 under gravity and come to
//! rest; their joint and energy figures, the animation of pendulum3 and the seed's own step.

use std::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;

use dh_model::Robot;
use fdyn_sim::{Integrator, SimError, SimOptions, Simulator, Trajectory, ZeroTorque};
use ik_solver::wrap_angle;
use rnea_dynamics::{DynamicsWorkspace, Motors, gravity_torques};

use super::report::{Demo, fmt_q};
use crate::error::CliError;
use crate::figures::{self, animation_gif, animation_svg, sweep, trajectory_panels, wrapped_panel};

/// How long the demo simulates: the full runs until the pendulums rest, or short runs for
/// tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Length {
    /// Long enough for both pendulums to come to rest (hundreds of simulated seconds).
    Full,
    /// A few simulated seconds per pendulum: every file, figure and table, but no rest.
    Quick,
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
pub(super) fn pendulums(demo: &mut Demo, length: Length) -> Result<(), CliError> {
    let runs = pendulum_runs(length)?;
    rest_table(demo, &runs)?;
    for run in &runs {
        trajectory_figures(demo, run)?;
    }
    pendulum3_animation(demo, &runs[1])?;
    seed_step(demo, length)
}

/// Both pendulums simulated with RK4 at Δt = 2 ms, long enough to rest (or briefly, `Quick`).
fn pendulum_runs(length: Length) -> Result<[PendulumRun; 2], CliError> {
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
    Ok(runs)
}

/// The introduction of Question 4 and the table of where each pendulum comes to rest.
fn rest_table(demo: &mut Demo, runs: &[PendulumRun]) -> Result<(), CliError> {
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
    for run in runs {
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
    Ok(())
}

/// The joint and energy figures of `run`, its trajectory CSV and their captions.
fn trajectory_figures(demo: &mut Demo, run: &PendulumRun) -> Result<(), CliError> {
    let name = run.robot.name().to_string();
    let panels = trajectory_panels(&run.traj, &name);
    let [mut joints, energy] = <[_; 2]>::try_from(panels)
        .map_err(|_| CliError::Plot { path: name.clone(), message: "two panels expected".into() })?;
    let title = format!("{name}: zero torque from q₀ = 0 (RK4, Δt = 2 ms)");
    joints.hlines.push((-FRAC_PI_2, "−π/2 (hanging down)".into()));
    let joint_panels = if run.robot.dof() > 1 { vec![joints, wrapped_panel(&run.traj, &name)] } else { vec![joints] };
    demo.figure(&format!("{name}_joints"), |format| figures::chart(&title, &joint_panels, 960, 420, format))?;
    demo.figure(&format!("{name}_energy"), |format| {
        figures::chart(&title, std::slice::from_ref(&energy), 960, 460, format)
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
    Ok(())
}

/// The animation of pendulum3's first seconds, real time at 20 frames per second.
fn pendulum3_animation(demo: &mut Demo, p3: &PendulumRun) -> Result<(), CliError> {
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
    Ok(())
}

/// The seed's own integration step (semi-implicit Euler, Δt = 0.5 s) on both pendulums.
fn seed_step(demo: &mut Demo, length: Length) -> Result<(), CliError> {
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
