//! Time integration of DH serial robots: q̈ = M(q)⁻¹·(τ_act − τ′(q, q̇)) integrated over
//! time, with stick–slip friction, energies and trajectories.
//!
//! Forward dynamics at one instant lives in rnea-dynamics beside the other rigid-body
//! algorithms ([`rnea_dynamics::forward_dynamics`], its methods [`FdMethod`]: RNEA columns,
//! CRBA + Cholesky, the articulated-body algorithm); the simulator evaluates it through one
//! [`rnea_dynamics::FdWorkspace`] and chooses the method by [`SimOptions::fd_method`]. This
//! crate holds no rigid-body algorithm of its own.
//!
//! # Simulation
//! A [`Simulator`] owns the robot, the workspaces and the integrator's stage buffers:
//! [`Integrator::ExplicitEuler`], [`Integrator::SemiImplicitEuler`] (the seed's loop: q̇ first,
//! then q with the new q̇), [`Integrator::Rk4`] and the adaptive Dormand–Prince 5(4)
//! [`Integrator::Dopri5`] (Hairer, Nørsett & Wanner 1993, §II.4–5) with atol/rtol. Actuation is
//! any [`Actuation`] — a closure `(t, q, q̇, τ_out)` or one of [`ZeroTorque`], [`ConstantTorque`],
//! [`PdController`], [`ComputedTorque`]. The state carries the dissipated energy ∫τ_f·q̇ dt and
//! the actuator work ∫τ_act·q̇ dt, so a [`Trajectory`] (t, q, q̇, q̈, τ, kinetic, potential,
//! dissipated; every k-th step; CSV via [`Trajectory::write_csv`]) closes the energy balance
//! `ΔE + dissipated − work = 0` to the integrator's accuracy. A state, torque or acceleration
//! that becomes NaN/∞ stops the run with [`SimError::NonFinite`] naming the step and its time.
//!
//! ## Coulomb friction and the rest band
//! Coulomb friction jumps at q̇ = 0. The simulator handles stick–slip ([Karnopp 1985], generalised
//! to coupled joints): within a step each moving joint's Coulomb direction is frozen, so the
//! right-hand side is smooth; with RK4 and Dormand–Prince a velocity zero inside a step is
//! located (linear interpolation) and the step is split there. A joint whose velocity reaches
//! zero is locked, and stays locked while the torque that holds it — computed from the locked
//! system `M_FF·q̈_F = τ_F − τ_f,F − bias_F` — lies in its static band `[Tc⁻, Tc⁺]`; otherwise it
//! slips against the kinetic level. The small residual velocity zeroed on sticking is booked as
//! dissipated energy. Stuck joints are exactly at rest: no chattering.
//!
//! The arm therefore comes to rest wherever static friction can hold it: at every configuration
//! with |g_i(q)| ≤ Tc_i for all joints (g the gravity torques with rotor masses). For the seed's
//! pendulums (Tc = 0.9 N·m link side) that band is, about hanging down:
//! `pendulum1`: |q₁ + π/2| ≤ asin(0.9 / 49.05) = 0.0184 rad;
//! `pendulum3`: |q₁ + π/2| ≤ 0.0082, |q₂| ≤ 0.0155, |q₃| ≤ 0.026 rad (q mod 2π; the tip link may
//! whirl several turns before it settles). The workspace's integration tests drop both from
//! q₀ = 0 with zero torque under RK4 (pendulum1 at Δt = 1 ms for 250 s; pendulum3, whose motion
//! is chaotic, at Δt = 2 ms for 600 s) and check that every joint is stuck at least 10 s before
//! the end, inside the band, and never moves again; that the total energy never rises from one
//! sample to the next (by more than 1e-9 J); and that the energy balance closes to 1e-8 of the
//! dissipated energy. The example `seed_pendulums` prints the rest times and energies of such
//! a run.
//!
//! ## The seed's step Δt = 0.5 s
//! The seed integrates with semi-implicit Euler and Δt = 0.5 s. For `pendulum1` that is stable:
//! the reflected rotor inertia G²·Jm = 50 kg·m² makes M = 65 kg·m², ω = √(49.05/65) ≈ 0.87 rad/s
//! and ω·Δt ≈ 0.43 < 2; the energy error is that of a first-order method, bounded (the test keeps
//! the total energy within 20 % of the 49 J swing above its initial value over 600 s), and the
//! pendulum comes to rest inside the band. For `pendulum3` it is **unstable**: the energy grows
//! and the state overflows within the first 200 steps (100 s), which the simulator reports as
//! [`SimError::NonFinite`] naming the step (test `seed_step_half_second_semi_implicit_euler`).
//! Use RK4 at Δt = 1–2 ms (the tested setting), or Dormand–Prince.
//!
//! [Karnopp 1985]: https://doi.org/10.1115/1.3140698
//!
//! # Units and frames
//! SI units (m, rad, s, kg, N, N·m, J); joint vectors of length n = `robot.dof()`; torques link
//! side; gravity the robot's vector in the world frame. Energies: kinetic ½·q̇ᵀ·M·q̇ and
//! potential −Σ m·gᵀ·p_com of links and rotors (rnea-dynamics).
//!
//! # Example
//! ```
//! use dh_model::Robot;
//! use fdyn_sim::{Integrator, SimOptions, Simulator, ZeroTorque};
//!
//! // the seed's pendulum, let go from the horizontal: it falls and settles hanging down
//! let pendulum = Robot::builtin("pendulum1")?;
//! let opts = SimOptions {
//!     integrator: Integrator::Rk4,
//!     dt: 2e-3,
//!     duration: 200.0,
//!     record_every: 500,
//!     ..SimOptions::default()
//! };
//! let mut sim = Simulator::new(&pendulum, opts)?;
//! let traj = sim.simulate(&[0.0], &[0.0], &mut ZeroTorque)?;
//! let last = traj.last();
//! assert!(sim.stuck()[0] && traj.qd(last)[0] == 0.0);
//! assert!((traj.q(last)[0] + std::f64::consts::FRAC_PI_2).abs() < 0.0184);
//! let mut csv = Vec::new();
//! traj.write_csv(&mut csv)?;
//! assert!(String::from_utf8(csv)?.starts_with("t,q1,qd1,qdd1,tau1,kinetic,potential,dissipated\n"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod actuation;
mod dopri5;
mod error;
mod euler;
mod integrator;
mod rk4;
mod semi_implicit;
mod simulator;
mod stick_slip;
mod trajectory;

pub use actuation::{Actuation, ComputedTorque, ConstantTorque, PdController, ZeroTorque};
pub use error::SimError;
pub use integrator::{Dopri5Options, Integrator};
pub use rnea_dynamics::{DynamicsError, FdMethod, Motors, RneaOptions};
pub use simulator::{SimOptions, Simulator};
pub use trajectory::Trajectory;

pub use simulator::{MAX_STEPS, MAX_TRAJECTORY_BYTES};
pub use trajectory::Sample;

// What a simulation needs from the crates below: the robot model and its errors, and those
// crates themselves (`fdyn_sim::dh_model`, `fdyn_sim::rnea_dynamics`, `fdyn_sim::linalg`), so
// that depending on fdyn-sim alone is enough.
pub use dh_model::{self, ModelError, Robot};
pub use {linalg, rnea_dynamics};

/// The workspace README, so that its Rust examples are compiled and run exactly as shown.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

/// `docs/crates.md`, so that its Rust examples are compiled and run exactly as shown.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/crates.md")]
pub struct CratesDocDoctests;
