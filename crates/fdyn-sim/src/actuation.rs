//! Actuation: the joint torques τ_act(t, q, q̇) that drive a simulation.

use dh_model::Robot;
use linalg::check_vector;
use rnea_dynamics::{DynamicsWorkspace, RneaOptions, rnea_unchecked};

use crate::SimError;

/// A source of link-side joint torques τ_act(t, q, q̇) (N·m or N, length n), called at every
/// stage of every step. Any closure `FnMut(t, q, q̇, τ_out)` is one:
///
/// ```
/// use fdyn_sim::Actuation;
/// let mut damper = |_t: f64, _q: &[f64], qd: &[f64], tau: &mut [f64]| {
///     for (t, v) in tau.iter_mut().zip(qd) {
///         *t = -0.5 * v;
///     }
/// };
/// let mut tau = [0.0; 2];
/// damper.torque(0.0, &[0.0, 0.0], &[1.0, -2.0], &mut tau);
/// assert_eq!(tau, [-0.5, 1.0]);
/// ```
///
/// Implementations must not allocate (the simulator's steps are allocation-free).
pub trait Actuation {
    /// Writes τ_act at time `t` (s), coordinates `q`, velocities `qd` into `tau` (all length
    /// n). `tau` holds the previous values on entry.
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]);

    /// The number of joints this actuation is made for, if fixed (checked by the simulator).
    fn dof(&self) -> Option<usize> {
        None
    }
}

impl<F: FnMut(f64, &[f64], &[f64], &mut [f64])> Actuation for F {
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        self(t, q, qd, tau);
    }
}

/// No actuation: τ_act = 0 (the arm moves under gravity and friction alone).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ZeroTorque;

impl Actuation for ZeroTorque {
    fn torque(&mut self, _t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) {
        tau.fill(0.0);
    }
}

/// A constant torque vector τ_act = τ₀ (N·m or N, length n).
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantTorque {
    tau: Vec<f64>,
}

impl ConstantTorque {
    /// τ_act = `tau` at all times.
    ///
    /// # Errors
    /// [`SimError::Input`] if `tau` has NaN/∞.
    pub fn new(tau: &[f64]) -> Result<Self, SimError> {
        check_vector("tau", tau, tau.len())?;
        Ok(Self { tau: tau.to_vec() })
    }
}

impl Actuation for ConstantTorque {
    fn torque(&mut self, _t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) {
        tau.copy_from_slice(&self.tau);
    }
    fn dof(&self) -> Option<usize> {
        Some(self.tau.len())
    }
}

/// Joint-space PD control to a setpoint: `τ = K_p·(q* − q) − K_d·q̇` (diagonal gains; N·m/rad
/// and N·m·s/rad, or N/m and N·s/m for prismatic joints). No gravity compensation: the arm
/// settles where the spring balances gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct PdController {
    q_ref: Vec<f64>,
    kp: Vec<f64>,
    kd: Vec<f64>,
}

impl PdController {
    /// PD control to `q_ref` with gains `kp`, `kd` (all length n).
    ///
    /// # Errors
    /// [`SimError::Input`] for lengths that differ or NaN/∞.
    pub fn new(q_ref: &[f64], kp: &[f64], kd: &[f64]) -> Result<Self, SimError> {
        let n = q_ref.len();
        check_vector("q_ref", q_ref, n)?;
        check_vector("kp", kp, n)?;
        check_vector("kd", kd, n)?;
        Ok(Self { q_ref: q_ref.to_vec(), kp: kp.to_vec(), kd: kd.to_vec() })
    }
}

impl Actuation for PdController {
    fn torque(&mut self, _t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        for i in 0..tau.len() {
            tau[i] = self.kp[i] * (self.q_ref[i] - q[i]) - self.kd[i] * qd[i];
        }
    }
    fn dof(&self) -> Option<usize> {
        Some(self.q_ref.len())
    }
}

/// Computed-torque (inverse-dynamics) control to a setpoint (Siciliano et al. 2009, §8.5.2):
/// `τ = RNEA(q, q̇, q̈*)` with `q̈* = K_p·(q* − q) − K_d·q̇`, i.e. `M(q)·q̈* + C·q̇ + g (+ friction)`.
/// With a perfect model the closed loop is the linear system `ë + K_d·ė + K_p·e = 0` per
/// joint (gains in 1/s² and 1/s). Owns a copy of the robot and its own dynamics workspace.
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    robot: Robot,
    ws: DynamicsWorkspace,
    opts: RneaOptions,
    q_ref: Vec<f64>,
    kp: Vec<f64>,
    kd: Vec<f64>,
    qdd_ref: Vec<f64>,
}

impl ComputedTorque {
    /// Computed-torque control of `robot` to `q_ref` with gains `kp`, `kd` (length n), the
    /// model terms `opts` (e.g. [`RneaOptions::FULL`]) compensated.
    ///
    /// # Errors
    /// [`SimError::Input`] for vectors of the wrong length or with NaN/∞.
    pub fn new(robot: &Robot, q_ref: &[f64], kp: &[f64], kd: &[f64], opts: RneaOptions) -> Result<Self, SimError> {
        let n = robot.dof();
        check_vector("q_ref", q_ref, n)?;
        check_vector("kp", kp, n)?;
        check_vector("kd", kd, n)?;
        Ok(Self {
            robot: robot.clone(),
            ws: DynamicsWorkspace::new(robot),
            opts,
            q_ref: q_ref.to_vec(),
            kp: kp.to_vec(),
            kd: kd.to_vec(),
            qdd_ref: vec![0.0; n],
        })
    }
}

impl Actuation for ComputedTorque {
    fn torque(&mut self, _t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        for i in 0..self.qdd_ref.len() {
            self.qdd_ref[i] = self.kp[i] * (self.q_ref[i] - q[i]) - self.kd[i] * qd[i];
        }
        tau.copy_from_slice(rnea_unchecked(&self.robot, &mut self.ws, q, qd, &self.qdd_ref, self.opts));
    }
    fn dof(&self) -> Option<usize> {
        Some(self.robot.dof())
    }
}
