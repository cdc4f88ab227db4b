//! Forward kinematics by DH composition (Siciliano et al. 2009, §2.8–2.9).

use dh_model::{Convention, Robot};
use linalg::{DAffine3, DMat3, DVec3, fast_sin_cos_slice};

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
/// [`KinematicsError::Input`] if `q` has the wrong length or a NaN/∞, or if `ws` was built
/// for another robot size.
pub fn forward_kinematics<'w>(
    robot: &Robot,
    ws: &'w mut KinematicsWorkspace,
    q: &[f64],
) -> Result<&'w DAffine3, KinematicsError> {
    ws.check(robot, q)?;
    Ok(forward_kinematics_unchecked(robot, ws, q))
}

/// [`forward_kinematics`] without the input checks, for hot loops whose inputs are known to
/// be valid. A wrong length panics (index out of bounds); NaN propagates.
#[inline]
pub fn forward_kinematics_unchecked<'w>(robot: &Robot, ws: &'w mut KinematicsWorkspace, q: &[f64]) -> &'w DAffine3 {
    // one loop per convention, so that the convention test is not in the loop body
    match robot.convention() {
        Convention::Standard => fk_pass::<true>(robot, ws, q),
        Convention::Modified => fk_pass::<false>(robot, ws, q),
    }
    &ws.ee
}

/// The forward pass: frames {1}..{n}, the joint axes and the end effector.
/// `STANDARD` selects the convention at compile time.
///
/// The DH variables of all joints go first into the workspace, so that their sines and
/// cosines are computed in one vectorised pass ([`fast_sin_cos_slice`]) off the critical path
/// of the frame recursion.
#[inline(always)]
fn fk_pass<const STANDARD: bool>(robot: &Robot, ws: &mut KinematicsWorkspace, q: &[f64]) {
    let conv = if STANDARD { Convention::Standard } else { Convention::Modified };
    let joints = robot.joints();
    let n = joints.len();
    let q = &q[..n];
    let (theta, dv) = (&mut ws.theta[..n], &mut ws.d[..n]);
    for i in 0..n {
        (theta[i], dv[i]) = joints[i].dh_variables(q[i]);
    }
    fast_sin_cos_slice(theta, &mut ws.sin_theta, &mut ws.cos_theta);
    let (st, ct) = (&ws.sin_theta[..n], &ws.cos_theta[..n]);
    let (frames, axes, points) = (&mut ws.o_m_i[..=n], &mut ws.axis[..n], &mut ws.axis_point[..n]);
    let mut t = *robot.base();
    frames[0] = t;
    for i in 0..n {
        let joint = &joints[i];
        let prev = t;
        t = dh_compose(&prev, conv, (st[i], ct[i]), dv[i], joint.a(), (joint.sin_alpha(), joint.cos_alpha()));
        if STANDARD {
            axes[i] = prev.matrix3.z_axis;
            points[i] = prev.translation;
        } else {
            axes[i] = t.matrix3.z_axis;
            points[i] = t.translation;
        }
        frames[i + 1] = t;
    }
    let tool = robot.tool();
    ws.ee = if *tool == DAffine3::IDENTITY { t } else { t * *tool };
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
