//! Cross-crate integration tests: one binary, a module per area, and a `regression` module
//! whose tests are named after what broke.

mod dynamics;
mod ik;
mod kinematics;
mod regression;
mod simulation;
mod urdf;
