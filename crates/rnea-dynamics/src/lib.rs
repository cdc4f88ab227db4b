//! Inverse and forward dynamics of serial robots described by DH tables: the terms of
//! `M(q)·q̈ + C(q,q̇)·q̇ + g(q) + τ_f(q̇) = τ` for any robot [`dh_model`] accepts (standard and
//! modified DH, revolute and prismatic joints, rotors, friction).
//!
//! * [`rnea`]: recursive Newton–Euler (Siciliano et al. 2009, §7.5) in local link frames,
//!   optionally with an end-effector wrench ([`rnea_with_wrench`]); the joint reactions of
//!   its backward pass stay readable in the workspace.
//! * [`mass_matrix_rnea`]: M(q) from n RNEA columns (current q, q̇ = 0, q̈ = e_i).
//! * [`bias_torques`], [`gravity_torques`], [`coriolis_torques`]: τ′ = C·q̇ + g (+ τ_f), g(q),
//!   C(q,q̇)·q̇.
//! * [`crba`]: M(q) by the composite-rigid-body algorithm (Featherstone 2008, ch. 6).
//! * [`aba`]: forward dynamics q̈(q, q̇, τ) by the articulated-body algorithm (Featherstone
//!   2008, ch. 7), O(n): rigid links, reflected rotor inertia (armature) and rotor masses;
//!   Siciliano's full rotor model is refused ([`aba_supports`]), never ignored.
//! * [`forward_dynamics`]: q̈ by a method chosen at run time ([`FdMethod`]): the ABA, CRBA +
//!   Cholesky ([`FdMethod::Crba`]) or RNEA columns + Cholesky ([`FdMethod::RneaColumns`], the
//!   method of the Advanced Robotics report this project reproduces, solved with M instead of
//!   inverting it),
//!   all in one [`FdWorkspace`]; they agree to 1e-10 with each other and with the reference
//!   data's `qdd_fd`.
//! * [`coriolis_matrix`]: C(q,q̇) of the Christoffel symbols, `Ṁ − 2C` skew-symmetric.
//! * [`kinetic_energy`], [`potential_energy`]: energies of links and rotors.
//! * [`Planar3`]: the closed-form Lagrangian model of the 3-link planar arm (the seed's
//!   Question 3, derived correctly), an independent check.
//! * [`friction_torques`]: the link-side friction law alone.
//! * [`rnea_derivatives`]: ∂τ/∂q, ∂τ/∂q̇ analytically (one local-frame recursion, O(n²)
//!   base-frame dot products); [`forward_dynamics_derivatives`]: ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = M⁻¹;
//!   [`linearize`]: A, B of ẋ = f(x, τ). Their buffers: [`DerivativesWorkspace`].
//!
//! Model/Data split: the [`Robot`](dh_model::Robot) is immutable, a [`DynamicsWorkspace`]
//! built once from it holds every buffer; the algorithms return borrows into it and never
//! allocate. Every algorithm shares one spatial layer in local DH link frames and one source
//! of DH steps (the sines and cosines of all joints, computed once per call). Every entry
//! point checks lengths and finiteness and returns a [`DynamicsError`] (bad input as
//! [`DynamicsError::Input`], a [`linalg::InputError`]); the `_unchecked` twins take the same
//! arguments, skip the checks and return the same borrow, for hot loops.
//!
//! # Conventions
//! SI units (m, rad, s, kg, N, N·m); joint vectors of length n = `robot.dof()`; torques are
//! link side (what must act at joint i). Gravity is the robot's gravity vector in the world
//! frame (`T = base·A_1⋯A_n·tool`), entering the recursion as a base acceleration of −g.
//! [`Motors::None`] is the rigid links alone (the reference data's `tau_rigid`, `M_rigid`);
//! [`Motors::Model`] adds the rotors per the robot's rotor model: reflected inertia G²·Jm,
//! or Siciliano's full rotor model (rotor i on link i−1, angular velocity
//! `ω_{i−1} + G_i·q̇_i·z_mi`, gyroscopic coupling), rotor masses as point masses on link i−1
//! in both (the ROTORS paragraph of the reference data).
//!
//! # Performance
//! Every recursion runs in the local DH link frames: one sin/cos per joint (all joints in one
//! vectorised pass, `linalg::fast_sin_cos_slice`, fdlibm kernels), the DH rotation
//! `Rz(θ)·Rx(α)` (or `Rx(α)·Rz(θ)`) applied to vectors and symmetric inertias without forming
//! matrices (`Rx(α)` of α = 0, ±π/2, π as the identity or a swap), link bodies (rotor masses
//! and full-model rotor inertias folded in) derived once from the robot, the rotor spin terms
//! skipped unless some rotor is coupled. RNEA, CRBA and the ABA are written once over the
//! number type (`rnea_kernel`, `crba_kernel`, `aba_kernel` over `linalg::Real`): the entry
//! points here run them at `f64`, the `batch` crate on SIMD lanes of many states. The RNEA-column mass matrix drops the terms that vanish at
//! q̇ = 0 and for the links before the accelerated joint (still n passes, O(n²) in all, a
//! fraction of the multiplies of n full RNEA calls); the CRBA carries all columns together (independent transforms)
//! and, for long chains, projects in the base frame ([`BASE_FRAME_FROM`]).
//!
//! # Example
//! ```
//! use dh_model::Robot;
//! use rnea_dynamics::{DynamicsWorkspace, Motors, RneaOptions, mass_matrix_rnea, rnea};
//!
//! let puma = Robot::builtin("puma560")?;
//! let mut ws = DynamicsWorkspace::new(&puma);
//! let q = [0.1, 0.7, -0.4, 0.1, 0.5, 0.0];
//! let qd = [0.2, -0.1, 0.3, 0.0, 0.5, -1.0];
//! let qdd = [1.0, 0.0, -0.5, 0.2, 0.0, 0.3];
//! let tau = rnea(&puma, &mut ws, &q, &qd, &qdd, RneaOptions::FULL)?.to_vec();
//!
//! // τ = M(q)·q̈ + bias(q, q̇)
//! let m = mass_matrix_rnea(&puma, &mut ws, &q, Motors::Model)?.to_owned();
//! let bias = rnea(&puma, &mut ws, &q, &qd, &[0.0; 6], RneaOptions::FULL)?;
//! for i in 0..6 {
//!     let mqdd: f64 = (0..6).map(|j| m[(i, j)] * qdd[j]).sum();
//!     assert!((mqdd + bias[i] - tau[i]).abs() < 1e-10);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod aba;
mod coriolis;
mod crba;
mod derivatives_workspace;
mod dh_variables;
mod energy;
mod error;
mod fd_derivatives;
mod fd_workspace;
mod forward;
mod friction;
mod lagrange3;
mod mass_rnea;
mod matmul;
mod options;
mod rnea;
mod rnea_derivatives;
mod spatial;
mod spd_inverse;
mod workspace;

pub use aba::{AbaData, AbaModel, aba, aba_kernel, aba_supports, aba_unchecked, subtract_friction};
pub use coriolis::coriolis_matrix;
pub use crba::{BASE_FRAME_FROM, CrbaData, CrbaModel, crba, crba_kernel, crba_unchecked};
pub use derivatives_workspace::DerivativesWorkspace;
pub use dh_variables::DhVariables;
pub use energy::{kinetic_energy, potential_energy};
pub use error::DynamicsError;
pub use fd_derivatives::{
    FdDerivatives, Linearization, forward_dynamics_derivatives, forward_dynamics_derivatives_unchecked, linearize,
};
pub use fd_workspace::FdWorkspace;
pub use forward::{FdMethod, forward_dynamics, forward_dynamics_core, forward_dynamics_unchecked};
pub use friction::friction_torques;
pub use lagrange3::Planar3;
pub use mass_rnea::{mass_matrix_rnea, mass_matrix_rnea_unchecked};
pub use options::{Motors, RneaOptions};
pub use rnea::{
    EndEffectorWrench, RneaInputs, RneaModel, RneaSink, bias_torques, bias_torques_unchecked, coriolis_torques,
    gravity_torques, joint_local_torques, rnea, rnea_kernel, rnea_unchecked, rnea_with_wrench,
};
pub use rnea_derivatives::{RneaDerivatives, rnea_derivatives, rnea_derivatives_unchecked};
pub use workspace::DynamicsWorkspace;
