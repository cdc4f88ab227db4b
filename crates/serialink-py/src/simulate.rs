//! `Robot.simulate`: fdyn-sim's simulator under a constant torque, recorded as arrays, with
//! Ctrl-C looked for while it runs.

use std::time::{Duration, Instant};

use dh_model::Robot;
use fdyn_sim::{Actuation, ConstantTorque, Dopri5Options, Integrator, SimError, SimOptions, Simulator, ZeroTorque};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Input, Lead, lead_of, output};
use crate::error::value_error;

/// The options of a run as Python gives them.
pub(crate) struct Run<'a> {
    pub duration: f64,
    pub dt: f64,
    pub integrator: &'a str,
    pub record_every: usize,
    pub rigid: bool,
    pub stick_slip: bool,
}

fn integrator(name: &str) -> PyResult<Integrator> {
    match name {
        "rk4" => Ok(Integrator::Rk4),
        "dopri5" => Ok(Integrator::Dopri5(Dopri5Options::default())),
        "semi_implicit_euler" => Ok(Integrator::SemiImplicitEuler),
        "euler" => Ok(Integrator::ExplicitEuler),
        other => Err(value_error(format!(
            "integrator `{other}`: expected \"rk4\", \"dopri5\", \"semi_implicit_euler\" or \"euler\""
        ))),
    }
}

fn sim_error(e: SimError) -> PyErr {
    match e {
        SimError::NonFinite { .. } => PyRuntimeError::new_err(e.to_string()),
        other => value_error(other),
    }
}

/// One joint vector of shape (n,) (`None`: zeros).
fn vector(name: &'static str, obj: Option<&Bound<'_, PyAny>>, n: usize) -> PyResult<Vec<f64>> {
    match obj {
        None => Ok(vec![0.0; n]),
        Some(o) => {
            let input = Input::new(name, o)?;
            match lead_of(&input, &[n])? {
                Lead::One => Ok(input.values().to_vec()),
                Lead::Many(_) => Err(value_error(format!("{name}: simulate takes one state, shape ({n},)"))),
            }
        }
    }
}

/// Torque calls between two looks at the clock.
const CALLS_PER_CLOCK_LOOK: u32 = 64;

/// Time between two looks for Ctrl-C.
const SIGNAL_INTERVAL: Duration = Duration::from_millis(20);

/// An actuation that looks for Python's pending signals while the simulator runs with the GIL
/// released: every [`SIGNAL_INTERVAL`] it takes the GIL back for `check_signals`. A signal
/// handler's exception (``KeyboardInterrupt`` for Ctrl-C) is kept and the torque set to NaN,
/// which ends the run at that step (`SimError::NonFinite`); the caller raises the kept
/// exception instead.
struct Interruptible<'a> {
    inner: &'a mut (dyn Actuation + Send),
    calls: u32,
    last: Instant,
    interrupt: Option<PyErr>,
}

impl Actuation for Interruptible<'_> {
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        self.inner.torque(t, q, qd, tau);
        self.calls += 1;
        if self.calls >= CALLS_PER_CLOCK_LOOK {
            self.calls = 0;
            if self.last.elapsed() >= SIGNAL_INTERVAL {
                self.last = Instant::now();
                if self.interrupt.is_none() {
                    self.interrupt = Python::attach(|py| py.check_signals().err());
                }
            }
        }
        if self.interrupt.is_some() {
            tau.fill(f64::NAN);
        }
    }

    fn dof(&self) -> Option<usize> {
        self.inner.dof()
    }
}

pub(crate) fn simulate<'py>(
    py: Python<'py>,
    robot: &Robot,
    q0: &Bound<'py, PyAny>,
    qd0: Option<&Bound<'py, PyAny>>,
    tau: Option<&Bound<'py, PyAny>>,
    run: &Run<'_>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = robot.dof();
    let q0 = vector("q0", Some(q0), n)?;
    let qd0 = vector("qd0", qd0, n)?;
    let tau = tau.map(|t| vector("tau", Some(t), n)).transpose()?;
    let opts = SimOptions {
        integrator: integrator(run.integrator)?,
        dt: run.dt,
        duration: run.duration,
        record_every: run.record_every,
        model: batch::RneaOptions::of(batch::Terms::of(run.rigid)),
        stick_slip: run.stick_slip,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(robot, opts).map_err(sim_error)?;
    let mut act: Box<dyn Actuation + Send> = match &tau {
        Some(t) => Box::new(ConstantTorque::new(t).map_err(sim_error)?),
        None => Box::new(ZeroTorque),
    };
    let mut watched = Interruptible { inner: act.as_mut(), calls: 0, last: Instant::now(), interrupt: None };
    let run = py.detach(|| sim.simulate(&q0, &qd0, &mut watched));
    if let Some(e) = watched.interrupt {
        return Err(e);
    }
    let traj = run.map_err(sim_error)?;
    let k = traj.len();
    let per_sample = |f: &dyn Fn(usize) -> f64| (0..k).map(f).collect::<Vec<f64>>();
    let rows = |f: fn(&fdyn_sim::Trajectory, usize) -> &[f64]| {
        (0..k).flat_map(|i| f(&traj, i).iter().copied()).collect::<Vec<f64>>()
    };
    let d = PyDict::new(py);
    let many = Lead::Many(k);
    d.set_item("t", output(py, per_sample(&|i| traj.time(i)), many, &[])?)?;
    d.set_item("q", output(py, rows(|t, i| t.q(i)), many, &[n])?)?;
    d.set_item("qd", output(py, rows(|t, i| t.qd(i)), many, &[n])?)?;
    d.set_item("qdd", output(py, rows(|t, i| t.qdd(i)), many, &[n])?)?;
    d.set_item("tau", output(py, rows(|t, i| t.tau(i)), many, &[n])?)?;
    d.set_item("kinetic", output(py, per_sample(&|i| traj.kinetic(i)), many, &[])?)?;
    d.set_item("potential", output(py, per_sample(&|i| traj.potential(i)), many, &[])?)?;
    d.set_item("dissipated", output(py, per_sample(&|i| traj.dissipated(i)), many, &[])?)?;
    d.set_item("actuator_work", output(py, per_sample(&|i| traj.actuator_work(i)), many, &[])?)?;
    Ok(d)
}
