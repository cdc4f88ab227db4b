//! Forward kinematics by DH composition (Siciliano et al. 2009, §2.8–2.9), written once over
//! the number type ([`linalg::Real`]): `f64` for one configuration ([`forward_kinematics`]),
//! a SIMD pack of configurations for many (the `batch` crate calls [`fk_kernel`]).

use dh_model::{Convention, Joint, Robot};
use linalg::{DAffine3, DVec3, K, M3, Real, Twist, V3, fast_sin_cos_slice, soa_index};

use crate::{KinematicsError, KinematicsWorkspace};

/// What forward kinematics needs of one joint, derived once from the robot: its type, its
/// twist as the kernels apply `Rx(α)` ([`Twist`], with the (sin α, cos α) they compute with:
/// exact zeros and ones where α is 0, ±π/2 or π), a, and d of a revolute joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkJoint {
    revolute: bool,
    twist: (Twist, f64, f64),
    a: f64,
    d: f64,
}

impl FkJoint {
    /// The constants of `joint`.
    #[must_use]
    pub fn new(joint: &Joint) -> Self {
        Self {
            revolute: joint.is_revolute(),
            twist: Twist::classify(joint.sin_alpha(), joint.cos_alpha()),
            a: joint.a(),
            d: joint.d(),
        }
    }

    /// The constants of every joint of `robot`.
    #[must_use]
    pub fn of_robot(robot: &Robot) -> Vec<Self> {
        robot.joints().iter().map(Self::new).collect()
    }
}

/// `Rx(α)ᵀ` applied to the (y, z) components of two frame axes: `(y·ca + z·sa, z·ca − y·sa)`
/// component by component, by the joint's [`Twist`].
/// One decision on the twist for all three components.
#[inline(always)]
fn rx_t3<T: Real>(tw: Twist, sa: T, ca: T, y: V3<T>, z: V3<T>) -> (V3<T>, V3<T>) {
    match tw {
        Twist::Zero => (y, z),
        Twist::Pi => (-y, -z),
        Twist::Plus => (z, -y),
        Twist::Minus => (-z, y),
        Twist::General => {
            let (yx, zx) = Twist::General.rx_t(sa, ca, y.x, z.x);
            let (yy, zy) = Twist::General.rx_t(sa, ca, y.y, z.y);
            let (yz, zz) = Twist::General.rx_t(sa, ca, y.z, z.z);
            (V3::new(yx, yy, yz), V3::new(zx, zy, zz))
        }
    }
}

/// `p + axis·len` of a constant `len`, `p` itself where it is zero (on lanes: one state
/// computes it, the multiply-add costing less than the branch).
#[inline(always)]
fn along<T: Real>(s: T::Simd, p: V3<T>, axis: V3<T>, len: f64) -> V3<T> {
    if T::LANES > 1 && len == 0.0 { p } else { axis.scale_add(T::splat(s, len), p) }
}

/// `p + axis·len` of a per-lane offset, `p` where it is a known zero.
#[inline(always)]
fn along_k<T: Real>(len: K<T>, p: V3<T>, axis: V3<T>) -> V3<T> {
    match len {
        K::Zero => p,
        K::Val { v, .. } => axis.scale_add(v, p),
    }
}

/// One DH step: the frame {i} (rotation `r` by columns, origin `p`) of the parent frame
/// {i−1}, applied to the parent's axes directly: `Rz(θ)·Tz(d)·Tx(a)·Rx(α)` (`STANDARD`) or
/// `Tx(a)·Rx(α)·Rz(θ)·Tz(d)` (modified), about a third of the multiplies of a general
/// transform product. `(st, ct)`: sin/cos θ; `(tw, sa, ca)`: the twist ([`Twist::classify`]);
/// `d` the offset along z, with its structural zero.
#[inline(always)]
#[must_use]
pub fn dh_step<T: Real, const STANDARD: bool>(
    s: T::Simd,
    (r, p): (&M3<T>, V3<T>),
    (st, ct): (T, T),
    (tw, sa, ca): (Twist, f64, f64),
    a: f64,
    d: K<T>,
) -> (M3<T>, V3<T>) {
    let (sa, ca) = (T::splat(s, sa), T::splat(s, ca));
    let (x, y, z) = (r.x, r.y, r.z);
    if STANDARD {
        let xn = x.scale_add(ct, y.scale(st));
        let y0 = y.scale_sub(ct, x.scale(st));
        let (yn, zn) = rx_t3(tw, sa, ca, y0, z);
        (M3 { x: xn, y: yn, z: zn }, along(s, along_k(d, p, z), xn, a))
    } else {
        let p1 = along(s, p, x, a);
        let (y1, z1) = rx_t3(tw, sa, ca, y, z);
        let xn = x.scale_add(ct, y1.scale(st));
        let yn = y1.scale_sub(ct, x.scale(st));
        (M3 { x: xn, y: yn, z: z1 }, along_k(d, p1, z1))
    }
}

/// `parent · A_i` for one joint of `f64` values ([`dh_step`]).
#[must_use]
pub fn dh_compose(
    parent: &DAffine3,
    convention: Convention,
    (st, ct): (f64, f64),
    d: f64,
    a: f64,
    (sa, ca): (f64, f64),
) -> DAffine3 {
    let r = M3::splat((), &parent.matrix3);
    let p = V3::splat((), parent.translation);
    let twist = Twist::classify(sa, ca);
    let (r, p) = match convention {
        Convention::Standard => dh_step::<f64, true>((), (&r, p), (st, ct), twist, a, K::splat((), d)),
        Convention::Modified => dh_step::<f64, false>((), (&r, p), (st, ct), twist, a, K::splat((), d)),
    };
    DAffine3 { matrix3: r.to_dmat3(), translation: p.to_dvec3() }
}

/// What [`fk_kernel`] reports joint by joint.
pub trait FkSink<T: Real> {
    /// Joint `i` (0-based) has axis `z` through the point `zp`, and frame {i + 1} is
    /// (`r`, `p`), all in the world frame.
    fn joint(&mut self, i: usize, z: V3<T>, zp: V3<T>, r: &M3<T>, p: V3<T>);
}

/// The forward pass of one group of [`Real::LANES`] configurations: frames {1}..{n}, each
/// joint's axis, and the end-effector pose (tool included), returned as (rotation, origin).
///
/// `joints`: [`FkJoint::of_robot`]; `sin`, `cos`, `d`: sin θ_i, cos θ_i, d_i of joint i at
/// `i·stride + g·LANES` ([`Joint::dh_variables`]). `STANDARD` selects the convention at
/// compile time.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn fk_kernel<T: Real, const STANDARD: bool, O: FkSink<T>>(
    s: T::Simd,
    robot: &Robot,
    joints: &[FkJoint],
    (sin, cos, d): (&[f64], &[f64], &[f64]),
    stride: usize,
    g: usize,
    sink: &mut O,
) -> (M3<T>, V3<T>) {
    let base = robot.base();
    let mut r = M3::splat(s, &base.matrix3);
    let mut p = V3::splat(s, base.translation);
    for (i, joint) in joints.iter().enumerate() {
        let at = soa_index::<T>(i, g, stride);
        let (st, ct) = (T::load(s, sin, at), T::load(s, cos, at));
        // one state: a branch per joint costs more than the multiply-adds it saves
        let dk = match (joint.revolute, T::LANES > 1) {
            (true, true) => K::splat(s, joint.d),
            (true, false) => K::lanes(T::splat(s, joint.d)),
            (false, _) => K::lanes(T::load(s, d, at)),
        };
        let (rn, pn) = dh_step::<T, STANDARD>(s, (&r, p), (st, ct), joint.twist, joint.a, dk);
        if STANDARD {
            sink.joint(i, r.z, p, &rn, pn);
        } else {
            sink.joint(i, rn.z, pn, &rn, pn);
        }
        (r, p) = (rn, pn);
    }
    let tool = robot.tool();
    if *tool != DAffine3::IDENTITY {
        // glam's DAffine3 product: R·R_tool, R·p_tool + p
        let rt = M3::splat(s, &tool.matrix3);
        let pt = V3::splat(s, tool.translation);
        p = r.mul(pt) + p;
        r = M3 { x: r.mul(rt.x), y: r.mul(rt.y), z: r.mul(rt.z) };
    }
    (r, p)
}

/// Column of the geometric Jacobian of a joint with axis `z` through `zp`, for the point
/// `pe`: revolute `[z × (pe − zp); z]`, prismatic `[z; 0]` (rows vx vy vz ωx ωy ωz).
#[inline(always)]
#[must_use]
pub fn jacobian_column<T: Real>(zero: T, revolute: bool, z: V3<T>, zp: V3<T>, pe: V3<T>) -> (V3<T>, V3<T>) {
    if revolute { (z.cross(pe - zp), z) } else { (z, V3::new(zero, zero, zero)) }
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

/// The scalar workspace's frames, joint axes and points.
struct Frames<'a> {
    frames: &'a mut [DAffine3],
    axes: &'a mut [DVec3],
    points: &'a mut [DVec3],
}

impl FkSink<f64> for Frames<'_> {
    #[inline(always)]
    fn joint(&mut self, i: usize, z: V3<f64>, zp: V3<f64>, r: &M3<f64>, p: V3<f64>) {
        self.axes[i] = z.to_dvec3();
        self.points[i] = zp.to_dvec3();
        self.frames[i + 1] = DAffine3 { matrix3: r.to_dmat3(), translation: p.to_dvec3() };
    }
}

/// The forward pass of one configuration ([`fk_kernel`] at `f64`). The DH variables of all
/// joints go first into the workspace, so that their sines and cosines are computed in one
/// vectorised pass ([`fast_sin_cos_slice`]) off the critical path of the frame recursion.
#[inline(always)]
fn fk_pass<const STANDARD: bool>(robot: &Robot, ws: &mut KinematicsWorkspace, q: &[f64]) {
    let joints = robot.joints();
    let n = joints.len();
    let q = &q[..n];
    let KinematicsWorkspace { o_m_i, ee, axis, axis_point, theta, sin_theta, cos_theta, d, consts, .. } = ws;
    let (theta, dv) = (&mut theta[..n], &mut d[..n]);
    for i in 0..n {
        (theta[i], dv[i]) = joints[i].dh_variables(q[i]);
    }
    fast_sin_cos_slice(theta, sin_theta, cos_theta);
    o_m_i[0] = *robot.base();
    let mut sink = Frames { frames: &mut o_m_i[..=n], axes: &mut axis[..n], points: &mut axis_point[..n] };
    let (r, p) = fk_kernel::<f64, STANDARD, _>((), robot, consts, (sin_theta, cos_theta, dv), 1, 0, &mut sink);
    *ee = DAffine3 { matrix3: r.to_dmat3(), translation: p.to_dvec3() };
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
