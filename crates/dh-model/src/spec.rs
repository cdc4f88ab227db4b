//! The robot-file schema, shared by TOML and JSON (and by robots built in code).
//!
//! A spec is plain data with every field public; [`Robot::new`](crate::Robot::new) validates it.
//! Unknown keys are errors (a typo like `masss` is reported with its line and column), except
//! the documentation keys of the reference-data format (`source`, `notes`, `conventions`,
//! `max_rel_diff_vs_pinocchio`, `cases`), which are accepted and ignored.

use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};

use crate::{Convention, JointType, RotorModel};

/// A whole robot as written in a robot file.
///
/// ```toml
/// name = "two-link"
/// convention = "standard"          # or "modified"
/// gravity = [0.0, -9.81, 0.0]      # m/s², base frame
/// [[joints]]
/// a = 1.0
/// mass = 5.0
/// com = [-0.5, 0.0, 0.0]
/// inertia = [10.0, 10.0, 10.0]     # diagonal, or a 3×3 list of rows
/// [[joints]]
/// type = "prismatic"
/// qlim = [0.0, 0.5]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Robot name.
    #[serde(default)]
    pub name: String,
    /// DH convention of every joint (default `standard`).
    #[serde(default)]
    pub convention: Convention,
    /// Rotor model (default `reflected`).
    #[serde(default)]
    pub rotor_model: RotorModel,
    /// Gravitational acceleration in the base frame, m/s² (default [0, 0, −9.81]).
    #[serde(default = "default_gravity")]
    pub gravity: Vec<f64>,
    /// Base transform (4×4 rows), `T = base·A_1…A_n·tool`; identity when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<Vec<Vec<f64>>>,
    /// Tool transform (4×4 rows); identity when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tool: Option<Vec<Vec<f64>>>,
    /// One entry per joint, base to tip.
    pub joints: Vec<JointSpec>,
    /// Ignored (reference-data provenance).
    #[serde(default, skip_serializing)]
    pub source: Option<IgnoredAny>,
    /// Ignored (reference-data notes).
    #[serde(default, skip_serializing)]
    pub notes: Option<IgnoredAny>,
    /// Ignored (reference-data convention text).
    #[serde(default, skip_serializing)]
    pub conventions: Option<IgnoredAny>,
    /// Ignored (reference-data cross-check figures).
    #[serde(default, skip_serializing)]
    pub max_rel_diff_vs_pinocchio: Option<IgnoredAny>,
    /// Ignored (reference-data test cases; read them with your own schema).
    #[serde(default, skip_serializing)]
    pub cases: Option<IgnoredAny>,
}

fn default_gravity() -> Vec<f64> {
    vec![0.0, 0.0, -9.81]
}

fn one() -> f64 {
    1.0
}

/// A Coulomb friction level: one number `Tc` (symmetric: [Tc, −Tc]) or the pair [Tc⁺, Tc⁻].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CoulombSpec {
    /// Symmetric level Tc ≥ 0: Tc⁺ = Tc, Tc⁻ = −Tc.
    Symmetric(f64),
    /// [Tc⁺, Tc⁻] with Tc⁺ ≥ 0 ≥ Tc⁻.
    Pair(Vec<f64>),
}

impl Default for CoulombSpec {
    fn default() -> Self {
        CoulombSpec::Symmetric(0.0)
    }
}

/// A link inertia: the 3×3 matrix (list of rows) or its diagonal [Ixx, Iyy, Izz].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum InertiaSpec {
    /// Full 3×3 matrix, rows.
    Matrix(Vec<Vec<f64>>),
    /// Diagonal [Ixx, Iyy, Izz].
    Diagonal(Vec<f64>),
}

impl Default for InertiaSpec {
    fn default() -> Self {
        InertiaSpec::Diagonal(vec![0.0; 3])
    }
}

/// One joint and its link as written in a robot file. Every key is optional; the defaults
/// make a massless, frictionless revolute joint with zero DH parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Joint name (default `q<i>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `revolute` (default) or `prismatic`.
    #[serde(default, rename = "type")]
    pub kind: JointType,
    /// DH a (m); Craig's a_{i−1} for modified DH.
    #[serde(default)]
    pub a: f64,
    /// DH α (rad); Craig's α_{i−1} for modified DH.
    #[serde(default)]
    pub alpha: f64,
    /// DH d (m), fixed part for a revolute joint (must be 0 for a prismatic one, whose d is q).
    #[serde(default)]
    pub d: f64,
    /// DH θ (rad), fixed part for a prismatic joint (must be 0 for a revolute one).
    #[serde(default)]
    pub theta: f64,
    /// Offset added to q (rad or m).
    #[serde(default)]
    pub offset: f64,
    /// [min, max] of q, or absent/null for none.
    #[serde(default)]
    pub qlim: Option<Vec<f64>>,
    /// Largest joint speed (rad/s or m/s), > 0; absent for none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_limit: Option<f64>,
    /// Largest joint torque or force (N·m or N), > 0; absent for none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effort_limit: Option<f64>,
    /// Link mass (kg).
    #[serde(default)]
    pub mass: f64,
    /// Centre of mass in frame {i} (m).
    #[serde(default = "zero3")]
    pub com: Vec<f64>,
    /// Inertia about the centre of mass (kg·m²).
    #[serde(default)]
    pub inertia: InertiaSpec,
    /// Rotor inertia Jm (kg·m², motor side).
    #[serde(default)]
    pub motor_inertia: f64,
    /// Rotor mass (kg).
    #[serde(default)]
    pub motor_mass: f64,
    /// Gear ratio G (default 1).
    #[serde(default = "one")]
    pub gear_ratio: f64,
    /// Viscous friction B, motor side.
    #[serde(default)]
    pub viscous: f64,
    /// Coulomb friction, motor side.
    #[serde(default)]
    pub coulomb: CoulombSpec,
    /// Viscous friction, link side.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub link_viscous: f64,
    /// Coulomb friction, link side.
    #[serde(default, skip_serializing_if = "is_zero_coulomb")]
    pub link_coulomb: CoulombSpec,
}

fn zero3() -> Vec<f64> {
    vec![0.0; 3]
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn is_zero_coulomb(c: &CoulombSpec) -> bool {
    match c {
        CoulombSpec::Symmetric(v) => *v == 0.0,
        CoulombSpec::Pair(p) => p.iter().all(|v| *v == 0.0),
    }
}

impl Default for JointSpec {
    fn default() -> Self {
        Self {
            name: None,
            kind: JointType::Revolute,
            a: 0.0,
            alpha: 0.0,
            d: 0.0,
            theta: 0.0,
            offset: 0.0,
            qlim: None,
            velocity_limit: None,
            effort_limit: None,
            mass: 0.0,
            com: zero3(),
            inertia: InertiaSpec::default(),
            motor_inertia: 0.0,
            motor_mass: 0.0,
            gear_ratio: 1.0,
            viscous: 0.0,
            coulomb: CoulombSpec::default(),
            link_viscous: 0.0,
            link_coulomb: CoulombSpec::default(),
        }
    }
}

impl JointSpec {
    /// A revolute joint with DH parameters (a, α, d) and nothing else.
    #[must_use]
    pub fn revolute(a: f64, alpha: f64, d: f64) -> Self {
        Self { a, alpha, d, ..Default::default() }
    }

    /// A prismatic joint with DH parameters (a, α, θ) and nothing else.
    #[must_use]
    pub fn prismatic(a: f64, alpha: f64, theta: f64) -> Self {
        Self { kind: JointType::Prismatic, a, alpha, theta, ..Default::default() }
    }

    /// Sets the link's mass (kg), centre of mass (m, frame {i}) and inertia about it (rows).
    #[must_use]
    pub fn with_inertia(mut self, mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> Self {
        self.mass = mass;
        self.com = com.to_vec();
        self.inertia = InertiaSpec::Matrix(inertia.iter().map(|r| r.to_vec()).collect());
        self
    }

    /// Sets the joint limits on q.
    #[must_use]
    pub fn with_limits(mut self, min: f64, max: f64) -> Self {
        self.qlim = Some(vec![min, max]);
        self
    }

    /// Sets the offset added to q.
    #[must_use]
    pub fn with_offset(mut self, offset: f64) -> Self {
        self.offset = offset;
        self
    }
}

impl RobotSpec {
    /// A spec with the given joints, standard DH, gravity [0, 0, −9.81], no base/tool.
    #[must_use]
    pub fn new(name: impl Into<String>, convention: Convention, joints: Vec<JointSpec>) -> Self {
        Self {
            name: name.into(),
            convention,
            rotor_model: RotorModel::Reflected,
            gravity: default_gravity(),
            base: None,
            tool: None,
            joints,
            source: None,
            notes: None,
            conventions: None,
            max_rel_diff_vs_pinocchio: None,
            cases: None,
        }
    }
}
