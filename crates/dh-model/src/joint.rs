use linalg::{DMat3, DVec3};

/// DH convention of a whole robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// Standard (distal) DH: `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)`; frame {i} sits at the
    /// distal end of link i, joint i moves about/along z_{i−1}.
    #[default]
    Standard,
    /// Modified (proximal, Craig) DH: `A_i = Tx(a_{i−1})·Rx(α_{i−1})·Rz(θ_i)·Tz(d_i)`, with
    /// Craig's a_{i−1}, α_{i−1} stored on joint i; frame {i} sits on joint i, which moves
    /// about/along z_i.
    Modified,
}

/// Joint type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointType {
    /// θ_i = q_i + offset_i (radians).
    #[default]
    Revolute,
    /// d_i = q_i + offset_i (metres).
    Prismatic,
}

/// How motor rotors enter the dynamics (see the reference data's ROTORS paragraph).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotorModel {
    /// Rotor spin energy ½·Jm·(G·q̇_i)²: the reflected diagonal inertia G²·Jm (Corke,
    /// Pinocchio's armature). Rotor masses are point masses on link i−1.
    #[default]
    Reflected,
    /// Siciliano's full rotor model: rotor spin ½·Jm·(z_mi·ω_{i−1} + G·q̇_i)², adding the
    /// coupling with link i−1's rotation and the gyroscopic terms.
    Full,
}

/// Mass properties of one link, in its own frame {i}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    /// Mass m_i (kg), ≥ 0.
    pub mass: f64,
    /// Centre of mass r_i (m) in frame {i}, relative to the origin of {i}.
    pub com: DVec3,
    /// Inertia I_i (kg·m²) about the centre of mass, axes parallel to frame {i}; symmetric,
    /// positive semi-definite. Used as N = I·ω̇ + ω × (I·ω).
    pub inertia: DMat3,
}

/// Motor, gearbox and friction of one joint.
///
/// Motor-side parameters follow Corke's convention (as the reference data); link-side friction
/// coefficients are an alternative way to write friction, and both add up:
/// `friction(q̇) = (G²·B + B_link)·q̇ + |G|·Tc(q̇) + Tc_link(q̇)` with `Tc = Tc⁺` for q̇ > 0,
/// `Tc⁻` for q̇ < 0 and 0 at q̇ = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Rotor inertia Jm about its spin axis (kg·m², motor side), ≥ 0.
    pub motor_inertia: f64,
    /// Rotor mass m_m (kg): a point mass on joint i's axis carried by link i−1, ≥ 0.
    pub motor_mass: f64,
    /// Gear ratio G (motor motion = G·joint motion); non-zero, may be negative.
    pub gear_ratio: f64,
    /// Viscous friction B (motor side, N·m·s/rad), ≥ 0.
    pub viscous: f64,
    /// Coulomb friction [Tc⁺, Tc⁻] (motor side, N·m), Tc⁺ ≥ 0 ≥ Tc⁻.
    pub coulomb: [f64; 2],
    /// Viscous friction on the link side (N·m·s/rad or N·s/m), ≥ 0.
    pub link_viscous: f64,
    /// Coulomb friction on the link side [Tc⁺, Tc⁻] (N·m or N), Tc⁺ ≥ 0 ≥ Tc⁻.
    pub link_coulomb: [f64; 2],
}

impl Default for Drive {
    fn default() -> Self {
        Self {
            motor_inertia: 0.0,
            motor_mass: 0.0,
            gear_ratio: 1.0,
            viscous: 0.0,
            coulomb: [0.0; 2],
            link_viscous: 0.0,
            link_coulomb: [0.0; 2],
        }
    }
}

/// One validated joint with its link: DH row, limits, inertia, drive.
///
/// Built by [`Robot::new`](crate::Robot::new) from a [`JointSpec`](crate::JointSpec); read-only.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub(crate) name: String,
    pub(crate) kind: JointType,
    pub(crate) a: f64,
    pub(crate) alpha: f64,
    pub(crate) d: f64,
    pub(crate) theta: f64,
    pub(crate) offset: f64,
    pub(crate) qlim: Option<[f64; 2]>,
    pub(crate) velocity_limit: Option<f64>,
    pub(crate) effort_limit: Option<f64>,
    pub(crate) link: LinkInertia,
    pub(crate) drive: Drive,
    // derived once at construction
    pub(crate) cos_alpha: f64,
    pub(crate) sin_alpha: f64,
    pub(crate) viscous_total: f64,
    pub(crate) coulomb_total: [f64; 2],
}

impl Joint {
    /// Joint name (`"q1"`, `"q2"` … unless the file names it).
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Revolute or prismatic.
    #[must_use]
    pub fn kind(&self) -> JointType {
        self.kind
    }
    /// `true` for a revolute joint.
    #[must_use]
    pub fn is_revolute(&self) -> bool {
        self.kind == JointType::Revolute
    }
    /// DH link length a (m); for modified DH Craig's a_{i−1}.
    #[must_use]
    pub fn a(&self) -> f64 {
        self.a
    }
    /// DH link twist α (rad); for modified DH Craig's α_{i−1}.
    #[must_use]
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
    /// cos α, computed once.
    #[must_use]
    pub fn cos_alpha(&self) -> f64 {
        self.cos_alpha
    }
    /// sin α, computed once.
    #[must_use]
    pub fn sin_alpha(&self) -> f64 {
        self.sin_alpha
    }
    /// DH offset d (m) of a revolute joint (unused for a prismatic joint: 0).
    #[must_use]
    pub fn d(&self) -> f64 {
        self.d
    }
    /// DH angle θ (rad) of a prismatic joint (unused for a revolute joint: 0).
    #[must_use]
    pub fn theta(&self) -> f64 {
        self.theta
    }
    /// Offset added to q before any kinematics or dynamics (rad or m).
    #[must_use]
    pub fn offset(&self) -> f64 {
        self.offset
    }
    /// Limits [min, max] on the user coordinate q (before the offset), or `None`.
    /// Informational: no algorithm clips to them except the IK solver when asked to.
    #[must_use]
    pub fn qlim(&self) -> Option<[f64; 2]> {
        self.qlim
    }
    /// Largest joint speed |q̇| (rad/s or m/s), or `None`. Informational (URDF `<limit velocity>`).
    #[must_use]
    pub fn velocity_limit(&self) -> Option<f64> {
        self.velocity_limit
    }
    /// Largest joint torque or force |τ| (N·m or N), or `None`. Informational (URDF
    /// `<limit effort>`).
    #[must_use]
    pub fn effort_limit(&self) -> Option<f64> {
        self.effort_limit
    }
    /// Link mass properties.
    #[must_use]
    pub fn link(&self) -> &LinkInertia {
        &self.link
    }
    /// Motor, gear and friction parameters.
    #[must_use]
    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    /// The joint's DH variables at coordinate `q`: `(θ_i, d_i)` with the offset added to
    /// whichever of them the joint moves.
    #[inline]
    #[must_use]
    pub fn dh_variables(&self, q: f64) -> (f64, f64) {
        match self.kind {
            JointType::Revolute => (q + self.offset, self.d),
            JointType::Prismatic => (self.theta, q + self.offset),
        }
    }

    /// Reflected rotor inertia G²·Jm (link side, kg·m²).
    #[inline]
    #[must_use]
    pub fn reflected_inertia(&self) -> f64 {
        self.drive.gear_ratio * self.drive.gear_ratio * self.drive.motor_inertia
    }

    /// Effective link-side viscous coefficient G²·B + B_link.
    #[inline]
    #[must_use]
    pub fn viscous_link_side(&self) -> f64 {
        self.viscous_total
    }

    /// Effective link-side Coulomb levels [|G|·Tc⁺ + Tc⁺_link, |G|·Tc⁻ + Tc⁻_link].
    #[inline]
    #[must_use]
    pub fn coulomb_link_side(&self) -> [f64; 2] {
        self.coulomb_total
    }

    /// Link-side friction torque (force) at joint velocity `qd`, which opposes motion and is
    /// added to the required torque: `(G²B + B_link)·q̇ + Tc(q̇)`, with the Coulomb level Tc⁺
    /// for q̇ > 0, Tc⁻ for q̇ < 0 and 0 for q̇ = 0 (no stiction).
    #[inline]
    #[must_use]
    pub fn friction(&self, qd: f64) -> f64 {
        let coulomb = if qd > 0.0 {
            self.coulomb_total[0]
        } else if qd < 0.0 {
            self.coulomb_total[1]
        } else {
            0.0
        };
        self.viscous_total * qd + coulomb
    }

    /// `true` if the joint has any friction.
    #[must_use]
    pub fn has_friction(&self) -> bool {
        self.viscous_total != 0.0 || self.coulomb_total != [0.0, 0.0]
    }
}
