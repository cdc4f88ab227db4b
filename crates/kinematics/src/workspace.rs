use dh_model::Robot;
use linalg::{DAffine3, DVec3, MatRef};

use crate::KinematicsError;

/// Reusable buffers of the kinematics algorithms for one robot (Model/Data split: the
/// [`Robot`] is the model, this is the data). Built once; FK and Jacobian never allocate.
#[derive(Debug, Clone)]
pub struct KinematicsWorkspace {
    /// `o_m_i[i]`: frame {i} in the base/world frame, i = 0..=n (`o_m_i[0]` = base).
    pub(crate) o_m_i: Vec<DAffine3>,
    /// End-effector pose `o_m_i[n] · tool`.
    pub(crate) ee: DAffine3,
    /// Axis (unit) of joint i in the world frame, i = 0..n (0-based joint index).
    pub(crate) axis: Vec<DVec3>,
    /// A point on the axis of joint i in the world frame.
    pub(crate) axis_point: Vec<DVec3>,
    /// Geometric Jacobian, 6 × n, rows vx vy vz ωx ωy ωz, world frame.
    /// Stored column-major and contiguous (column i at `6·i..6·i + 6`), viewed as a faer
    /// matrix by [`jacobian`](Self::jacobian).
    pub(crate) jacobian: Vec<f64>,
    /// Same Jacobian expressed in the end-effector frame.
    pub(crate) jacobian_ee: Vec<f64>,
    /// DH angle θ_i of every joint at the last q (rad), then its sine and cosine.
    pub(crate) theta: Vec<f64>,
    /// sin θ_i.
    pub(crate) sin_theta: Vec<f64>,
    /// cos θ_i.
    pub(crate) cos_theta: Vec<f64>,
    /// DH offset d_i of every joint at the last q (m).
    pub(crate) d: Vec<f64>,
    /// Each joint's constants ([`crate::FkJoint`]).
    pub(crate) consts: Vec<crate::FkJoint>,
}

impl KinematicsWorkspace {
    /// Buffers for `robot`.
    #[must_use]
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        Self {
            o_m_i: vec![*robot.base(); n + 1],
            ee: *robot.base(),
            axis: vec![DVec3::Z; n],
            axis_point: vec![DVec3::ZERO; n],
            jacobian: vec![0.0; 6 * n],
            jacobian_ee: vec![0.0; 6 * n],
            theta: vec![0.0; n],
            sin_theta: vec![0.0; n],
            cos_theta: vec![1.0; n],
            d: vec![0.0; n],
            consts: crate::FkJoint::of_robot(robot),
        }
    }

    pub(crate) fn check(&self, robot: &Robot, q: &[f64]) -> Result<(), KinematicsError> {
        linalg::check_workspace(self.axis.len(), robot.dof())?;
        robot.check_vector("q", q)?;
        Ok(())
    }

    /// Frame {i} in the world frame after the last FK call, i = 0..=n ({0} = base).
    ///
    /// # Panics
    /// If `i > n`.
    #[inline]
    #[must_use]
    pub fn frame(&self, i: usize) -> &DAffine3 {
        &self.o_m_i[i]
    }
    /// All frames {0}..{n} in the world frame.
    #[inline]
    #[must_use]
    pub fn frames(&self) -> &[DAffine3] {
        &self.o_m_i
    }
    /// End-effector pose (tool included) after the last FK call.
    #[inline]
    #[must_use]
    pub fn end_effector(&self) -> &DAffine3 {
        &self.ee
    }
    /// World-frame axis of joint i (0-based): z_{i−1} (standard DH) or z_i (modified DH).
    #[inline]
    #[must_use]
    pub fn joint_axes(&self) -> &[DVec3] {
        &self.axis
    }
    /// World-frame point on the axis of each joint: the origin of the frame whose z axis it is.
    #[inline]
    #[must_use]
    pub fn joint_points(&self) -> &[DVec3] {
        &self.axis_point
    }
    /// The world-frame Jacobian of the last [`jacobian`](crate::jacobian) call (6 × n).
    #[inline]
    #[must_use]
    pub fn jacobian(&self) -> MatRef<'_> {
        MatRef::from_column_major_slice(&self.jacobian, 6, self.axis.len())
    }
    /// The end-effector-frame Jacobian of the last [`jacobian_ee`](crate::jacobian_ee) call.
    #[inline]
    #[must_use]
    pub fn jacobian_ee(&self) -> MatRef<'_> {
        MatRef::from_column_major_slice(&self.jacobian_ee, 6, self.axis.len())
    }
}
