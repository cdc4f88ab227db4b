use std::path::Path;

use linalg::{DAffine3, DVec3, InputError};

use crate::spec::RobotSpec;
use crate::{Convention, Joint, ModelError, ModelWarning, RotorModel};

/// An immutable, validated serial robot: DH table, link inertias, drives, gravity, base and
/// tool. Algorithms take it by reference together with a workspace of their own.
///
/// `T = base · A_1(q_1) ⋯ A_n(q_n) · tool`, every quantity in SI units and radians, vectors
/// in the base frame unless stated otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) convention: Convention,
    pub(crate) rotor_model: RotorModel,
    pub(crate) gravity: DVec3,
    pub(crate) base: DAffine3,
    pub(crate) tool: DAffine3,
    pub(crate) joints: Vec<Joint>,
    pub(crate) warnings: Vec<ModelWarning>,
}

impl Robot {
    /// Validates a spec and builds the robot.
    ///
    /// # Errors
    /// A [`ModelError`] naming the joint and the field for: no joints, arrays of the wrong
    /// length, NaN/∞, negative mass, an inertia that is not symmetric or has a negative
    /// eigenvalue, `qlim` with min > max, negative friction or rotor parameters, a zero gear
    /// ratio, a base/tool that is not a rigid transform. Inertias that break the triangle
    /// inequality are accepted with a [`ModelWarning`].
    pub fn new(spec: &RobotSpec) -> Result<Self, ModelError> {
        crate::validate::build(spec)
    }

    /// Parses and validates a TOML robot file's text.
    ///
    /// # Errors
    /// [`ModelError::Parse`] with line, column and field path for syntax errors, unknown keys
    /// and wrong types; the validation errors of [`Robot::new`].
    pub fn from_toml_str(text: &str) -> Result<Self, ModelError> {
        Self::new(&crate::file::parse_toml(text)?)
    }

    /// Parses and validates a JSON robot file's text (the reference-data format included).
    ///
    /// # Errors
    /// As [`Robot::from_toml_str`].
    pub fn from_json_str(text: &str) -> Result<Self, ModelError> {
        Self::new(&crate::file::parse_json(text)?)
    }

    /// Loads a robot file: `.toml`, `.json`, `.urdf` (the default chain), or, with any other
    /// extension or none, by its content (rules: [`read_spec`](crate::read_spec)).
    ///
    /// # Errors
    /// As [`read_spec`](crate::read_spec), then as [`Robot::from_toml_str`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        Self::new(&crate::file::read_spec(path.as_ref())?)
    }

    /// A built-in robot by name (see [`builtin_names`](crate::builtin_names)), or
    /// `planar<N>` for the N-link planar arm.
    ///
    /// # Errors
    /// [`ModelError::UnknownRobot`] listing the names that exist.
    pub fn builtin(name: &str) -> Result<Self, ModelError> {
        crate::builtin::by_name(name)
    }

    /// A built-in name or a path to a robot file: what command-line tools accept.
    ///
    /// # Errors
    /// As [`Robot::builtin`] or [`Robot::from_file`].
    pub fn load(name_or_path: &str) -> Result<Self, ModelError> {
        let p = Path::new(name_or_path);
        let looks_like_file = [".toml", ".json", ".urdf"].iter().any(|e| name_or_path.ends_with(e)) || p.exists();
        if looks_like_file { Self::from_file(p) } else { Self::builtin(name_or_path) }
    }

    /// The spec this robot was built from (with defaults filled in): what a robot file of it says.
    #[must_use]
    pub fn to_spec(&self) -> RobotSpec {
        crate::file::to_spec(self)
    }

    /// Robot name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of joints n (degrees of freedom).
    #[inline]
    #[must_use]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// The joints, base to tip.
    #[inline]
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// DH convention.
    #[inline]
    #[must_use]
    pub fn convention(&self) -> Convention {
        self.convention
    }
    /// Rotor model.
    #[inline]
    #[must_use]
    pub fn rotor_model(&self) -> RotorModel {
        self.rotor_model
    }
    /// Gravitational acceleration in the base frame (m/s²).
    #[inline]
    #[must_use]
    pub fn gravity(&self) -> DVec3 {
        self.gravity
    }
    /// Base transform (pose of frame {0} in the world).
    #[inline]
    #[must_use]
    pub fn base(&self) -> &DAffine3 {
        &self.base
    }
    /// Tool transform (end-effector pose in frame {n}).
    #[inline]
    #[must_use]
    pub fn tool(&self) -> &DAffine3 {
        &self.tool
    }
    /// Warnings collected at load time (e.g. inertias that break the triangle inequality).
    #[must_use]
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// The same robot with another gravity vector (m/s², base frame).
    ///
    /// # Errors
    /// [`ModelError::NonFinite`] if `g` has NaN/∞.
    pub fn with_gravity(mut self, g: DVec3) -> Result<Self, ModelError> {
        for (v, _) in g.to_array().iter().zip(0..) {
            if !v.is_finite() {
                return Err(ModelError::NonFinite { at: crate::Location::Robot, field: "gravity", value: *v });
            }
        }
        self.gravity = g;
        Ok(self)
    }

    /// The same robot with another tool transform.
    #[must_use]
    pub fn with_tool(mut self, tool: DAffine3) -> Self {
        self.tool = tool;
        self
    }

    /// The same robot with another base transform.
    #[must_use]
    pub fn with_base(mut self, base: DAffine3) -> Self {
        self.base = base;
        self
    }

    /// `true` if any rotor adds terms beyond the reflected diagonal inertia G²·Jm: a rotor mass
    /// on a moving link, or the full rotor model with a rotor inertia on a joint after the first.
    #[must_use]
    pub fn has_rotor_coupling(&self) -> bool {
        self.joints.iter().enumerate().skip(1).any(|(_, j)| {
            j.drive.motor_mass > 0.0 || (self.rotor_model == RotorModel::Full && j.drive.motor_inertia > 0.0)
        })
    }

    /// `true` if any joint has friction.
    #[must_use]
    pub fn has_friction(&self) -> bool {
        self.joints.iter().any(Joint::has_friction)
    }

    /// Checks that a joint-space vector has length [`dof`](Self::dof) and finite entries
    /// ([`linalg::check_vector`] with n = `dof()`).
    ///
    /// # Errors
    /// [`InputError::DimensionMismatch`] or [`InputError::NonFinite`] naming `what`.
    #[inline]
    pub fn check_vector(&self, what: &'static str, v: &[f64]) -> Result<(), InputError> {
        linalg::check_vector(what, v, self.dof())
    }

    /// Whether `q` lies inside every joint's limits (joints without limits always do).
    #[must_use]
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof()
            && self.joints.iter().zip(q).all(|(j, &x)| j.qlim.is_none_or(|[lo, hi]| x >= lo && x <= hi))
    }
}
