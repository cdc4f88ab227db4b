//! Iterative inverse kinematics of DH robots.
//!
//! Two iteration rules behind one [`IkSolver`]:
//!
//! * **The seed's damped least squares** ([`Method::Dls`], preset [`IkOptions::seed`]):
//!   `q(t+1) = q(t) + q̇·Δt`, `q̇ = J*·K·e + (I − J*·J)·q̇₀`, `J* = Jᵀ(J·Jᵀ + k²·I)⁻¹`,
//!   `q̇₀ = q_des − q` (Siciliano, Sciavicco, Villani, Oriolo, *Robotics: Modelling, Planning
//!   and Control*, 2009, §3.7 and §3.5.4), with k = 0.3, K = I, Δt = 0.05 s, stop at ‖e‖ < 0.5.
//!   The secondary goal (the seed's flag Mq) is [`IkOptions::secondary_goal`].
//! * **Levenberg–Marquardt** ([`Method::LevenbergMarquardt`], the default and
//!   [`IkOptions::precise`]): Gauss–Newton steps on the 6 × 6 damped system with Sugihara's
//!   damping λ = w·E + w_n (Sugihara 2011, IEEE T-RO 27(5)), step acceptance, projection onto
//!   the joint limits and random restarts inside them when an attempt stalls.
//!
//! Tasks ([`Target`]): the planar task (x, y, φ) with rows vx, vy, ωz and the angle error
//! wrapped to (−π, π]; position only; the full 6-D pose, whose orientation error is the
//! axis–angle vector of `R_des·R_eᵀ`; any subset of the six rows ([`TaskMask`]).
//!
//! # Conventions
//! World (base) frame; the end effector is the tool-frame origin and axes of
//! `T = base·A_1⋯A_n·tool`; Jacobian rows `[vx, vy, vz, ωx, ωy, ωz]` as in the `kinematics`
//! crate; units m, rad, s. Position errors in m, orientation errors in rad.
//!
//! # Results
//! A solve never panics and never loops forever: it returns an [`IkResult`] with the final
//! (or best) configuration, an [`IkStatus`] (converged after k iterations, iteration limit
//! with the best error, stalled, non-finite), the [`TaskError`] norms and, on request, the
//! [`Trajectory`] of iterates (one row per iteration, the seed's `q_new`). Bad input (wrong
//! lengths, NaN, a non-rotation) is an [`IkError`].
//!
//! # Example
//! ```
//! use dh_model::Robot;
//! use ik_solver::{IkOptions, IkSolver, Target};
//! use kinematics::end_effector_pose;
//!
//! // the seed's 3-link experiment: planar target (x, y, φ), secondary goal q_des
//! let planar3 = Robot::builtin("planar3")?;
//! let mut seed = IkSolver::new(&planar3, IkOptions::seed())?;
//! let r = seed.solve_with_secondary(&planar3, &Target::planar(2.0, 2.0, std::f64::consts::FRAC_PI_2),
//!     &[0.0; 3], &[0.0, std::f64::consts::FRAC_PI_2, 0.0])?;
//! assert!(r.converged() && r.error.norm < 0.5);
//! println!("{} iterates to animate", r.trajectory.unwrap().len());
//!
//! // a 6-D pose of the Puma 560 to 1e-9 m and rad
//! let puma = Robot::builtin("puma560")?;
//! let goal = end_effector_pose(&puma, &[0.3, 0.8, -0.6, 0.2, 0.9, -0.4])?;
//! let mut fast = IkSolver::new(&puma, IkOptions::precise())?;
//! let r = fast.solve(&puma, &Target::pose(goal), &[0.0; 6])?;
//! assert!(r.converged() && r.error.position < 1e-9 && r.error.orientation < 1e-9);
//! assert!(puma.within_limits(&r.q));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod damped;
mod dls;
mod error;
mod limits;
mod lm;
mod options;
mod result;
mod solver;
mod task;
mod workspace;

pub use error::IkError;
pub use options::{DlsParams, IkOptions, LmParams, Method, Tolerance};
pub use result::{IkOutcome, IkResult, IkStatus, Trajectory};
pub use solver::{IkSolver, solve_ik};
pub use task::{Target, TaskError, TaskMask, task_error, wrap_angle};
