//! Tasks, targets and task errors: which rows of the geometric Jacobian are controlled and how
//! the error `e = p_des − p_e` of each row is measured (Siciliano et al. 2009, §3.7.3).

use linalg::{DAffine3, DMat3, DVec3, Mat, MatRef, so3_log};

use crate::IkError;

/// A subset of the six task rows, in the order of the geometric Jacobian:
/// `vx, vy, vz` (position, m) and `ωx, ωy, ωz` (orientation, rad), world frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TaskMask(u8);

impl TaskMask {
    /// All six rows: the full pose.
    pub const ALL: Self = Self(0b11_1111);
    /// Rows `vx, vy, vz`: position only.
    pub const POSITION: Self = Self(0b00_0111);
    /// Rows `ωx, ωy, ωz`: orientation only.
    pub const ORIENTATION: Self = Self(0b11_1000);
    /// Rows `vx, vy, ωz`: the planar task (x, y, φ).
    pub const PLANAR: Self = Self(0b10_0011);

    /// The mask selecting row `i` where `rows[i]` is true (`rows` in Jacobian order).
    #[must_use]
    pub const fn from_rows(rows: [bool; 6]) -> Self {
        let mut bits = 0u8;
        let mut i = 0;
        while i < 6 {
            if rows[i] {
                bits |= 1 << i;
            }
            i += 1;
        }
        Self(bits)
    }

    /// Whether row `i` (0 = vx … 5 = ωz) is selected.
    #[must_use]
    pub const fn contains(self, i: usize) -> bool {
        i < 6 && self.0 & (1 << i) != 0
    }

    /// Number of selected rows (the task dimension m).
    #[must_use]
    pub const fn count(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether any orientation row is selected.
    #[must_use]
    pub const fn has_orientation(self) -> bool {
        self.0 & 0b11_1000 != 0
    }
}

/// What the end effector (tool-frame origin and axes, world frame) must reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// The seed's planar task (x, y, φ) for arms moving in the world x–y plane: rows
    /// `vx, vy, ωz`; `x`, `y` in m, `phi` (rad) the angle of the end-effector x axis about the
    /// world z axis, `φ = atan2(R₁₀, R₀₀)`. The angle error is wrapped to (−π, π].
    Planar {
        /// Desired x (m).
        x: f64,
        /// Desired y (m).
        y: f64,
        /// Desired φ (rad).
        phi: f64,
    },
    /// Position only (rows `vx, vy, vz`): the desired tool-origin position (m).
    Position(DVec3),
    /// Full 6-D pose: position (m) and orientation. The orientation error is the axis–angle
    /// vector of the relative rotation `R_des·R_eᵀ` (world frame, rad, norm ≤ π).
    Pose(DAffine3),
    /// Any subset of the six rows of [`Target::Pose`]: the rows of `mask` are controlled, the
    /// others are free.
    Masked {
        /// Desired pose (only the masked components matter).
        pose: DAffine3,
        /// The controlled rows.
        mask: TaskMask,
    },
}

impl Target {
    /// [`Target::Planar`].
    #[must_use]
    pub const fn planar(x: f64, y: f64, phi: f64) -> Self {
        Self::Planar { x, y, phi }
    }

    /// [`Target::Position`].
    #[must_use]
    pub const fn position(p: DVec3) -> Self {
        Self::Position(p)
    }

    /// [`Target::Pose`].
    #[must_use]
    pub const fn pose(t: DAffine3) -> Self {
        Self::Pose(t)
    }

    /// [`Target::Masked`].
    #[must_use]
    pub const fn masked(pose: DAffine3, mask: TaskMask) -> Self {
        Self::Masked { pose, mask }
    }

    /// The controlled rows.
    #[must_use]
    pub const fn mask(&self) -> TaskMask {
        match self {
            Self::Planar { .. } => TaskMask::PLANAR,
            Self::Position(_) => TaskMask::POSITION,
            Self::Pose(_) => TaskMask::ALL,
            Self::Masked { mask, .. } => *mask,
        }
    }

    /// Task dimension m (number of controlled rows).
    #[must_use]
    pub const fn dim(&self) -> usize {
        self.mask().count()
    }

    /// Checks finiteness, the rotation (when orientation rows are controlled) and the mask.
    pub(crate) fn validate(&self) -> Result<(), IkError> {
        let finite = |component, value: f64| {
            if value.is_finite() { Ok(()) } else { Err(IkError::NonFiniteTarget { component, value }) }
        };
        let check_vec = |component, v: DVec3| {
            for x in v.to_array() {
                finite(component, x)?;
            }
            Ok(())
        };
        match self {
            Self::Planar { x, y, phi } => {
                finite("x", *x)?;
                finite("y", *y)?;
                finite("phi", *phi)
            }
            Self::Position(p) => check_vec("position", *p),
            Self::Pose(t) | Self::Masked { pose: t, .. } => {
                let mask = self.mask();
                if mask.count() == 0 {
                    return Err(IkError::EmptyMask);
                }
                check_vec("position", t.translation)?;
                for c in [t.matrix3.x_axis, t.matrix3.y_axis, t.matrix3.z_axis] {
                    check_vec("rotation", c)?;
                }
                if mask.has_orientation() {
                    check_rotation(&t.matrix3)?;
                }
                Ok(())
            }
        }
    }
}

fn check_rotation(r: &DMat3) -> Result<(), IkError> {
    let d = r.transpose() * *r - DMat3::IDENTITY;
    let deviation = d.to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let det = r.determinant();
    if deviation > 1e-6 || (det - 1.0).abs() > 1e-6 {
        return Err(IkError::InvalidRotation { deviation, det });
    }
    Ok(())
}

/// Norms of a task error, over the controlled rows.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TaskError {
    /// ‖e‖ over all controlled rows (m and rad mixed, as the seed's stop rule).
    pub norm: f64,
    /// ‖e‖ over the controlled position rows (m).
    pub position: f64,
    /// ‖e‖ over the controlled orientation rows (rad).
    pub orientation: f64,
}

/// Wraps an angle to (−π, π].
#[must_use]
pub fn wrap_angle(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = x.rem_euclid(TAU);
    if r > PI { r - TAU } else { r }
}

/// The task error of the end-effector pose `ee` (tool frame in the world frame) for `target`,
/// measured as the solver measures it at every iterate: position rows `p_des − p_e` (m), the
/// planar angle `φ_des − atan2(R₁₀, R₀₀)` wrapped to (−π, π], orientation rows the axis–angle
/// vector of `R_des·R_eᵀ` (rad); only the rows of `target.mask()` count. The norms are those an
/// [`IkResult`](crate::IkResult) reports as its `error`. Does not validate `target` (a
/// non-finite one gives non-finite norms) and does not allocate.
#[must_use]
pub fn task_error(target: &Target, ee: &DAffine3) -> TaskError {
    let mut e = [0.0; 6];
    CompiledTask::new(target).error(ee, &mut e)
}

/// A target compiled for the iterations: row indices and the desired quantities.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CompiledTask {
    /// Jacobian row of task row i, i < m.
    pub rows: [usize; 6],
    /// Task dimension.
    pub m: usize,
    /// Planar φ error instead of the rotation logarithm.
    pub planar: bool,
    pub orientation: bool,
    pub p_des: DVec3,
    pub r_des: DMat3,
    pub phi_des: f64,
}

impl CompiledTask {
    pub(crate) fn new(target: &Target) -> Self {
        let mask = target.mask();
        let mut rows = [0usize; 6];
        let mut m = 0;
        for i in 0..6 {
            if mask.contains(i) {
                rows[m] = i;
                m += 1;
            }
        }
        let (p_des, r_des, phi_des, planar) = match target {
            Target::Planar { x, y, phi } => (DVec3::new(*x, *y, 0.0), DMat3::from_rotation_z(*phi), *phi, true),
            Target::Position(p) => (*p, DMat3::IDENTITY, 0.0, false),
            Target::Pose(t) | Target::Masked { pose: t, .. } => (t.translation, t.matrix3, 0.0, false),
        };
        Self { rows, m, planar, orientation: mask.has_orientation(), p_des, r_des, phi_des }
    }

    /// Task error of the end-effector pose `ee` into `e[..m]`, and its norms.
    #[inline]
    pub(crate) fn error(&self, ee: &DAffine3, e: &mut [f64; 6]) -> TaskError {
        let dp = self.p_des - ee.translation;
        let mut full = [dp.x, dp.y, dp.z, 0.0, 0.0, 0.0];
        if self.planar {
            let r = &ee.matrix3;
            full[5] = wrap_angle(self.phi_des - r.x_axis.y.atan2(r.x_axis.x));
        } else if self.orientation {
            let w = so3_log(&(self.r_des * ee.matrix3.transpose()));
            full[3] = w.x;
            full[4] = w.y;
            full[5] = w.z;
        }
        let (mut p2, mut o2) = (0.0, 0.0);
        for i in 0..self.m {
            let row = self.rows[i];
            let v = full[row];
            e[i] = v;
            if row < 3 {
                p2 += v * v;
            } else {
                o2 += v * v;
            }
        }
        TaskError { norm: (p2 + o2).sqrt(), position: p2.sqrt(), orientation: o2.sqrt() }
    }

    /// Copies the controlled rows of the 6 × n Jacobian `full` into the first m rows of `out`
    /// (6 × n).
    #[inline]
    pub(crate) fn select_rows(&self, full: MatRef<'_>, out: &mut Mat) {
        for c in 0..full.ncols() {
            let src = full.col(c);
            let dst = out.col_as_slice_mut(c);
            for i in 0..self.m {
                dst[i] = src[self.rows[i]];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wrap_is_half_open() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-12);
        assert_eq!(wrap_angle(0.25), 0.25);
    }

    #[test]
    fn masks() {
        assert_eq!(TaskMask::ALL.count(), 6);
        assert_eq!(TaskMask::PLANAR, TaskMask::from_rows([true, true, false, false, false, true]));
        assert!(!TaskMask::POSITION.has_orientation());
        assert!(TaskMask::PLANAR.contains(5) && !TaskMask::PLANAR.contains(2) && !TaskMask::ALL.contains(6));
        let t = Target::masked(DAffine3::IDENTITY, TaskMask::from_rows([false; 6]));
        assert_eq!(t.validate(), Err(IkError::EmptyMask));
    }

    #[test]
    fn pose_error_is_relative_rotation_log() {
        let r_des = DMat3::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 0.7);
        let target = Target::pose(DAffine3::from_mat3_translation(r_des, DVec3::new(0.1, 0.2, 0.3)));
        let task = CompiledTask::new(&target);
        let ee = DAffine3::from_mat3_translation(DMat3::from_rotation_x(0.2), DVec3::ZERO);
        let mut e = [0.0; 6];
        let n = task.error(&ee, &mut e);
        // exp(e_o) · R_e = R_des
        let back = linalg::so3_exp(DVec3::new(e[3], e[4], e[5])) * ee.matrix3;
        assert!((back - r_des).to_cols_array().iter().all(|v| v.abs() < 1e-12));
        assert_eq!(&e[..3], &[0.1, 0.2, 0.3]);
        assert!((n.position - (0.14f64).sqrt()).abs() < 1e-15);
        assert!((n.norm - (n.position.powi(2) + n.orientation.powi(2)).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn planar_error_wraps() {
        let task = CompiledTask::new(&Target::planar(1.0, 2.0, 3.0));
        let ee = DAffine3::from_mat3_translation(DMat3::from_rotation_z(-3.0), DVec3::new(1.0, 1.0, 5.0));
        let mut e = [0.0; 6];
        let n = task.error(&ee, &mut e);
        assert_eq!(task.m, 3);
        assert!((e[2] - (6.0 - 2.0 * PI)).abs() < 1e-12, "{}", e[2]);
        assert_eq!((e[0], e[1]), (0.0, 1.0));
        assert!((n.orientation - (2.0 * PI - 6.0)).abs() < 1e-12);
    }

    #[test]
    fn public_task_error_is_the_norm_of_the_rows() {
        let ee = DAffine3::from_mat3_translation(DMat3::from_rotation_x(0.2), DVec3::new(0.5, -0.25, 1.0));
        let r_des = DMat3::from_axis_angle(DVec3::new(0.3, -1.0, 0.4).normalize(), 1.1);
        let p_des = DVec3::new(0.1, 0.2, 0.3);
        let w = so3_log(&(r_des * ee.matrix3.transpose()));
        let dp = p_des - ee.translation;
        let pose = task_error(&Target::pose(DAffine3::from_mat3_translation(r_des, p_des)), &ee);
        assert!((pose.position - dp.length()).abs() < 1e-15);
        assert!((pose.orientation - w.length()).abs() < 1e-15);
        assert!((pose.norm - (dp.length_squared() + w.length_squared()).sqrt()).abs() < 1e-15);
        // rows vy and ωx only
        let mask = TaskMask::from_rows([false, true, false, true, false, false]);
        let masked = task_error(&Target::masked(DAffine3::from_mat3_translation(r_des, p_des), mask), &ee);
        assert_eq!((masked.position, masked.orientation), (dp.y.abs(), w.x.abs()));
        assert_eq!(task_error(&Target::position(p_des), &ee).orientation, 0.0);
    }

    #[test]
    fn invalid_targets() {
        assert!(matches!(
            Target::planar(f64::NAN, 0.0, 0.0).validate(),
            Err(IkError::NonFiniteTarget { component: "x", .. })
        ));
        assert!(Target::position(DVec3::new(0.0, f64::INFINITY, 0.0)).validate().is_err());
        let skew = DAffine3::from_mat3_translation(DMat3::from_diagonal(DVec3::new(1.0, 2.0, 1.0)), DVec3::ZERO);
        assert!(matches!(Target::pose(skew).validate(), Err(IkError::InvalidRotation { .. })));
        // a position-only mask ignores the rotation
        assert!(Target::masked(skew, TaskMask::POSITION).validate().is_ok());
        let mirror = DAffine3::from_mat3_translation(DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0)), DVec3::ZERO);
        assert!(matches!(Target::pose(mirror).validate(), Err(IkError::InvalidRotation { .. })));
    }
}
