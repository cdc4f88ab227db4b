//! Forward kinematics and the geometric Jacobian of many configurations.

use dh_model::{Convention, Robot};
use kinematics::{FkSink, KinematicsWorkspace, forward_kinematics};
use linalg::{M3, Pack, Real, V3};
use pulp::{Simd, WithSimd};

use crate::drive::{CHUNK_ROWS, RowCost, drive, drive1};
use crate::lanes::{ChunkDh, Lanes, check_rows, dispatch, lane_count, padded};
use crate::model::check_len;
use crate::{BatchError, BatchModel};

/// Values per row of a pose buffer: the 4 × 4 homogeneous transform, row-major.
pub const POSE_WIDTH: usize = 16;

/// End-effector poses `T = base·A_1(q_1)⋯A_n(q_n)·tool` (the reference key `T`, as
/// [`kinematics::forward_kinematics`]) of N configurations.
///
/// `q`: N × n (rad or m), row-major, N = `q.len() / n`; `poses`: N × 16, each row the 4 × 4
/// transform row-major (last row 0 0 0 1).
///
/// # Errors
/// [`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row for a NaN/∞.
pub fn fk(m: &BatchModel, q: &[f64], poses: &mut [f64]) -> Result<(), BatchError> {
    fk_at(m, m.lanes(), q, poses)
}

/// [`fk`] at `lanes` ([`Lanes::PerRow`]: the scalar kernel row by row).
pub(crate) fn fk_at(m: &BatchModel, lanes: Lanes, q: &[f64], poses: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("poses", poses, rows, POSE_WIDTH)?;
    let robot = m.robot();
    if lanes != Lanes::PerRow {
        return fk_lanes::<false>(m, lanes, q, poses);
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        poses,
        POSE_WIDTH,
        || m.workspaces().lease(0, || KinematicsWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                let t = forward_kinematics(robot, ws, &q[row * n..(row + 1) * n])
                    .map_err(|e| BatchError::kinematics(row, e))?;
                write_pose(t, &mut out[k * POSE_WIDTH..(k + 1) * POSE_WIDTH]);
            }
            Ok(())
        },
    )
}

/// Poses (as [`fk`]) and geometric Jacobians (the reference key `J`, as
/// [`kinematics::jacobian`]: world frame, of the tool-frame origin, rows `vx vy vz ωx ωy ωz`)
/// of N configurations.
///
/// `q`: N × n; `poses`: N × 16; `jac`: N × 6n, each row the 6 × n Jacobian row-major.
///
/// # Errors
/// As [`fk`], and [`BatchError::Length`] for a `jac` of the wrong size.
pub fn fk_jacobian(m: &BatchModel, q: &[f64], poses: &mut [f64], jac: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("poses", poses, rows, POSE_WIDTH)?;
    check_len("jac", jac, rows, 6 * n)?;
    let robot = m.robot();
    if m.lanes() != Lanes::PerRow {
        return drive(
            rows,
            RowCost::fk_jacobian(n),
            poses,
            POSE_WIDTH,
            jac,
            6 * n,
            || m.workspaces().lease(0, || FkLanes::new(robot)),
            |ws, range, out_t, out_j| {
                ws.run(robot, m.lanes(), &q[range.start * n..range.end * n], range.start, out_t, Some(out_j))
            },
        );
    }
    drive(
        rows,
        RowCost::PER_ROW,
        poses,
        POSE_WIDTH,
        jac,
        6 * n,
        || m.workspaces().lease(0, || KinematicsWorkspace::new(robot)),
        |ws, range, out_t, out_j| {
            for (k, row) in range.enumerate() {
                let j = jacobian_row(robot, ws, q, row)?;
                linalg::mat_to_rows(j, &mut out_j[k * 6 * n..(k + 1) * 6 * n]);
                // the Jacobian call computed every frame: the end effector is in the workspace
                write_pose(ws.end_effector(), &mut out_t[k * POSE_WIDTH..(k + 1) * POSE_WIDTH]);
            }
            Ok(())
        },
    )
}

/// Geometric Jacobians alone (as [`fk_jacobian`], the poses computed in a chunk's scratch
/// and not handed back) at `lanes`: `q` N × n, `jac` N × 6n.
///
/// # Errors
/// As [`fk_jacobian`].
pub(crate) fn jacobians(m: &BatchModel, lanes: Lanes, q: &[f64], jac: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("jac", jac, rows, 6 * n)?;
    let robot = m.robot();
    if lanes != Lanes::PerRow {
        return fk_lanes::<true>(m, lanes, q, jac);
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        jac,
        6 * n,
        || m.workspaces().lease(0, || KinematicsWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                let j = jacobian_row(robot, ws, q, row)?;
                linalg::mat_to_rows(j, &mut out[k * 6 * n..(k + 1) * 6 * n]);
            }
            Ok(())
        },
    )
}

/// The lane path of [`fk`] (`out`: rows × 16 poses) or, with `JAC`, of [`jacobians`] (`out`:
/// rows × 6n Jacobians, the poses in a chunk's scratch), at `lanes`.
fn fk_lanes<const JAC: bool>(m: &BatchModel, lanes: Lanes, q: &[f64], out: &mut [f64]) -> Result<(), BatchError> {
    let (n, robot) = (m.dof(), m.robot());
    let (cost, width) = if JAC { (RowCost::fk_jacobian(n), 6 * n) } else { (RowCost::fk(n), POSE_WIDTH) };
    let lease = || m.workspaces().lease(0, || FkLanes::new(robot));
    drive1(q.len() / n, cost, out, width, lease, |ws, range, out| {
        let q = &q[range.start * n..range.end * n];
        if JAC {
            let mut poses = [0.0; CHUNK_ROWS * POSE_WIDTH];
            ws.run(robot, lanes, q, range.start, &mut poses[..range.len() * POSE_WIDTH], Some(out))
        } else {
            ws.run(robot, lanes, q, range.start, out, None)
        }
    })
}

/// The Jacobian of row `row` of `q` by the scalar kernel.
fn jacobian_row<'w>(
    robot: &Robot,
    ws: &'w mut KinematicsWorkspace,
    q: &[f64],
    row: usize,
) -> Result<linalg::MatRef<'w>, BatchError> {
    let n = robot.dof();
    kinematics::jacobian(robot, ws, &q[row * n..(row + 1) * n]).map_err(|e| BatchError::kinematics(row, e))
}

/// `t` as 16 values, row-major.
pub(crate) fn write_pose(t: &linalg::DAffine3, dst: &mut [f64]) {
    let rows = linalg::affine_to_rows(t);
    for (r, row) in rows.iter().enumerate() {
        dst[r * 4..r * 4 + 4].copy_from_slice(row);
    }
}

/// SoA values of a pose: rows 0–2 of the 4 × 4 transform, row-major (the last row is
/// constant).
const POSE_SOA: usize = 12;

/// Per-chunk buffers of the FK/Jacobian kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct FkLanes {
    n: usize,
    /// The DH variables of the chunk's rows.
    dh: ChunkDh,
    /// Each joint's constants (`kinematics::FkJoint`).
    consts: Vec<kinematics::FkJoint>,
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
        let consts = kinematics::FkJoint::of_robot(robot);
        Self { n, dh: ChunkDh::new(n), consts, axes: z(6 * n), out: z(POSE_SOA + 6 * n) }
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
        ws.dh.fill::<S>(robot, q, rows, pad, true);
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

/// The joint axes of a lane group into the kernel's scratch, for the Jacobian (`JAC`).
struct Axes<'a, const JAC: bool> {
    axes: &'a mut [f64],
}

impl<T: Real, const JAC: bool> FkSink<T> for Axes<'_, JAC> {
    #[inline(always)]
    fn joint(&mut self, i: usize, z: V3<T>, zp: V3<T>, _: &M3<T>, _: V3<T>) {
        if JAC {
            z.store_packed(self.axes, 6 * i);
            zp.store_packed(self.axes, 6 * i + 3);
        }
    }
}

/// One lane group: `kinematics::fk_kernel`, then the pose and the Jacobian columns into the
/// SoA results.
#[inline(always)]
fn group<S: Simd, const STANDARD: bool, const JAC: bool>(s: S, robot: &Robot, ws: &mut FkLanes, g: usize) {
    type T<S> = Pack<S>;
    let n = ws.n;
    let mut sink = Axes::<JAC> { axes: &mut ws.axes };
    let (r, p) =
        kinematics::fk_kernel::<T<S>, STANDARD, _>(s, robot, &ws.consts, ws.dh.sin_cos_d(), CHUNK_ROWS, g, &mut sink);
    let at = |k: usize| k * CHUNK_ROWS + g * T::<S>::LANES;
    // pose rows: T[row][col] = R col `col` component `row`, T[row][3] = p[row]
    let out = &mut ws.out;
    for (c, col) in [r.x, r.y, r.z, p].into_iter().enumerate() {
        col.x.store(out, at(c));
        col.y.store(out, at(4 + c));
        col.z.store(out, at(8 + c));
    }
    if JAC {
        let zero = T::<S>::splat(s, 0.0);
        for (i, joint) in robot.joints().iter().enumerate() {
            let z = V3::load_packed(s, &ws.axes, 6 * i);
            let zp = V3::load_packed(s, &ws.axes, 6 * i + 3);
            let (v, w) = kinematics::jacobian_column(zero, joint.is_revolute(), z, zp, p);
            for (k, x) in [v.x, v.y, v.z, w.x, w.y, w.z].into_iter().enumerate() {
                x.store(&mut ws.out, at(POSE_SOA + k * n + i));
            }
        }
    }
}
