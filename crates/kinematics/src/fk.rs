//! Forward kinematics by DH composition (Siciliano et al. 2009, §2.8–2.9).

use dh_model::{Convention, Robot};
use linalg::{DAffine3, DMat3, DVec3};

use crate::{KinematicsError, KinematicsWorkspace};

/// `parent · A_i` for one joint, exploiting the DH structure: Rz(θ)·Tz(d)·Tx(a)·Rx(α)
/// (standard) or Tx(a)·Rx(α)·Rz(θ)·Tz(d) (modified) applied to the parent's axes directly,
/// about a third of the multiplies of a general transform product.
#[inline(always)]
#[must_use]
pub fn dh_compose(
    parent: &DAffine3,
    convention: Convention,
    (st, ct): (f64, f64),
    d: f64,
    a: f64,
    (sa, ca): (f64, f64),
) -> DAffine3 {
    let (x, y, z) = (parent.matrix3.x_axis, parent.matrix3.y_axis, parent.matrix3.z_axis);
    let p = parent.translation;
    match convention {
        Convention::Standard => {
            let xn = x * ct + y * st;
            let y0 = y * ct - x * st;
            let yn = y0 * ca + z * sa;
            let zn = z * ca - y0 * sa;
            DAffine3 { matrix3: DMat3::from_cols(xn, yn, zn), translation: p + z * d + xn * a }
        }
        Convention::Modified => {
            let p1 = p + x * a;
            let y1 = y * ca + z * sa;
            let z1 = z * ca - y * sa;
            let xn = x * ct + y1 * st;
            let yn = y1 * ct - x * st;
            DAffine3 { matrix3: DMat3::from_cols(xn, yn, z1), translation: p1 + z1 * d }
        }
    }
}

/// Forward kinematics of every frame: fills `ws.frames()` ({0} = base … {n}) and returns the
/// end-effector pose `T = base · A_1(q_1) ⋯ A_n(q_n) · tool` (also `ws.end_effector()`).
///
/// `q`: joint coordinates, length `robot.dof()` (rad or m, offsets not included).
///
/// # Errors
/// [`KinematicsError::Input`] if `q` has the wrong length or a NaN/∞;
/// [`KinematicsError::WorkspaceMismatch`] if `ws` was built for another robot size.
pub fn forward_kinematics<'w>(
    robot: &Robot,
    ws: &'w mut KinematicsWorkspace,
    q: &[f64],
) -> Result<&'w DAffine3, KinematicsError> {
    ws.check(robot, q)?;
    forward_kinematics_unchecked(robot, ws, q);
    Ok(&ws.ee)
}

/// [`forward_kinematics`] without the input checks, for hot loops whose inputs are known to
/// be valid. A wrong length panics (index out of bounds); NaN propagates.
pub fn forward_kinematics_unchecked(robot: &Robot, ws: &mut KinematicsWorkspace, q: &[f64]) {
    let conv = robot.convention();
    let mut t = *robot.base();
    ws.o_m_i[0] = t;
    for (i, (joint, &qi)) in robot.joints().iter().zip(q).enumerate() {
        let (theta, d) = joint.dh_variables(qi);
        let prev = t;
        t = dh_compose(&prev, conv, theta.sin_cos(), d, joint.a(), (joint.sin_alpha(), joint.cos_alpha()));
        match conv {
            Convention::Standard => {
                ws.axis[i] = prev.matrix3.z_axis;
                ws.axis_point[i] = prev.translation;
            }
            Convention::Modified => {
                ws.axis[i] = t.matrix3.z_axis;
                ws.axis_point[i] = t.translation;
            }
        }
        ws.o_m_i[i + 1] = t;
    }
    ws.ee = t * *robot.tool();
}

/// End-effector pose at `q`, allocating a workspace: a convenience outside hot loops.
///
/// # Errors
/// As [`forward_kinematics`].
pub fn end_effector_pose(robot: &Robot, q: &[f64]) -> Result<DAffine3, KinematicsError> {
    let mut ws = KinematicsWorkspace::new(robot);
    forward_kinematics(robot, &mut ws, q).copied()
}

/// World-frame position of a point given in frame {i}: `frames[i] · p`.
#[must_use]
pub fn point_in_world(frame: &DAffine3, p: DVec3) -> DVec3 {
    frame.transform_point3(p)
}
