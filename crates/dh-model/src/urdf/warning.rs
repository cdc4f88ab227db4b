//! What a URDF load accepted but a person should know: [`UrdfWarning`].

use crate::error::Shortest;

/// Something a URDF load accepted that a person should know about, kept in
/// [`UrdfReport::warnings`](super::UrdfReport::warnings). The robot is loaded either way.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum UrdfWarning {
    /// A link fixed to the root (merged into the base, or locked off the chain without moving
    /// with any DH joint) has a negative mass. Its mass properties take no part in the
    /// dynamics and were dropped; on a link that moves this is
    /// [`UrdfError::NegativeMass`](super::UrdfError::NegativeMass).
    StaticNegativeMass {
        /// The link.
        link: String,
        /// The mass (kg).
        mass: f64,
    },
    /// A link fixed to the root has an inertia with a negative principal moment beyond
    /// rounding (below −1e−12 of its largest entry). It takes no part in the dynamics and was
    /// dropped; on a link that moves this is
    /// [`UrdfError::InertiaNotPositiveSemidefinite`](super::UrdfError::InertiaNotPositiveSemidefinite).
    StaticInertiaNotPositiveSemidefinite {
        /// The link.
        link: String,
        /// The most negative principal moment (kg·m²).
        eigenvalue: f64,
    },
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfWarning::StaticNegativeMass { link, mass } => write!(
                f,
                "link `{link}`: <mass value> is negative ({} kg); the link is fixed to the root, \
                 takes no part in the dynamics and is ignored",
                Shortest(*mass)
            ),
            UrdfWarning::StaticInertiaNotPositiveSemidefinite { link, eigenvalue } => write!(
                f,
                "link `{link}`: <inertia> has a negative principal moment ({eigenvalue:.6e} kg·m²); the link is \
                 fixed to the root, takes no part in the dynamics and is ignored"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warnings_name_the_link_and_the_value() {
        let w = UrdfWarning::StaticNegativeMass { link: "antenna".into(), mass: -1e-6 };
        assert_eq!(
            w.to_string(),
            "link `antenna`: <mass value> is negative (-1e-6 kg); the link is fixed to the root, takes no part in the \
             dynamics and is ignored"
        );
        let w = UrdfWarning::StaticInertiaNotPositiveSemidefinite { link: "antenna".into(), eigenvalue: -3.5e-8 };
        assert!(
            w.to_string().starts_with("link `antenna`: <inertia> has a negative principal moment (-3.500000e-8"),
            "{w}"
        );
    }
}
