//! `serialink simulate ROBOT [--q0 Q] [--qd0 QD] --duration S --dt S [--integrator …]
//! [--torque …] [--csv FILE] [--plot FILE.svg|FILE.png] [--json]`: forward dynamics integrated over time.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::time::{Duration, Instant};

use dh_model::Robot;
use fdyn_sim::{
    Actuation, ComputedTorque, ConstantTorque, Dopri5Options, Integrator, PdController, RneaOptions, SimError,
    SimOptions, Simulator, Trajectory, ZeroTorque,
};
use serde_json::json;

use crate::args::{joint_vector, joint_vector_or_zero, load_robot, parse_vector, positive};
use crate::cli::{IntegratorArg, SimulateArgs};
use crate::error::CliError;
use crate::figures::{trajectory_panels, write_figure};
use crate::output::{clean, emit, json_text, robot_line, vector_text, write_file};
use crate::plot::{self, Format};

/// The library integrator of a command-line choice.
fn integrator(arg: IntegratorArg) -> Integrator {
    match arg {
        IntegratorArg::Euler => Integrator::ExplicitEuler,
        IntegratorArg::SemiImplicit => Integrator::SemiImplicitEuler,
        IntegratorArg::Rk4 => Integrator::Rk4,
        IntegratorArg::Dopri5 => Integrator::Dopri5(Dopri5Options::default()),
    }
}

/// A simulation error in the user's terms.
fn sim_error(e: SimError) -> CliError {
    let hint = match e {
        SimError::NonFinite { .. } | SimError::StepSizeTooSmall { .. } => {
            "; try a smaller --dt or another --integrator (rk4, dopri5)"
        }
        _ => "",
    };
    CliError::Simulation(format!("{e}{hint}"))
}

/// Gains: one value for every joint, or one per joint.
fn gains(flag: &'static str, text: &str, robot: &Robot) -> Result<Vec<f64>, CliError> {
    let v = parse_vector(flag, text)?;
    match v.len() {
        1 => Ok(vec![v[0]; robot.dof()]),
        n if n == robot.dof() => Ok(v),
        got => Err(CliError::WrongLength { flag, got, expected: robot.dof(), robot: robot.name().to_string() }),
    }
}

/// The actuation law of `--torque`.
fn actuation(args: &SimulateArgs, robot: &Robot) -> Result<(Box<dyn Actuation>, String), CliError> {
    let law = args.torque.trim();
    let (name, value) = law.split_once('=').map_or((law, None), |(n, v)| (n.trim(), Some(v)));
    let need = || {
        value.ok_or_else(|| CliError::InvalidValue {
            flag: "torque",
            value: law.to_string(),
            reason: format!("`{name}` needs values: `{name}=v1,v2,…` with one value per joint"),
        })
    };
    let lib = |e: SimError| CliError::algorithm("actuation", e);
    Ok(match name {
        "zero" if value.is_none() => (Box::new(ZeroTorque), "zero torque".into()),
        "constant" => {
            let tau = joint_vector("torque", need()?, robot)?;
            (Box::new(ConstantTorque::new(&tau).map_err(lib)?), format!("constant torque {}", vector_text(&tau).trim()))
        }
        "pd" | "computed-torque" => {
            let q_ref = joint_vector("torque", need()?, robot)?;
            let kp = gains("kp", &args.kp, robot)?;
            let kd = gains("kd", &args.kd, robot)?;
            if name == "pd" {
                (Box::new(PdController::new(&q_ref, &kp, &kd).map_err(lib)?), "PD control".into())
            } else {
                let ct = ComputedTorque::new(robot, &q_ref, &kp, &kd, RneaOptions::FULL).map_err(lib)?;
                (Box::new(ct), "computed-torque control".into())
            }
        }
        _ => {
            return Err(CliError::InvalidValue {
                flag: "torque",
                value: law.to_string(),
                reason: "expected `zero`, `constant=TAU`, `pd=Q` or `computed-torque=Q`".into(),
            });
        }
    })
}

/// Wraps an actuation law and draws a progress bar on stderr from the simulated time at which
/// the integrator asks for torques (at most ten times a second).
struct Progress<'a> {
    inner: &'a mut dyn Actuation,
    duration: f64,
    last: Instant,
    shown: bool,
}

impl Progress<'_> {
    fn draw(&mut self, t: f64) {
        let frac = (t / self.duration).clamp(0.0, 1.0);
        let width = 40;
        let done = (frac * f64::from(width)).round() as usize;
        let bar: String = "#".repeat(done) + &"-".repeat(width as usize - done);
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r  [{bar}] {:>5.1} %  t = {t:.3} / {:.3} s", 100.0 * frac, self.duration);
        let _ = err.flush();
        self.shown = true;
    }

    fn finish(&mut self) {
        if self.shown {
            self.draw(self.duration);
            eprintln!();
        }
    }
}

impl Actuation for Progress<'_> {
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        if self.last.elapsed() >= Duration::from_millis(100) {
            self.last = Instant::now();
            self.draw(t);
        }
        self.inner.torque(t, q, qd, tau);
    }
    fn dof(&self) -> Option<usize> {
        self.inner.dof()
    }
}

/// Simulates, with a progress bar when `progress` is set.
fn run_simulation(
    robot: &Robot,
    opts: SimOptions,
    q0: &[f64],
    qd0: &[f64],
    act: &mut dyn Actuation,
    progress: bool,
) -> Result<Trajectory, SimError> {
    let mut sim = Simulator::new(robot, opts)?;
    if progress {
        let mut p = Progress { inner: act, duration: opts.duration, last: Instant::now(), shown: false };
        let r = sim.simulate(q0, qd0, &mut p);
        p.finish();
        r
    } else {
        sim.simulate(q0, qd0, act)
    }
}

/// Runs the command.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let robot = load_robot(&args.robot)?;
    let q0 = joint_vector_or_zero("q0", args.q0.as_deref(), &robot)?;
    let qd0 = joint_vector_or_zero("qd0", args.qd0.as_deref(), &robot)?;
    let duration = positive("duration", args.duration)?;
    let dt = positive("dt", args.dt)?;
    if args.record_every == 0 {
        return Err(CliError::InvalidValue {
            flag: "record-every",
            value: "0".into(),
            reason: "must be at least 1".into(),
        });
    }
    let (mut act, law) = actuation(args, &robot)?;
    let opts = SimOptions {
        integrator: integrator(args.integrator),
        dt,
        duration,
        record_every: args.record_every,
        ..SimOptions::default()
    };
    let steps = opts.steps();
    // a bar only where a person watches and the run takes a while
    let long = steps.saturating_mul(robot.dof().max(1)) > 200_000
        || matches!(args.integrator, IntegratorArg::Dopri5) && duration > 20.0;
    let progress = std::io::stderr().is_terminal() && long;
    let started = Instant::now();
    let traj = run_simulation(&robot, opts, &q0, &qd0, act.as_mut(), progress).map_err(sim_error)?;
    let wall = started.elapsed().as_secs_f64();

    if let Some(path) = &args.csv {
        write_file(path, traj.to_csv_string().as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let title = format!("{}: {} with {}, Δt = {dt} s", robot.name(), law, opts.integrator.name());
        let panels = trajectory_panels(&traj, robot.name());
        write_figure(path, plot::chart(&title, &panels, 960, 420, Format::for_path(path)))?;
    }
    let last = traj.last();
    let balance = traj.total_energy(0) - (traj.total_energy(last) + traj.dissipated(last) - traj.actuator_work(last));
    let text = if args.json {
        json_text(&json!({
            "robot": robot.name(),
            "integrator": opts.integrator.name(),
            "dt": dt,
            "duration": duration,
            "steps": steps,
            "samples": traj.len(),
            "t": traj.time(last),
            "q": traj.q(last),
            "qd": traj.qd(last),
            "qdd": traj.qdd(last),
            "kinetic_energy": traj.kinetic(last),
            "potential_energy": traj.potential(last),
            "dissipated": traj.dissipated(last),
            "actuator_work": traj.actuator_work(last),
            "energy_balance_error": balance,
        }))
    } else {
        let mut s = String::new();
        let _ = writeln!(s, "{}, actuation: {law}", robot_line(&robot));
        let _ = writeln!(
            s,
            "integrator: {}, dt = {dt} s, {steps} steps to t = {} s ({wall:.2} s wall clock)",
            opts.integrator.name(),
            traj.time(last)
        );
        let _ = writeln!(s, "q({:.3} s):{}", traj.time(last), vector_text(traj.q(last)));
        let _ = writeln!(s, "qd({:.3} s):{}", traj.time(last), vector_text(traj.qd(last)));
        let _ = writeln!(
            s,
            "energy (J): kinetic {:.6} → {:.6}, potential {:.6} → {:.6}, dissipated {:.6}, actuator work {:.6}",
            clean(traj.kinetic(0)),
            clean(traj.kinetic(last)),
            clean(traj.potential(0)),
            clean(traj.potential(last)),
            clean(traj.dissipated(last)),
            clean(traj.actuator_work(last))
        );
        let _ = writeln!(s, "energy balance error (initial total − final total − dissipated + work): {balance:.3e} J");
        if let Some(p) = &args.csv {
            let _ = writeln!(s, "trajectory: {} samples written to {}", traj.len(), p.display());
        }
        s
    };
    emit(&text)
}
