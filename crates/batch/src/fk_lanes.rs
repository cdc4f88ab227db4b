//! The SIMD kernel of forward kinematics and the geometric Jacobian across configurations:
//! `kinematics::forward_kinematics` and `kinematics::jacobian` (the DH composition applied to
//! the parent's axes, both conventions, prismatic joints, base and tool), one lane per
//! configuration. Covers every robot.

use dh_model::{Convention, Robot};
use linalg::DAffine3;
use pulp::{Simd, WithSimd};

use crate::drive::CHUNK_ROWS;
use crate::lanes::{K, Lanes, M3, Twist, V, V3, check_rows, dh_soa, dispatch, lane_count, padded, sin_cos_soa};

/// SoA values of a pose: rows 0–2 of the 4 × 4 transform, row-major (the last row is
/// constant).
const POSE_SOA: usize = 12;

/// Per-chunk buffers of the FK/Jacobian kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct FkLanes {
    n: usize,
    /// θ_i, then sin θ_i, cos θ_i, and d_i of the chunk's rows (n × CHUNK_ROWS each).
    theta: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    d: Vec<f64>,
    /// Each joint's twist with the sin α, cos α the kernel applies ([`Twist::sin_cos`]).
    twists: Vec<(Twist, f64, f64)>,
    /// Joint axis z and a point p on it per joint (6n vectors of the current lane group), for
    /// the Jacobian.
    axes: Vec<f64>,
    /// Results: 12 pose values, then 6n Jacobian values (row-major), × CHUNK_ROWS.
    out: Vec<f64>,
}

impl FkLanes {
    pub(crate) fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        let twists = robot.joints().iter().map(Twist::of_joint).collect();
        Self { n, theta: z(n), sin: z(n), cos: z(n), d: z(n), twists, axes: z(6 * n), out: z(POSE_SOA + 6 * n) }
    }

    /// Poses (`poses`: rows × 16) and, when `jac` is given, Jacobians (rows × 6n) of the
    /// chunk's `q` (rows × n, rows ≤ CHUNK_ROWS), `first_row` its first row in the call.
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        first_row: usize,
        poses: &mut [f64],
        jac: Option<&mut [f64]>,
    ) -> Result<(), crate::BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        let want_jac = jac.is_some();
        let lane_count = lane_count(lanes);
        let groups = padded(rows, lane_count) / lane_count;
        // a NaN/∞ in q: the first bad value's row
        check_rows("q", q, n, first_row)?;
        dispatch(lanes, FkOp { robot, ws: self, q, rows, pad: groups * lane_count, groups, want_jac });
        // the poses row by row, each row a fixed-size array (see `lanes::to_soa`)
        let (cols, jac_cols) = self.out.split_at(POSE_SOA * CHUNK_ROWS);
        let (cols, _) = cols.as_chunks::<CHUNK_ROWS>();
        let (dst, _) = poses[..rows * 16].as_chunks_mut::<16>();
        for (r, t) in dst.iter_mut().enumerate() {
            for k in 0..POSE_SOA {
                t[k] = cols[k][r];
            }
            t[12..].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
        }
        if let Some(jac) = jac {
            let (jac_cols, _) = jac_cols.as_chunks::<CHUNK_ROWS>();
            for (r, row) in jac[..rows * 6 * n].chunks_exact_mut(6 * n).enumerate() {
                for (x, col) in row.iter_mut().zip(jac_cols) {
                    *x = col[r];
                }
            }
        }
        Ok(())
    }
}

struct FkOp<'a> {
    robot: &'a Robot,
    ws: &'a mut FkLanes,
    q: &'a [f64],
    rows: usize,
    pad: usize,
    groups: usize,
    want_jac: bool,
}

impl WithSimd for FkOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { robot, ws, q, rows, pad, groups, want_jac } = self;
        // inside the dispatched target features: these loops vectorise at this width
        dh_soa(robot, q, rows, pad, &mut ws.theta, &mut ws.d);
        sin_cos_soa::<S>(ws.n, pad, true, &ws.theta, &mut ws.sin, &mut ws.cos);
        let standard = robot.convention() == Convention::Standard;
        for g in 0..groups {
            match (standard, want_jac) {
                (true, true) => group::<S, true, true>(s, robot, ws, g),
                (true, false) => group::<S, true, false>(s, robot, ws, g),
                (false, true) => group::<S, false, true>(s, robot, ws, g),
                (false, false) => group::<S, false, false>(s, robot, ws, g),
            }
        }
    }
}

/// `Rx(α)ᵀ` applied to the (y, z) components of two frame axes: `(y·ca + z·sa, z·ca − y·sa)`
/// component by component, by the joint's [`Twist`].
#[inline(always)]
fn rx_t3<S: Simd>(tw: Twist, sa: V<S>, ca: V<S>, y: V3<S>, z: V3<S>) -> (V3<S>, V3<S>) {
    let (yx, zx) = tw.rx_t(sa, ca, y.x, z.x);
    let (yy, zy) = tw.rx_t(sa, ca, y.y, z.y);
    let (yz, zz) = tw.rx_t(sa, ca, y.z, z.z);
    (V3::new(yx, yy, yz), V3::new(zx, zy, zz))
}

/// `p + axis·len`, `p` itself where the constant `len` is zero.
#[inline(always)]
fn along<S: Simd>(s: S, p: V3<S>, axis: V3<S>, len: f64) -> V3<S> {
    if len == 0.0 { p } else { axis.scale_add(V::splat(s, len), p) }
}

/// `p + axis·len` of a per-lane offset, `p` where it is a known zero.
#[inline(always)]
fn along_k<S: Simd>(len: K<S>, p: V3<S>, axis: V3<S>) -> V3<S> {
    match len {
        K::Zero => p,
        K::Val { v, .. } => axis.scale_add(v, p),
    }
}

/// One lane group: `kinematics::dh_compose` joint by joint, the tool, the Jacobian columns.
#[inline(always)]
fn group<S: Simd, const STANDARD: bool, const JAC: bool>(s: S, robot: &Robot, ws: &mut FkLanes, g: usize) {
    let n = ws.n;
    let base = robot.base();
    let mut r = M3::splat(s, &base.matrix3);
    let mut p = V3::splat(s, base.translation);
    for (i, joint) in robot.joints().iter().enumerate() {
        let (st, ct) = (V::load(s, &ws.sin, i, g), V::load(s, &ws.cos, i, g));
        let (tw, sa, ca) = ws.twists[i];
        let (sa, ca) = (V::splat(s, sa), V::splat(s, ca));
        // the offsets along x (a) and z (d) of the step, left out where they are zero
        let a = joint.a();
        let d = if joint.is_revolute() { K::splat(s, joint.d()) } else { K::lanes(V::load(s, &ws.d, i, g)) };
        let (x, y, z) = (r.x, r.y, r.z);
        if STANDARD {
            if JAC {
                z.store_scratch(&mut ws.axes, 6 * i);
                p.store_scratch(&mut ws.axes, 6 * i + 3);
            }
            let xn = x.scale_add(ct, y.scale(st));
            let y0 = y.scale_sub(ct, x.scale(st));
            let (yn, zn) = rx_t3(tw, sa, ca, y0, z);
            p = along(s, along_k(d, p, z), xn, a);
            r = M3 { x: xn, y: yn, z: zn };
        } else {
            let p1 = along(s, p, x, a);
            let (y1, z1) = rx_t3(tw, sa, ca, y, z);
            let xn = x.scale_add(ct, y1.scale(st));
            let yn = y1.scale_sub(ct, x.scale(st));
            p = along_k(d, p1, z1);
            r = M3 { x: xn, y: yn, z: z1 };
            if JAC {
                z1.store_scratch(&mut ws.axes, 6 * i);
                p.store_scratch(&mut ws.axes, 6 * i + 3);
            }
        }
    }
    let tool = robot.tool();
    if *tool != DAffine3::IDENTITY {
        // glam's DAffine3 product: R·R_tool, R·p_tool + p
        let rt = M3::splat(s, &tool.matrix3);
        let pt = V3::splat(s, tool.translation);
        p = r.mul(pt) + p;
        r = M3 { x: r.mul(rt.x), y: r.mul(rt.y), z: r.mul(rt.z) };
    }
    // pose rows: T[row][col] = R col `col` component `row`, T[row][3] = p[row]
    let out = &mut ws.out;
    for (c, col) in [r.x, r.y, r.z, p].into_iter().enumerate() {
        col.x.store(out, c, g);
        col.y.store(out, 4 + c, g);
        col.z.store(out, 8 + c, g);
    }
    if JAC {
        let zero = V::splat(s, 0.0);
        for (i, joint) in robot.joints().iter().enumerate() {
            let z = V3::load_scratch(s, &ws.axes, 6 * i);
            let (v, w) = if joint.is_revolute() {
                let pi = V3::load_scratch(s, &ws.axes, 6 * i + 3);
                (z.cross(p - pi), z)
            } else {
                (z, V3::new(zero, zero, zero))
            };
            for (k, x) in [v.x, v.y, v.z, w.x, w.y, w.z].into_iter().enumerate() {
                x.store(&mut ws.out, POSE_SOA + k * n + i, g);
            }
        }
    }
}
