//! Forward dynamics and time integration of DH serial robots.
#![warn(missing_docs)]

mod aba;
mod actuation;
mod dopri5;
mod error;
mod euler;
mod fd_crba;
mod fd_rnea;
mod forward;
mod integrator;
mod rk4;
mod semi_implicit;
mod simulator;
mod stick_slip;
mod trajectory;
mod workspace;

pub use aba::{AbaWorkspace, aba, aba_supports, aba_unchecked};
pub use actuation::{Actuation, ComputedTorque, ConstantTorque, PdController, ZeroTorque};
pub use error::SimError;
pub use fd_crba::{fd_crba, fd_crba_unchecked};
pub use fd_rnea::{fd_rnea_columns, fd_rnea_columns_unchecked};
pub use forward::{AUTO_ABA_MIN_DOF, FdMethod, forward_dynamics, forward_dynamics_unchecked};
pub use integrator::{Dopri5Options, Integrator};
pub use rnea_dynamics::{Motors, RneaOptions};
pub use simulator::{SimOptions, Simulator};
pub use trajectory::Trajectory;
pub use workspace::FdWorkspace;
