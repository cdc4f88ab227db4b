//! Denavit–Hartenberg robot models: the immutable [`Robot`] every serialink algorithm reads.
//!
//! A robot is a chain of [`Joint`]s, each a DH row (standard or modified convention),
//! a joint type, an offset and limits, a link inertia ([`LinkInertia`]) and a drive
//! ([`Drive`]: rotor inertia and mass, gear ratio, viscous and Coulomb friction), plus
//! gravity and base/tool transforms. Robots come from robot files (TOML or JSON, one schema:
//! [`RobotSpec`]; every file of the reference data loads unchanged), from the toolbox matrix
//! form ([`Robot::from_dh_matrix`]), from code, by name ([`Robot::builtin`]), or from any
//! serial chain of a URDF with an exact DH extraction ([`Robot::from_urdf`], rules in
//! [`urdf`]); [`Robot::to_urdf`] writes any robot as a URDF.
//!
//! # Conventions
//! SI units and radians throughout. Standard DH: `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)`;
//! modified (Craig): `A_i = Tx(a_{i−1})·Rx(α_{i−1})·Rz(θ_i)·Tz(d_i)` with Craig's a_{i−1},
//! α_{i−1} stored on joint i. Revolute: θ_i = q_i + offset_i; prismatic: d_i = q_i + offset_i.
//! `T = base·A_1⋯A_n·tool`. Link inertia about the centre of mass, in frame {i}. Drive
//! parameters are motor side (Corke): reflected inertia G²·Jm, link-side friction
//! `G²·B·q̇ + |G|·Tc(q̇)`; link-side coefficients may be given directly. Rotors follow the
//! ROTORS paragraph of the reference data (`rotor_model`, `motor_mass`).
//!
//! # Example
//! ```
//! use dh_model::Robot;
//! let puma = Robot::builtin("puma560")?;
//! assert_eq!(puma.dof(), 6);
//! assert_eq!(puma.warnings().len(), 2); // two links break the triangle inequality
//!
//! let arm = Robot::from_toml_str(r#"
//!     name = "two-link"
//!     gravity = [0.0, -9.81, 0.0]
//!     [[joints]]
//!     a = 1.0
//!     mass = 2.0
//!     [[joints]]
//!     type = "prismatic"
//!     qlim = [0.0, 0.5]
//! "#)?;
//! assert_eq!(arm.dof(), 2);
//!
//! let typo = Robot::from_toml_str("[[joints]]\nmasss = 1.0\n").unwrap_err();
//! assert!(typo.to_string().contains("line 2"));
//! # Ok::<(), dh_model::ModelError>(())
//! ```
#![warn(missing_docs)]

mod builtin;
mod error;
mod file;
mod joint;
mod matlab;
mod principal;
mod quantity;
mod reference;
mod robot;
mod robot_arg;
mod spec;
mod toml_text;
pub mod urdf;
mod validate;

pub use builtin::{BUILTIN_NAMES, MAX_PLANAR_JOINTS, PlanarParams, builtin_names, pendulum_spec, planar_spec};
pub use error::{Location, ModelError, ModelWarning};
pub use file::{parse_json, parse_toml, read_spec};
pub use joint::{Convention, Drive, Joint, JointType, LinkInertia, RotorModel};
pub use quantity::{Input, Quantity, Shape, Terms};
pub use reference::{RefValue, ReferenceCase, ReferenceFile, load_reference, parse_reference};
pub use robot::Robot;
pub use robot_arg::{RobotArg, is_urdf_file, names_a_file};
pub use spec::{CoulombSpec, InertiaSpec, JointSpec, RobotSpec};
pub use urdf::{SERIALINK_NS, UrdfError, UrdfImport, UrdfOptions, UrdfReport, UrdfWarning, load_urdf, load_urdf_str};
pub use validate::symmetric_eigenvalues;
