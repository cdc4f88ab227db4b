//! The simulator: forward dynamics, friction with stick–slip, an integrator and a recorder,
//! with every buffer allocated once.

use dh_model::Robot;
use linalg::{AutoBackend, DenseBackend, InputError, Mat};
use rnea_dynamics::{FdWorkspace, RneaOptions, kinetic_energy, potential_energy};

use crate::dopri5::{Dopri5Buffers, dopri5_advance};
use crate::euler::euler_step;
use crate::integrator::Rhs;
use crate::rk4::{Rk4Buffers, rk4_step};
use crate::semi_implicit::semi_implicit_step;
use crate::stick_slip::Plant;
use crate::trajectory::Sample;
use crate::{Actuation, FdMethod, Integrator, SimError, Trajectory};

/// Options of a simulation. [`Default`]: RK4, Δt = 1 ms, 10 s, every step recorded, automatic
/// forward-dynamics method, the full model (gravity, friction, rotors), stick–slip on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Time integrator.
    pub integrator: Integrator,
    /// Time step Δt (s), > 0: the fixed step of Euler, semi-implicit Euler and RK4, the output
    /// interval of Dormand–Prince (which takes adaptive steps inside it). Stick–slip
    /// transitions are decided at multiples of Δt.
    pub dt: f64,
    /// Simulated time (s), ≥ 0; the last step is shortened to end exactly there.
    pub duration: f64,
    /// Record every k-th step (k ≥ 1); the initial and the final state are always recorded.
    pub record_every: usize,
    /// Forward-dynamics method (resolved once per simulator, see [`FdMethod::resolve`]).
    pub fd_method: FdMethod,
    /// Which model terms act: gravity, friction (the robot's link-side law, with stick–slip
    /// when [`stick_slip`](Self::stick_slip)), rotors ([`Motors::Model`](crate::Motors::Model)).
    pub model: RneaOptions,
    /// Coulomb stick–slip handling (see the crate doc). Off: the plain law with Tc(0) = 0,
    /// which chatters around q̇ = 0 and never comes exactly to rest.
    pub stick_slip: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            integrator: Integrator::Rk4,
            dt: 1e-3,
            duration: 10.0,
            record_every: 1,
            fd_method: FdMethod::Auto,
            model: RneaOptions::FULL,
            stick_slip: true,
        }
    }
}

impl SimOptions {
    /// The seed's experiment: semi-implicit Euler with Δt = 0.5 s, forward dynamics from RNEA
    /// columns, the full model; `duration` as given.
    #[must_use]
    pub fn seed(duration: f64) -> Self {
        Self {
            integrator: Integrator::SemiImplicitEuler,
            dt: 0.5,
            duration,
            fd_method: FdMethod::RneaColumns,
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(SimError::InvalidOption { option: "dt", value: self.dt, reason: "must be finite and > 0" });
        }
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return Err(SimError::InvalidOption {
                option: "duration",
                value: self.duration,
                reason: "must be finite and ≥ 0",
            });
        }
        if self.record_every == 0 {
            return Err(SimError::InvalidOption { option: "record_every", value: 0.0, reason: "must be ≥ 1" });
        }
        let ratio = self.duration / self.dt;
        if ratio.is_nan() || ratio > MAX_STEPS as f64 {
            return Err(SimError::InvalidOption {
                option: "dt",
                value: self.dt,
                reason: "too small for the duration: duration / dt exceeds the 2^53 steps a run can count",
            });
        }
        if let Integrator::Dopri5(o) = self.integrator {
            for (option, value) in [("atol", o.atol), ("rtol", o.rtol), ("h_min", o.h_min)] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(SimError::InvalidOption { option, value, reason: "must be finite and > 0" });
                }
            }
        }
        Ok(())
    }

    /// Number of steps of a run: ⌈duration / Δt⌉ (a duration within 1e-9·Δt of a multiple
    /// counts as that multiple). Saturates at [`MAX_STEPS`] (options beyond it are refused by
    /// [`Simulator::new`]).
    #[must_use]
    pub fn steps(&self) -> usize {
        let r = (self.duration / self.dt).min(MAX_STEPS as f64);
        if (r - r.round()).abs() < 1e-9 { r.round() as usize } else { r.ceil() as usize }
    }

    /// Number of samples a run records: the initial state, every
    /// [`record_every`](Self::record_every)-th step and the final one.
    #[must_use]
    pub fn samples(&self) -> usize {
        1 + self.steps().div_ceil(self.record_every.max(1))
    }
}

/// The most steps a run takes: 2^53, up to which every step index and step time k·Δt is exact.
pub const MAX_STEPS: usize = 1 << 53;

/// The most memory [`Simulator::simulate`] gives a [`Trajectory`] (bytes, 2 GiB); a longer
/// recording is refused before the run starts: record fewer samples
/// ([`SimOptions::record_every`]) or stream them with [`Simulator::simulate_with`].
pub const MAX_TRAJECTORY_BYTES: usize = 2 << 30;

struct Eval<'a> {
    plant: &'a mut Plant,
    act: &'a mut dyn Actuation,
}

impl Rhs for Eval<'_> {
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
        self.plant.eval(self.act, t, y, dy)
    }
}

/// A simulation of one robot: forward dynamics ([`FdMethod`]), friction with stick–slip, an
/// [`Integrator`] and a [`Trajectory`] recorder. Every buffer is allocated in [`Simulator::new`]
/// (and the trajectory's storage once per [`simulate`](Self::simulate)); steps never allocate.
///
/// ```
/// use dh_model::Robot;
/// use fdyn_sim::{SimOptions, Simulator, ZeroTorque};
/// let robot = Robot::builtin("planar3")?;
/// let mut sim = Simulator::new(&robot, SimOptions { duration: 0.1, ..SimOptions::default() })?;
/// let traj = sim.simulate(&[0.0; 3], &[0.0; 3], &mut ZeroTorque)?;
/// assert_eq!(traj.len(), 101);
/// assert!(traj.q(traj.last())[0] < 0.0); // the arm falls
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Simulator {
    plant: Plant,
    opts: SimOptions,
    /// State y = (q, q̇, dissipated energy, actuator work), length 2n + 2.
    y: Vec<f64>,
    /// ẏ at the current state.
    k1: Vec<f64>,
    /// State and ẏ at the start of the current (sub)step, to redo it up to a located event.
    y_start: Vec<f64>,
    k1_start: Vec<f64>,
    /// Joints whose velocity zero was located (scratch).
    forced: Vec<bool>,
    rk4: Rk4Buffers,
    dopri: Dopri5Buffers,
    /// Steps taken since the last reset.
    steps_done: usize,
    t: f64,
}

impl Simulator {
    /// A simulator for `robot` with `opts`.
    ///
    /// # Errors
    /// [`SimError::InvalidOption`] for a non-positive Δt, a negative duration, `record_every = 0`
    /// or non-positive tolerances; [`SimError::Dynamics`]
    /// ([`DynamicsError::Unsupported`](crate::DynamicsError::Unsupported)) for
    /// [`FdMethod::Aba`] on a model it does not support.
    pub fn new(robot: &Robot, opts: SimOptions) -> Result<Self, SimError> {
        opts.validate()?;
        let inner = RneaOptions { friction: false, ..opts.model };
        let method = opts.fd_method.resolve_supported(robot, inner)?;
        let n = robot.dof();
        let len = 2 * n + 2;
        let coulomb = robot.joints().iter().map(|j| j.coulomb_link_side() != [0.0, 0.0]).collect();
        let plant = Plant {
            robot: robot.clone(),
            n,
            method,
            model: opts.model,
            inner,
            friction: opts.model.friction && robot.has_friction(),
            stick_slip: opts.stick_slip,
            fd: FdWorkspace::new(robot),
            qdd: vec![0.0; n],
            mass: Mat::zeros(n, n),
            masked: Mat::zeros(n, n),
            backend: AutoBackend::with_capacity(n),
            bias: vec![0.0; n],
            stuck: vec![false; n],
            any_stuck: false,
            zero_dir: vec![0.0; n],
            dir: vec![0.0; n],
            coulomb,
            tau: vec![0.0; n],
            fric: vec![0.0; n],
            net: vec![0.0; n],
            cand: vec![false; n],
            qd_saved: vec![0.0; n],
            step: 0,
            step_t: 0.0,
        };
        Ok(Self {
            plant,
            opts,
            y: vec![0.0; len],
            k1: vec![0.0; len],
            y_start: vec![0.0; len],
            k1_start: vec![0.0; len],
            forced: vec![false; n],
            rk4: Rk4Buffers::new(len),
            dopri: Dopri5Buffers::new(len),
            steps_done: 0,
            t: 0.0,
        })
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> &SimOptions {
        &self.opts
    }
    /// The robot simulated (a copy).
    #[must_use]
    pub fn robot(&self) -> &Robot {
        &self.plant.robot
    }
    /// The forward-dynamics method in use (`Auto` resolved).
    #[must_use]
    pub fn fd_method(&self) -> FdMethod {
        self.plant.method
    }
    /// Current time (s).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Current joint coordinates.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        &self.y[..self.plant.n]
    }
    /// Current joint velocities.
    #[must_use]
    pub fn qd(&self) -> &[f64] {
        let n = self.plant.n;
        &self.y[n..2 * n]
    }
    /// Joint accelerations at the current state.
    #[must_use]
    pub fn qdd(&self) -> &[f64] {
        let n = self.plant.n;
        &self.k1[n..2 * n]
    }
    /// Actuation torques at the current state.
    #[must_use]
    pub fn tau(&self) -> &[f64] {
        &self.plant.tau
    }
    /// Friction torques at the current state (link side; the holding torque of a stuck joint).
    #[must_use]
    pub fn friction(&self) -> &[f64] {
        &self.plant.fric
    }
    /// Which joints are stuck by static friction now.
    #[must_use]
    pub fn stuck(&self) -> &[bool] {
        &self.plant.stuck
    }
    /// Energy dissipated by friction since the reset (J).
    #[must_use]
    pub fn dissipated(&self) -> f64 {
        self.y[2 * self.plant.n]
    }
    /// Work done by the actuation since the reset (J).
    #[must_use]
    pub fn actuator_work(&self) -> f64 {
        self.y[2 * self.plant.n + 1]
    }
    /// Steps taken since the reset.
    #[must_use]
    pub fn steps_done(&self) -> usize {
        self.steps_done
    }
    /// Internal steps (accepted, rejected) of the adaptive integrator since the simulator was made.
    #[must_use]
    pub fn adaptive_steps(&self) -> (usize, usize) {
        (self.dopri.accepted, self.dopri.rejected)
    }

    /// Kinetic and potential energy at the current state (J), links and (with
    /// [`Motors::Model`](crate::Motors::Model)) rotors; potential 0 without gravity.
    ///
    /// # Errors
    /// Those of [`kinetic_energy`] (none for a valid state).
    pub fn energies(&mut self) -> Result<(f64, f64), SimError> {
        let n = self.plant.n;
        let motors = self.plant.model.motors;
        let (q, qd) = (&self.y[..n], &self.y[n..2 * n]);
        let robot = &self.plant.robot;
        let ws = self.plant.fd.dynamics();
        let k = kinetic_energy(robot, ws, q, qd, motors)?;
        let v = if self.plant.model.gravity { potential_energy(robot, ws, q, motors)? } else { 0.0 };
        Ok((k, v))
    }

    /// Starts a run at t = 0 from `q0`, `qd0` (length n): stick–slip state from rest, energies
    /// zeroed, accelerations evaluated.
    ///
    /// # Errors
    /// [`SimError::Input`] for vectors of the wrong length or with NaN/∞ or an actuation made
    /// for another number of joints; the errors of the first evaluation.
    pub fn reset(&mut self, q0: &[f64], qd0: &[f64], actuation: &mut dyn Actuation) -> Result<(), SimError> {
        let robot = &self.plant.robot;
        robot.check_vector("q0", q0)?;
        robot.check_vector("qd0", qd0)?;
        let n = robot.dof();
        if let Some(got) = actuation.dof().filter(|m| *m != n) {
            return Err(InputError::DimensionMismatch { what: "actuation", expected: n, got }.into());
        }
        self.y[..n].copy_from_slice(q0);
        self.y[n..2 * n].copy_from_slice(qd0);
        self.y[2 * n] = 0.0;
        self.y[2 * n + 1] = 0.0;
        self.t = 0.0;
        self.steps_done = 0;
        self.dopri.h = 0.0;
        self.plant.stuck.fill(false);
        self.plant.any_stuck = false;
        self.plant.zero_dir.fill(0.0);
        self.plant.tau.fill(0.0);
        self.plant.step = 0;
        self.plant.step_t = 0.0;
        self.plant.dir.fill(0.0);
        self.plant.update_stick(actuation, 0.0, &mut self.y, None)?;
        self.plant.eval(actuation, 0.0, &self.y, &mut self.k1)
    }

    /// Integrates from `t0` to `t1` with the configured integrator; `k1` holds ẏ(t0) on entry.
    /// Returns whether `k1` holds ẏ(t1) on exit.
    fn integrate(&mut self, actuation: &mut dyn Actuation, t0: f64, t1: f64) -> Result<bool, SimError> {
        let n = self.plant.n;
        let dt = t1 - t0;
        let fsal = match self.opts.integrator {
            Integrator::ExplicitEuler => {
                euler_step(&mut self.y, &self.k1, dt);
                false
            }
            Integrator::SemiImplicitEuler => {
                semi_implicit_step(n, &mut self.y, &self.k1, dt);
                false
            }
            Integrator::Rk4 => {
                let mut f = Eval { plant: &mut self.plant, act: actuation };
                rk4_step(&mut f, t0, dt, &mut self.y, &self.k1, &mut self.rk4)?;
                false
            }
            Integrator::Dopri5(o) => {
                let mut f = Eval { plant: &mut self.plant, act: actuation };
                dopri5_advance(&mut f, t0, t1, &mut self.y, &mut self.k1, &mut self.dopri, &o)?;
                true
            }
        };
        self.plant.non_finite("q", &self.y[..n])?;
        self.plant.non_finite("qd", &self.y[n..2 * n])?;
        self.plant.non_finite("dissipated", &self.y[2 * n..2 * n + 1])?;
        self.plant.non_finite("actuator_work", &self.y[2 * n + 1..])?;
        Ok(fsal)
    }

    /// The earliest velocity zero of a free moving joint within the last (sub)step, as the
    /// fraction θ ∈ (0, 1) of the step (linear interpolation of q̇), marking the joints that
    /// reach it in `self.forced`.
    fn locate_zero_crossing(&mut self) -> Option<f64> {
        let n = self.plant.n;
        let mut theta = 1.0;
        for i in 0..n {
            let (v0, v1, d) = (self.y_start[n + i], self.y[n + i], self.plant.dir[i]);
            if self.plant.coulomb[i] && d != 0.0 && v0 * d > 0.0 && v1 * d < 0.0 {
                theta = f64::min(theta, v0 / (v0 - v1));
            }
        }
        if theta >= 1.0 - 1e-9 || theta <= 1e-9 {
            return None;
        }
        for i in 0..n {
            let (v0, v1, d) = (self.y_start[n + i], self.y[n + i], self.plant.dir[i]);
            self.forced[i] = self.plant.coulomb[i]
                && d != 0.0
                && v0 * d > 0.0
                && v1 * d < 0.0
                && v0 / (v0 - v1) <= theta * (1.0 + 1e-9);
        }
        Some(theta)
    }

    /// Advances the state to `t_end`. With RK4 and Dormand–Prince and stick–slip on, a velocity
    /// zero of a moving joint inside the step is located (linear interpolation of q̇), the step
    /// is redone up to it, the joint stops there and sticks or breaks away, and the rest of the
    /// step follows: the Coulomb switch is not smeared across a step.
    fn advance(&mut self, actuation: &mut dyn Actuation, t_end: f64) -> Result<(), SimError> {
        let n = self.plant.n;
        self.plant.step = self.steps_done + 1;
        self.plant.step_t = self.t;
        let locate = self.plant.friction
            && self.plant.stick_slip
            && matches!(self.opts.integrator, Integrator::Rk4 | Integrator::Dopri5(_));
        let mut t0 = self.t;
        let mut events = 0;
        let k1_valid = loop {
            if locate {
                self.y_start.copy_from_slice(&self.y);
                self.k1_start.copy_from_slice(&self.k1);
            }
            let fsal = self.integrate(actuation, t0, t_end)?;
            if !locate || events > 4 * n + 4 {
                break fsal;
            }
            let Some(theta) = self.locate_zero_crossing() else { break fsal };
            events += 1;
            let t_event = t0 + theta * (t_end - t0);
            self.y.copy_from_slice(&self.y_start);
            self.k1.copy_from_slice(&self.k1_start);
            self.integrate(actuation, t0, t_event)?;
            let forced = std::mem::take(&mut self.forced);
            let r = self.plant.update_stick(actuation, t_event, &mut self.y, Some(&forced));
            self.forced = forced;
            self.forced.fill(false);
            r?;
            self.plant.eval(actuation, t_event, &self.y, &mut self.k1)?;
            t0 = t_event;
        };
        self.t = t_end;
        self.steps_done += 1;
        let changed = self.plant.update_stick(actuation, t_end, &mut self.y, None)?;
        if changed || !k1_valid {
            self.plant.eval(actuation, t_end, &self.y, &mut self.k1)?;
        }
        Ok(())
    }

    /// One step of Δt from the current state (after [`reset`](Self::reset)).
    ///
    /// # Errors
    /// [`SimError::NonFinite`] naming the step and its start time when the state, the torque
    /// or the acceleration becomes NaN/∞; [`SimError::StepSizeTooSmall`] (Dormand–Prince);
    /// [`SimError::Linalg`] if M loses positive definiteness.
    pub fn step(&mut self, actuation: &mut dyn Actuation) -> Result<(), SimError> {
        let t_end = (self.steps_done + 1) as f64 * self.opts.dt;
        self.advance(actuation, t_end)
    }

    /// The current state as a sample, its energies checked: a kinetic or potential energy
    /// that overflows ends the run as [`SimError::NonFinite`] like the state does.
    fn record(&mut self, on_sample: &mut dyn FnMut(&Sample<'_>) -> Result<(), SimError>) -> Result<(), SimError> {
        let (k, v) = self.energies()?;
        self.plant.non_finite("kinetic_energy", &[k])?;
        self.plant.non_finite("potential_energy", &[v])?;
        let n = self.plant.n;
        let y = &self.y;
        on_sample(&Sample {
            t: self.t,
            q: &y[..n],
            qd: &y[n..2 * n],
            qdd: &self.k1[n..2 * n],
            tau: &self.plant.tau,
            kinetic: k,
            potential: v,
            dissipated: y[2 * n],
            actuator_work: y[2 * n + 1],
        })
    }

    /// Runs the whole simulation of [`SimOptions::duration`] from `q0`, `qd0` under
    /// `actuation` and returns the recorded [`Trajectory`] ([`SimOptions::samples`] rows).
    ///
    /// # Errors
    /// [`SimError::InvalidOption`] (`record_every`) before the run when the trajectory would
    /// exceed [`MAX_TRAJECTORY_BYTES`]; those of [`simulate_with`](Self::simulate_with).
    pub fn simulate(&mut self, q0: &[f64], qd0: &[f64], actuation: &mut dyn Actuation) -> Result<Trajectory, SimError> {
        let rows = self.opts.samples();
        if rows.saturating_mul(Trajectory::row_values(self.plant.n)).saturating_mul(8) > MAX_TRAJECTORY_BYTES {
            return Err(SimError::InvalidOption {
                option: "record_every",
                value: self.opts.record_every as f64,
                reason: "too small: the trajectory would exceed 2 GiB; record fewer samples or stream them \
                         with Simulator::simulate_with",
            });
        }
        let mut traj = Trajectory::with_capacity(self.plant.n, rows);
        self.simulate_with(q0, qd0, actuation, &mut |s| {
            traj.push_sample(s);
            Ok(())
        })?;
        Ok(traj)
    }

    /// Runs the whole simulation like [`simulate`](Self::simulate), handing each recorded
    /// [`Sample`] (the initial state, every [`SimOptions::record_every`]-th step and the final
    /// state) to `on_sample` as it is produced instead of storing it: memory does not grow with
    /// the run, and a caller can stream samples to a file. Returns the number of samples.
    ///
    /// # Errors
    /// Those of [`reset`](Self::reset) and [`step`](Self::step): a diverging run stops with
    /// [`SimError::NonFinite`] (state, acceleration, torque, energies) instead of returning
    /// garbage, after the samples before it were handed over; the first error `on_sample`
    /// returns, which ends the run.
    pub fn simulate_with(
        &mut self,
        q0: &[f64],
        qd0: &[f64],
        actuation: &mut dyn Actuation,
        on_sample: &mut dyn FnMut(&Sample<'_>) -> Result<(), SimError>,
    ) -> Result<usize, SimError> {
        let steps = self.opts.steps();
        let every = self.opts.record_every;
        self.reset(q0, qd0, actuation)?;
        self.record(on_sample)?;
        let mut samples = 1;
        for k in 1..=steps {
            let t_end = if k == steps { self.opts.duration } else { k as f64 * self.opts.dt };
            self.advance(actuation, t_end)?;
            if k % every == 0 || k == steps {
                self.record(on_sample)?;
                samples += 1;
            }
        }
        Ok(samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ConstantTorque, ZeroTorque};

    fn pendulum() -> Robot {
        Robot::builtin("pendulum1").unwrap()
    }

    #[test]
    fn streamed_samples_are_the_trajectory() {
        let robot = Robot::builtin("planar3").unwrap();
        let opts = SimOptions { duration: 0.05, dt: 0.002, record_every: 3, ..SimOptions::default() };
        let traj = Simulator::new(&robot, opts).unwrap().simulate(&[0.1; 3], &[0.0; 3], &mut ZeroTorque).unwrap();
        let mut streamed = Trajectory::new(3);
        let count = Simulator::new(&robot, opts)
            .unwrap()
            .simulate_with(&[0.1; 3], &[0.0; 3], &mut ZeroTorque, &mut |s| {
                streamed.push_sample(s);
                Ok(())
            })
            .unwrap();
        assert_eq!(streamed, traj);
        assert_eq!((count, traj.len()), (opts.samples(), opts.samples()));
        assert_eq!(opts.samples(), 1 + 25usize.div_ceil(3));
        // an error of the callback ends the run
        let mut seen = 0;
        let r = Simulator::new(&robot, opts).unwrap().simulate_with(&[0.0; 3], &[0.0; 3], &mut ZeroTorque, &mut |_| {
            seen += 1;
            if seen == 2 { Err(SimError::Io("disk full".into())) } else { Ok(()) }
        });
        assert_eq!(r, Err(SimError::Io("disk full".into())));
        assert_eq!(seen, 2);
    }

    #[test]
    fn step_counts_beyond_2_to_the_53_are_refused() {
        for (duration, dt) in [(1.0, 1e-320), (1e300, 1e-300), (1e20, 1.0)] {
            let opts = SimOptions { duration, dt, ..SimOptions::default() };
            assert!(
                matches!(Simulator::new(&pendulum(), opts), Err(SimError::InvalidOption { option: "dt", .. })),
                "{duration} / {dt}"
            );
        }
        let opts = SimOptions { duration: 1e-300, dt: 0.1, ..SimOptions::default() };
        assert_eq!(opts.steps(), 0);
        assert_eq!(opts.samples(), 1);
    }

    #[test]
    fn a_trajectory_too_large_for_memory_is_refused_before_the_run() {
        // 1e9 steps recorded one by one would need 72 GB
        let opts = SimOptions { duration: 100_000.0, dt: 1e-4, ..SimOptions::default() };
        let mut sim = Simulator::new(&pendulum(), opts).unwrap();
        let r = sim.simulate(&[0.0], &[0.0], &mut ZeroTorque);
        assert!(matches!(r, Err(SimError::InvalidOption { option: "record_every", .. })), "{r:?}");
        assert_eq!(sim.steps_done(), 0, "refused before the first step");
    }

    #[test]
    fn energies_that_overflow_end_the_run() {
        // a finite velocity whose kinetic energy overflows: caught when the sample is recorded
        let opts = SimOptions { duration: 1.0, dt: 0.1, ..SimOptions::default() };
        let r = Simulator::new(&pendulum(), opts).unwrap().simulate(&[0.0], &[1e160], &mut ZeroTorque);
        assert!(matches!(r, Err(SimError::NonFinite { what: "kinetic_energy", step: 0, .. })), "{r:?}");
        // a torque whose work overflows within the first step
        let mut act = ConstantTorque::new(&[1e160]).unwrap();
        let r = Simulator::new(&pendulum(), opts).unwrap().simulate(&[0.0], &[0.0], &mut act);
        match r {
            Err(SimError::NonFinite { what, step: 1, .. }) => {
                assert!(
                    ["dissipated", "actuator_work", "kinetic_energy", "potential_energy"].contains(&what),
                    "{what}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
}
