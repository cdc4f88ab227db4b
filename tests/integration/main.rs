//! Cross-crate integration tests: one binary, a module per area, and a `regression` module
//! whose tests are named after what broke.

mod dynamics;
mod kinematics;
mod regression;
