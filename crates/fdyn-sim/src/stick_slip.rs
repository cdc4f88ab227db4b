//! Coulomb friction at q̇ = 0: stick–slip handling by locking joints (Karnopp, *Computer
//! simulation of stick-slip friction in mechanical dynamic systems*, J. Dyn. Syst. Meas.
//! Control 107, 1985, generalised to coupled joints by solving the locked system).
//!
//! Friction enters the simulation as a link-side torque τ_f with `M·q̈ + C·q̇ + g + τ_f = τ_act`:
//! * a **moving** joint (q̇_i ≠ 0) feels `(G²B + B_link)·q̇_i + Tc_i(q̇_i)`;
//! * a **stuck** joint has q̇_i = 0 and q̈_i = 0, and τ_f,i is whatever holds it — the holding
//!   torque `h_i = τ_act,i − bias_i − (M·q̈)_i` of the system with every stuck joint locked —
//!   as long as it lies in the static band `Tc⁻_i ≤ h_i ≤ Tc⁺_i`;
//! * a joint at q̇_i = 0 that breaks away starts moving in the direction of h_i, against the
//!   kinetic level Tc± of that direction.
//!
//! Transitions happen between time steps only (the integrator sees a smooth right-hand side
//! within a step): a joint whose velocity reaches or crosses zero during a step, or a stuck
//! one, is a candidate; all candidates are locked and the one whose holding torque leaves its
//! band by most is released, repeatedly, until every locked joint holds. A joint that sticks
//! has its residual velocity (at most |q̈|·Δt) set to zero and the kinetic energy this removes
//! is booked as dissipated. No chattering: a stuck joint stays exactly at rest while its
//! holding torque is in the band; a joint reverses only if the torque exceeds the Coulomb level.
//!
//! All of it lives in the [`Plant`], the dynamics as the integrators see them: the friction
//! torques of the frozen directions ([`Plant::friction_torques`], [`Plant::set_dirs`]), the
//! locked system ([`Plant::locked_accelerations`]) and the decisions at a step boundary
//! ([`Plant::update_stick`]). The [`Simulator`](crate::Simulator) drives it.

use dh_model::Robot;
use linalg::{AutoBackend, DenseBackend, Mat};
use rnea_dynamics::{
    FdWorkspace, RneaOptions, bias_torques_unchecked, crba_unchecked, forward_dynamics_core, kinetic_energy,
};

use crate::{Actuation, FdMethod, SimError};

/// How far a holding torque `h` lies outside the static band `[tc_neg, tc_pos]` (0 inside).
#[inline]
fn band_excess(h: f64, [tc_pos, tc_neg]: [f64; 2]) -> f64 {
    if h > tc_pos {
        h - tc_pos
    } else if h < tc_neg {
        tc_neg - h
    } else {
        0.0
    }
}

/// The dynamics as the integrators see them, `ẏ = f(t, y)` with `y = (q, q̇, D, W)`.
#[derive(Debug)]
pub(crate) struct Plant {
    pub(crate) robot: Robot,
    pub(crate) n: usize,
    pub(crate) method: FdMethod,
    pub(crate) model: RneaOptions,
    /// The model without friction: what forward dynamics evaluates (friction is added here).
    pub(crate) inner: RneaOptions,
    pub(crate) friction: bool,
    pub(crate) stick_slip: bool,
    pub(crate) fd: FdWorkspace,
    /// The accelerations of the last evaluation.
    pub(crate) qdd: Vec<f64>,
    /// The locked system's M(q), the same with the locked rows and columns replaced by the
    /// identity, its Cholesky backend, and the bias torques τ′.
    pub(crate) mass: Mat,
    pub(crate) masked: Mat,
    pub(crate) backend: AutoBackend,
    pub(crate) bias: Vec<f64>,
    /// Joints locked by static friction (q̇_i = q̈_i = 0).
    pub(crate) stuck: Vec<bool>,
    pub(crate) any_stuck: bool,
    /// Direction a joint at q̇_i = 0 that is not stuck moves in (±1, 0 unknown): selects its
    /// Coulomb level.
    pub(crate) zero_dir: Vec<f64>,
    /// Coulomb direction of each free joint, frozen for the current step (±1, or 0): the sign
    /// of q̇_i at the step's start (or `zero_dir`). Keeps the right-hand side smooth within a
    /// step; zero crossings are handled between steps.
    pub(crate) dir: Vec<f64>,
    /// Joints with a Coulomb level on either side.
    pub(crate) coulomb: Vec<bool>,
    /// Actuation torque, friction torque and net torque of the last evaluation.
    pub(crate) tau: Vec<f64>,
    pub(crate) fric: Vec<f64>,
    pub(crate) net: Vec<f64>,
    /// Scratch for stick–slip decisions.
    pub(crate) cand: Vec<bool>,
    pub(crate) qd_saved: Vec<f64>,
    /// Step being taken (1-based) and its start time, for error reports.
    pub(crate) step: usize,
    pub(crate) step_t: f64,
}

impl Plant {
    pub(crate) fn non_finite(&self, what: &'static str, v: &[f64]) -> Result<(), SimError> {
        match v.iter().position(|x| !x.is_finite()) {
            Some(index) => {
                Err(SimError::NonFinite { step: self.step, time: self.step_t, what, index, value: v[index] })
            }
            None => Ok(()),
        }
    }

    /// Friction torques of the free joints at `qd` (stuck joints: 0, overwritten by the solve):
    /// viscous at `qd`, Coulomb at the level of the frozen direction (with stick–slip) or of
    /// sign(q̇) (the plain law without it).
    pub(crate) fn friction_torques(&mut self, qd: &[f64]) {
        if !self.friction {
            self.fric.fill(0.0);
            return;
        }
        for (i, j) in self.robot.joints().iter().enumerate() {
            self.fric[i] = if self.stuck[i] {
                0.0
            } else if !self.stick_slip {
                j.friction(qd[i])
            } else {
                let [tp, tn] = j.coulomb_link_side();
                let c = if self.dir[i] > 0.0 {
                    tp
                } else if self.dir[i] < 0.0 {
                    tn
                } else {
                    0.0
                };
                j.viscous_link_side() * qd[i] + c
            };
        }
    }

    /// Freezes the Coulomb direction of every joint for the next step.
    pub(crate) fn set_dirs(&mut self, qd: &[f64]) {
        for i in 0..self.n {
            self.dir[i] = if self.stuck[i] {
                0.0
            } else if qd[i] != 0.0 {
                qd[i].signum()
            } else {
                self.zero_dir[i]
            };
        }
    }

    /// q̈ at (t, q, q̇) into `self.qdd`, `self.tau` and `self.fric` updated.
    pub(crate) fn accelerations(
        &mut self,
        act: &mut dyn Actuation,
        t: f64,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(), SimError> {
        self.non_finite("q", q)?;
        self.non_finite("qd", qd)?;
        act.torque(t, q, qd, &mut self.tau);
        self.non_finite("tau", &self.tau)?;
        self.friction_torques(qd);
        if self.any_stuck {
            self.locked_accelerations(q, qd)?;
        } else {
            for i in 0..self.n {
                self.net[i] = self.tau[i] - self.fric[i];
            }
            forward_dynamics_core(&self.robot, &mut self.fd, self.method, q, qd, &self.net, self.inner)?;
            self.qdd.copy_from_slice(self.fd.qdd());
        }
        let qdd = &self.qdd;
        self.non_finite("qdd", qdd)
    }

    pub(crate) fn eval(&mut self, act: &mut dyn Actuation, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
        let n = self.n;
        let (q, qd) = (&y[..n], &y[n..2 * n]);
        self.accelerations(act, t, q, qd)?;
        dy[..n].copy_from_slice(qd);
        dy[n..2 * n].copy_from_slice(&self.qdd);
        let mut p_fric = 0.0;
        let mut p_act = 0.0;
        for i in 0..n {
            p_fric += self.fric[i] * qd[i];
            p_act += self.tau[i] * qd[i];
        }
        dy[2 * n] = p_fric;
        dy[2 * n + 1] = p_act;
        Ok(())
    }

    /// Stick–slip decisions at a step boundary (see [`crate::stick_slip`]), against the
    /// directions frozen for the step just taken; `forced`: joints whose velocity zero was
    /// located here (they stop, then stick or break away from rest). Freezes the directions
    /// for the next step. Returns whether the state or the stuck set changed.
    pub(crate) fn update_stick(
        &mut self,
        act: &mut dyn Actuation,
        t: f64,
        y: &mut [f64],
        forced: Option<&[bool]>,
    ) -> Result<bool, SimError> {
        let n = self.n;
        if !(self.friction && self.stick_slip) {
            self.set_dirs(&y[n..2 * n]);
            return Ok(false);
        }
        let mut any = false;
        for i in 0..n {
            let v = y[n + i];
            let crossed = self.dir[i] != 0.0 && v * self.dir[i] <= 0.0;
            let f = forced.is_some_and(|f| f[i]);
            self.cand[i] = self.coulomb[i] && (self.stuck[i] || v == 0.0 || crossed || f);
            any |= self.cand[i];
        }
        if !any {
            self.set_dirs(&y[n..2 * n]);
            return Ok(false);
        }
        let (q, rest) = y.split_at_mut(n);
        let qd = &mut rest[..n];
        self.qd_saved.copy_from_slice(qd);
        let mut reset = false;
        for i in 0..n {
            if self.cand[i] && qd[i] != 0.0 {
                qd[i] = 0.0;
                reset = true;
            }
        }
        let mut changed = reset;
        loop {
            for i in 0..n {
                if self.stuck[i] != self.cand[i] {
                    changed = true;
                }
                self.stuck[i] = self.cand[i];
            }
            self.any_stuck = self.stuck.iter().any(|s| *s);
            if !self.any_stuck {
                break;
            }
            act.torque(t, q, qd, &mut self.tau);
            self.non_finite("tau", &self.tau)?;
            self.set_dirs(qd);
            self.friction_torques(qd);
            self.locked_accelerations(q, qd)?;
            let mut worst = None;
            let mut worst_excess = 0.0;
            for (i, j) in self.robot.joints().iter().enumerate() {
                if self.stuck[i] {
                    let e = band_excess(self.fric[i], j.coulomb_link_side());
                    if e > worst_excess {
                        worst_excess = e;
                        worst = Some(i);
                    }
                }
            }
            let Some(i) = worst else { break };
            self.cand[i] = false;
            if self.qd_saved[i] != 0.0 && !forced.is_some_and(|f| f[i]) {
                // a genuine reversal: keep the velocity the step produced
                qd[i] = self.qd_saved[i];
                self.zero_dir[i] = 0.0;
            } else {
                self.zero_dir[i] = self.fric[i].signum();
            }
        }
        for i in 0..n {
            if self.stuck[i] {
                self.zero_dir[i] = 0.0;
            }
        }
        self.set_dirs(qd);
        if reset {
            // kinetic energy removed by zeroing the residual velocities counts as dissipated
            let k_before = kinetic_energy(&self.robot, self.fd.dynamics(), q, &self.qd_saved, self.model.motors)?;
            let k_after = kinetic_energy(&self.robot, self.fd.dynamics(), q, qd, self.model.motors)?;
            y[2 * n] += k_before - k_after;
        }
        Ok(changed)
    }

    /// Joint accelerations at (q, q̇) into `self.qdd` with the stuck joints held at q̈_i = 0
    /// (their q̇_i must be 0), and the holding torques of the stuck joints written into
    /// `self.fric` (the free joints' entries are used as their friction torques).
    ///
    /// Solves `M_FF·q̈_F = τ_F − τ_f,F − bias_F` through the full n × n matrix with the locked rows
    /// and columns replaced by the identity (`self.masked`, so one Cholesky of fixed size serves
    /// every set).
    pub(crate) fn locked_accelerations(&mut self, q: &[f64], qd: &[f64]) -> Result<(), SimError> {
        let Plant { robot, n, inner, fd, qdd, mass, masked, backend, bias: bias_out, stuck: locked, tau, fric, .. } =
            self;
        let n = *n;
        let bias = bias_torques_unchecked(robot, fd.dynamics(), q, qd, *inner);
        bias_out.copy_from_slice(bias);
        let bias = &*bias_out;
        let m = crba_unchecked(robot, fd.dynamics(), q, inner.motors);
        for c in 0..n {
            for r in 0..n {
                let v = m[(r, c)];
                mass[(r, c)] = v;
                masked[(r, c)] = if locked[r] || locked[c] { if r == c { 1.0 } else { 0.0 } } else { v };
            }
        }
        for i in 0..n {
            qdd[i] = if locked[i] { 0.0 } else { tau[i] - fric[i] - bias[i] };
        }
        backend.cholesky(masked.as_ref())?;
        backend.cholesky_solve_in_place(qdd)?;
        for i in 0..n {
            if locked[i] {
                let mut s = 0.0;
                for j in 0..n {
                    s += mass[(i, j)] * qdd[j];
                }
                fric[i] = tau[i] - bias[i] - s;
            }
        }
        Ok(())
    }
}
