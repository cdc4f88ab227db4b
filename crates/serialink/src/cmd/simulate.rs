//! `serialink simulate ROBOT [--q0 Q] [--qd0 QD] --duration S --dt S [--integrator …]
//! [--torque …] [--csv FILE] [--plot FILE.svg|FILE.png] [--json]`: forward dynamics integrated over time.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::time::{Duration, Instant};

use dh_model::Robot;
use fdyn_sim::{
    Actuation, ComputedTorque, ConstantTorque, Dopri5Options, Integrator, MAX_STEPS, PdController, RneaOptions, Sample,
    SimError, SimOptions, Simulator, Trajectory, ZeroTorque,
};
use serde_json::json;

use crate::args::{joint_vector, joint_vector_or_zero, parse_vector, positive, require_dense_size};
use crate::cli::{IntegratorArg, SimulateArgs};
use crate::error::CliError;
use crate::figures::{self, Format, trajectory_panels, write_figure};
use crate::outfile::{AtomicFile, check_data_and_plot};
use crate::output::{check_finite, clean, diag, emit, fixed, g, json_text, robot_line, vector_text};

/// What overflows when a simulated quantity is not finite at the first step.
const INPUTS: &str = "--q0, --qd0, the torques, the gains or --dt";

/// The most samples kept in memory for `--plot` (the figure thins to 4000 points anyway).
const PLOT_SAMPLES: usize = 8000;

/// The library integrator of a command-line choice.
fn integrator(arg: IntegratorArg) -> Integrator {
    match arg {
        IntegratorArg::Euler => Integrator::ExplicitEuler,
        IntegratorArg::SemiImplicit => Integrator::SemiImplicitEuler,
        IntegratorArg::Rk4 => Integrator::Rk4,
        IntegratorArg::Dopri5 => Integrator::Dopri5(Dopri5Options::default()),
    }
}

/// A simulation error that is not a divergence, in the user's terms (exit code 2).
fn sim_error(e: SimError) -> CliError {
    match e {
        SimError::Linalg(linalg::LinalgError::NotPositiveDefinite { index, pivot }) => CliError::Simulation(format!(
            "the mass matrix is singular at joint {} (Cholesky pivot {pivot:e}): does every joint move some mass or \
             rotor inertia?",
            index + 1
        )),
        e => CliError::Simulation(e.to_string()),
    }
}

/// The name of a quantity of [`SimError::NonFinite`] with its 1-based joint.
fn quantity_name(what: &str, index: usize) -> String {
    match what {
        "q" | "qd" | "qdd" | "tau" => format!("{what}[{}]", index + 1),
        "kinetic_energy" => "the kinetic energy".into(),
        "potential_energy" => "the potential energy".into(),
        "dissipated" => "the dissipated energy".into(),
        "actuator_work" => "the actuator work".into(),
        other => other.to_string(),
    }
}

/// A divergence in words: the step, its time and the quantity that left the numbers.
fn divergence_text(e: &SimError) -> String {
    match e {
        SimError::NonFinite { step, time, what, index, value } => format!(
            "{} = {value} at step {step} (t = {} s); try a smaller --dt or another --integrator (rk4, dopri5)",
            quantity_name(what, *index),
            g(*time)
        ),
        e => format!("{e}; try a smaller --dt or another --integrator (rk4, dopri5)"),
    }
}

/// One sample copied out of the stream (the first and the last of a run).
#[derive(Debug, Clone, Default)]
struct Kept {
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    energies: [f64; 4],
}

impl Kept {
    fn set(&mut self, s: &Sample<'_>) {
        self.t = s.t;
        for (dst, src) in [(&mut self.q, s.q), (&mut self.qd, s.qd), (&mut self.qdd, s.qdd), (&mut self.tau, s.tau)] {
            dst.clear();
            dst.extend_from_slice(src);
        }
        self.energies = [s.kinetic, s.potential, s.dissipated, s.actuator_work];
    }

    fn sample(&self) -> Sample<'_> {
        let [kinetic, potential, dissipated, actuator_work] = self.energies;
        Sample {
            t: self.t,
            q: &self.q,
            qd: &self.qd,
            qdd: &self.qdd,
            tau: &self.tau,
            kinetic,
            potential,
            dissipated,
            actuator_work,
        }
    }

    fn total(&self) -> f64 {
        self.energies[0] + self.energies[1]
    }
}

/// What the run streamed: how many samples, the first and last, and a thinned trajectory for
/// the figure.
struct Recording {
    count: usize,
    first: Kept,
    last: Kept,
    /// Every `stride`-th sample (and, after the run, the last), for `--plot`.
    plot: Option<(Trajectory, usize)>,
    csv: Option<AtomicFile>,
}

impl Recording {
    fn take(&mut self, s: &Sample<'_>) -> Result<(), SimError> {
        if self.count == 0 {
            self.first.set(s);
        }
        self.last.set(s);
        if let Some((traj, stride)) = &mut self.plot
            && self.count.is_multiple_of(*stride)
        {
            traj.push_sample(s);
        }
        if let Some(file) = &mut self.csv {
            s.write_csv_row(file.writer()).map_err(|e| SimError::Io(e.to_string()))?;
        }
        self.count += 1;
        Ok(())
    }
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
        let _ = write!(err, "\r  [{bar}] {:>5.1} %  t = {} / {} s", 100.0 * frac, fixed(t, 3), fixed(self.duration, 3));
        let _ = err.flush();
        self.shown = true;
    }

    fn finish(&mut self) {
        if self.shown {
            self.draw(self.duration);
            diag("");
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

/// Simulates, streaming each recorded sample into `rec`, with a progress bar when `progress`
/// is set.
fn run_simulation(
    robot: &Robot,
    opts: SimOptions,
    q0: &[f64],
    qd0: &[f64],
    act: &mut dyn Actuation,
    progress: bool,
    rec: &mut Recording,
) -> Result<usize, SimError> {
    let mut sim = Simulator::new(robot, opts)?;
    let mut take = |s: &Sample<'_>| rec.take(s);
    if progress {
        let mut p = Progress { inner: act, duration: opts.duration, last: Instant::now(), shown: false };
        let r = sim.simulate_with(q0, qd0, &mut p, &mut take);
        p.finish();
        r
    } else {
        sim.simulate_with(q0, qd0, act, &mut take)
    }
}

/// The step count of `--duration` and `--dt`, refused when it is 0 or more than a run counts.
fn step_count(duration: f64, dt: f64, opts: &SimOptions) -> Result<usize, CliError> {
    let ratio = duration / dt;
    if ratio.is_nan() || ratio > MAX_STEPS as f64 {
        return Err(CliError::InvalidValue {
            flag: "dt",
            value: g(dt),
            reason: format!(
                "too small for --duration {}: {} steps, more than the 2^53 a run can count; use a larger --dt",
                g(duration),
                g(ratio)
            ),
        });
    }
    match opts.steps() {
        0 => Err(CliError::InvalidValue {
            flag: "duration",
            value: g(duration),
            reason: format!("is shorter than one step of --dt {} s: the run would take no step", g(dt)),
        }),
        steps => Ok(steps),
    }
}

/// Runs the command. The recorded samples stream to `--csv` as they are produced; memory
/// holds the first and last sample and at most [`PLOT_SAMPLES`] for `--plot`. A run that
/// diverges after its first step prints its last sample and exits with code 1; a value that
/// is not finite at the first step means the inputs overflow (exit code 2, no file written).
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let robot = args.robot.load()?;
    check_data_and_plot(args.robot.file(), ("csv", args.csv.as_deref()), args.plot.as_deref())?;
    require_dense_size("simulate", &robot)?;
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
    let steps = step_count(duration, dt, &opts)?;
    let n = robot.dof();
    let mut rec = Recording {
        count: 0,
        first: Kept::default(),
        last: Kept::default(),
        plot: args.plot.as_ref().map(|_| (Trajectory::new(n), opts.samples().div_ceil(PLOT_SAMPLES).max(1))),
        csv: args.csv.as_deref().map(AtomicFile::create).transpose()?,
    };
    if let Some(file) = &mut rec.csv {
        writeln!(file.writer(), "{}", Trajectory::csv_header(n)).map_err(|e| file.error(&e))?;
    }
    // a bar only where a person watches and the run takes a while
    let long =
        steps.saturating_mul(n.max(1)) > 200_000 || matches!(args.integrator, IntegratorArg::Dopri5) && duration > 20.0;
    let progress = std::io::stderr().is_terminal() && long;
    let started = Instant::now();
    let result = run_simulation(&robot, opts, &q0, &qd0, act.as_mut(), progress, &mut rec);
    let wall = started.elapsed().as_secs_f64();
    let diverged = match result {
        Ok(_) => None,
        Err(SimError::Io(message)) => {
            let path = args.csv.as_deref().map(|p| p.display().to_string()).unwrap_or_default();
            return Err(CliError::Write { path, message });
        }
        Err(SimError::NonFinite { step, what, index, value, .. }) if step <= 1 || rec.count == 0 => {
            // one step cannot overflow from moderate values: the inputs are too large
            return Err(CliError::Overflow {
                quantity: format!(
                    "{} {}",
                    quantity_name(what, index),
                    if step == 0 { "at the start" } else { "at the first step" }
                ),
                value,
                inputs: INPUTS,
            });
        }
        Err(e @ (SimError::NonFinite { .. } | SimError::StepSizeTooSmall { .. })) => Some(divergence_text(&e)),
        Err(e) => return Err(sim_error(e)),
    };
    let (first, last) = (&rec.first, &rec.last);
    let balance = first.total() - (last.total() + last.energies[2] - last.energies[3]);
    check_finite("energy_balance_error", &[balance], INPUTS)?;

    if let Some(file) = rec.csv.take() {
        file.commit()?;
    }
    if let (Some(path), Some((mut traj, stride))) = (&args.plot, rec.plot.take()) {
        if !(rec.count - 1).is_multiple_of(stride) {
            traj.push_sample(&last.sample());
        }
        let title = format!("{}: {} with {}, Δt = {} s", robot.name(), law, opts.integrator.name(), g(dt));
        let panels = trajectory_panels(&traj, robot.name());
        write_figure(path, figures::chart(&title, &panels, 960, 420, Format::for_path(path)))?;
    }
    let status = if diverged.is_some() { "diverged" } else { "finished" };
    let text = if args.json {
        let mut v = json!({
            "robot": robot.name(),
            "status": status,
            "integrator": opts.integrator.name(),
            "dt": dt,
            "duration": duration,
            "steps": steps,
            "samples": rec.count,
            "t": last.t,
            "q": last.q,
            "qd": last.qd,
            "qdd": last.qdd,
            "kinetic_energy": last.energies[0],
            "potential_energy": last.energies[1],
            "dissipated": last.energies[2],
            "actuator_work": last.energies[3],
            "energy_balance_error": balance,
        });
        if let Some(d) = &diverged {
            v["divergence"] = json!(d);
        }
        json_text(&v)
    } else {
        let mut s = String::new();
        let _ = writeln!(s, "{}, actuation: {law}", robot_line(&robot));
        let _ = writeln!(
            s,
            "integrator: {}, dt = {} s, {steps} steps to t = {} s ({wall:.2} s wall clock)",
            opts.integrator.name(),
            g(dt),
            g(duration)
        );
        if let Some(d) = &diverged {
            let _ = writeln!(s, "status: diverged: {d}; below: the last recorded sample");
        }
        let t = fixed(last.t, 3);
        let _ = writeln!(s, "q({t} s):{}", vector_text(&last.q));
        let _ = writeln!(s, "qd({t} s):{}", vector_text(&last.qd));
        let e = |x: f64| fixed(clean(x), 6);
        let _ = writeln!(
            s,
            "energy (J): kinetic {} → {}, potential {} → {}, dissipated {}, actuator work {}",
            e(first.energies[0]),
            e(last.energies[0]),
            e(first.energies[1]),
            e(last.energies[1]),
            e(last.energies[2]),
            e(last.energies[3])
        );
        let _ = writeln!(s, "energy balance error (initial total − final total − dissipated + work): {balance:.3e} J");
        if let Some(p) = &args.csv {
            let _ = writeln!(s, "trajectory: {} samples written to {}", rec.count, p.display());
        }
        s
    };
    emit(&text)?;
    match diverged {
        None => Ok(()),
        Some(d) => Err(CliError::Diverged(format!("{d}; the output above is the last recorded sample"))),
    }
}
