//! Forward kinematics and geometric Jacobians of DH robots.
//!
//! Model/Data split: the [`Robot`](dh_model::Robot) is immutable, a [`KinematicsWorkspace`]
//! built once from it holds every frame and the Jacobian; [`forward_kinematics`] and
//! [`jacobian`] fill it and never allocate. The frame recursion is written once over the
//! number type ([`fk_kernel`] over `linalg::Real`): these entry points run it at `f64`, the
//! `batch` crate on SIMD lanes of many configurations.
//!
//! # Conventions
//! Frames and vectors in the world (base) frame unless stated; `T = base·A_1⋯A_n·tool`;
//! Jacobian rows `[vx, vy, vz, ωx, ωy, ωz]` (linear velocity of the tool-frame origin, then
//! angular velocity); units m, rad, s.
//!
//! # Example
//! ```
//! use dh_model::Robot;
//! use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
//!
//! let puma = Robot::builtin("puma560")?;
//! let mut ws = KinematicsWorkspace::new(&puma);
//! let q = [0.0, 0.7, -0.4, 0.1, 0.5, 0.0];
//! let t = forward_kinematics(&puma, &mut ws, &q)?;
//! println!("end effector at {}", t.translation);
//! let j = jacobian(&puma, &mut ws, &q)?;
//! assert_eq!((j.nrows(), j.ncols()), (6, 6));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod error;
mod fk;
mod jacobian;
mod workspace;

pub use error::KinematicsError;
pub use fk::{
    FkJoint, FkSink, dh_compose, dh_step, end_effector_pose, fk_kernel, forward_kinematics,
    forward_kinematics_unchecked, jacobian_column, point_in_world,
};
pub use jacobian::{jacobian, jacobian_ee, jacobian_unchecked};
pub use workspace::KinematicsWorkspace;
