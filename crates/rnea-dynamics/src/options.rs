use dh_model::Terms;

/// Which motor rotors the dynamics include.
///
/// `None` is the rigid links alone (the reference data's `tau_rigid`, `M_rigid`,
/// `qdd_fd_rigid`). `Model` adds the robot's rotors as its
/// [`rotor_model`](dh_model::Robot::rotor_model) says: the reflected inertia G²·Jm, or
/// Siciliano's full rotor model (spin coupled with the carrying link's rotation, gyroscopic
/// terms), rotor masses included in both (`tau`, `M`, `gravity_torque`, `coriolis_torque`,
/// `qdd_fd`, `kinetic_energy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Motors {
    /// Rigid links only: no rotor inertia, no rotor mass.
    None,
    /// The robot's rotors per its rotor model, rotor masses included.
    #[default]
    Model,
}

/// What [`rnea`](crate::rnea) includes besides the inertial terms of the links.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RneaOptions {
    /// Gravity (the robot's [`gravity`](dh_model::Robot::gravity), world frame) enters as a
    /// base acceleration of −g.
    pub gravity: bool,
    /// Add the joints' link-side friction `(G²·B + B_link)·q̇ + Tc(q̇)`.
    pub friction: bool,
    /// Which rotors to include.
    pub motors: Motors,
}

impl RneaOptions {
    /// Gravity, friction and the robot's rotors: the reference data's `tau`.
    pub const FULL: Self = Self { gravity: true, friction: true, motors: Motors::Model };
    /// Gravity, rigid links only, no friction: the reference data's `tau_rigid`.
    pub const RIGID: Self = Self { gravity: true, friction: false, motors: Motors::None };
    /// Neither gravity nor friction, with the robot's rotors: inertial and velocity terms only
    /// (`coriolis_torque` at q̈ = 0, the mass-matrix columns at q̇ = 0).
    pub const INERTIAL: Self = Self { gravity: false, friction: false, motors: Motors::Model };
}

impl RneaOptions {
    /// The options of a quantity's terms: [`RneaOptions::FULL`] or [`RneaOptions::RIGID`].
    #[must_use]
    pub const fn of(terms: Terms) -> Self {
        match terms {
            Terms::Full => Self::FULL,
            Terms::Rigid => Self::RIGID,
        }
    }
}

impl Default for RneaOptions {
    /// [`RneaOptions::FULL`].
    fn default() -> Self {
        Self::FULL
    }
}
