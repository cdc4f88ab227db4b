//! Joint-space mass matrices of many configurations (composite-rigid-body algorithm):
//! `rnea_dynamics::crba_kernel` on SIMD lanes where it covers the robot (chains of up to 32
//! joints, both of its variants), else one state at a time; and its per-chunk buffers
//! (`CrbaLanes`).

use dh_model::{Convention, Robot};
use linalg::{Pack, Real, soa_index};
use pulp::{Simd, WithSimd};
use rnea_dynamics::{BASE_FRAME_FROM, CrbaData, CrbaModel, DynamicsWorkspace, Motors, crba};

use crate::drive::{CHUNK_ROWS, RowCost, drive1};
use crate::lanes::{ChunkDh, Lanes, MAX_LANES, check_rows, dispatch, lane_count, padded};
use crate::model::check_len;
use crate::workspaces::motors_variant;
use crate::{BatchError, BatchModel};

/// Mass matrices M(q) of the **full model** (rotor inertias and masses, [`Motors::Model`]:
/// the reference key `M`) by the CRBA (`rnea_dynamics::crba`, Featherstone 2008 ch. 6).
///
/// `q`: N × n; `mass`: N × n², each row the symmetric n × n matrix row-major.
///
/// # Errors
/// [`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row for a NaN/∞.
pub fn mass_matrix(m: &BatchModel, q: &[f64], mass: &mut [f64]) -> Result<(), BatchError> {
    mass_matrix_with(m, m.lanes(), q, mass, Motors::Model)
}

/// Mass matrices of the **rigid links alone** ([`Motors::None`]: the reference key
/// `M_rigid`). Arguments as [`mass_matrix`].
///
/// # Errors
/// As [`mass_matrix`].
pub fn mass_matrix_rigid(m: &BatchModel, q: &[f64], mass: &mut [f64]) -> Result<(), BatchError> {
    mass_matrix_with(m, m.lanes(), q, mass, Motors::None)
}

/// M(q) with `motors` at `lanes` ([`Lanes::PerRow`]: the scalar CRBA row by row).
pub(crate) fn mass_matrix_with(
    m: &BatchModel,
    lanes: Lanes,
    q: &[f64],
    mass: &mut [f64],
    motors: Motors,
) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("mass", mass, rows, n * n)?;
    let robot = m.robot();
    if lanes != Lanes::PerRow && crba_lanes_cover(robot) {
        return drive1(
            rows,
            RowCost::crba(n),
            mass,
            n * n,
            || m.workspaces().lease(motors_variant(motors), || CrbaLanes::new(robot, motors)),
            |ws, range, out| ws.run(robot, lanes, &q[range.start * n..range.end * n], range.start, MassOut::Rows(out)),
        );
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        mass,
        n * n,
        || m.workspaces().lease(0, || DynamicsWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                let mm =
                    crba(robot, ws, &q[row * n..(row + 1) * n], motors).map_err(|e| BatchError::dynamics(row, e))?;
                linalg::mat_to_rows(mm, &mut out[k * n * n..(k + 1) * n * n]);
            }
            Ok(())
        },
    )
}

/// The longest chain the SIMD kernel takes: its M buffer (n² values of [`CHUNK_ROWS`] rows) is
/// 256 KiB at 32 joints; longer chains run the scalar kernel per row.
pub(crate) const MAX_LANE_DOF: usize = 32;

/// Whether the SIMD kernel covers `robot`: chains of up to [`MAX_LANE_DOF`] joints.
pub(crate) fn crba_lanes_cover(robot: &Robot) -> bool {
    robot.dof() <= MAX_LANE_DOF
}

/// Per-chunk buffers of the CRBA kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct CrbaLanes {
    n: usize,
    model: CrbaModel,
    /// The DH variables of the chunk's rows.
    dh: ChunkDh,
    /// Each column's wrench (force, moment) on its way to the base, 6n vectors of the current
    /// lane group.
    wrench: Vec<f64>,
    /// Long chains: each joint axis as a Plücker line (angular, linear part) in frame {0}, 6n
    /// vectors of the current lane group (empty for short chains).
    lines: Vec<f64>,
    /// M of the current lane group, entry (r, c) at quantity r·n + c (both triangles, each
    /// pair from one value): n² vectors, contiguous, so that the group's M stays in L1 (in
    /// SoA form, with its stride of CHUNK_ROWS values, the n² quantities' lines share a
    /// sixteenth of L1's sets: a chain of 20 joints spent as long copying M out as computing it).
    group_mass: Vec<f64>,
}

/// Where [`CrbaLanes::run`] puts each lane group's M.
pub(crate) enum MassOut<'a> {
    /// The chunk's rows, row-major n × n matrices (rows × n²).
    Rows(&'a mut [f64]),
    /// SoA form: entry (r, c) at quantity r·n + c (both triangles), n² × CHUNK_ROWS, every
    /// lane up to the lane padding computed (padded lanes at q = 0, a valid M): for the
    /// CRBA + Cholesky kernel, which factors it in place.
    Soa(&'a mut [f64]),
}

impl CrbaLanes {
    /// Buffers for `robot` (which must be covered: [`crba_lanes_cover`]) with `motors`.
    pub(crate) fn new(robot: &Robot, motors: Motors) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        let lines = if n >= BASE_FRAME_FROM { z(6 * n) } else { Vec::new() };
        Self {
            n,
            model: CrbaModel::new(robot, motors),
            dh: ChunkDh::new(n),
            wrench: z(6 * n),
            lines,
            group_mass: vec![0.0; n * n * MAX_LANES],
        }
    }

    /// M(q) of the chunk's `q` (rows × n, rows ≤ CHUNK_ROWS; `first_row` its first row in the
    /// call) into `out`, each lane group's M copied out while it is in L1.
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        first_row: usize,
        out: MassOut<'_>,
    ) -> Result<(), crate::BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        let modified = robot.convention() == Convention::Modified;
        // a NaN/∞ in q: the first bad value's row
        check_rows("q", q, n, first_row)?;
        dispatch(lanes, CrbaOp { robot, ws: self, q, rows, pad, groups: pad / lane_count, modified, out });
        Ok(())
    }
}

/// The lane group's M (entry (i, c) at quantity i·n + c of `group`, both triangles stored by
/// the kernel from the same value: M is symmetric by construction) into its `rows` of `out`,
/// row-major n × n matrices, each written in order.
#[inline(always)]
fn to_rows(group: &[f64], lanes: usize, nn: usize, rows: std::ops::Range<usize>, out: &mut [f64]) {
    let first = rows.start;
    for (l, m) in out[first * nn..rows.end * nn].chunks_exact_mut(nn).enumerate() {
        for (x, v) in m.iter_mut().zip(group.chunks_exact(lanes)) {
            *x = v[l];
        }
    }
}

struct CrbaOp<'a> {
    robot: &'a Robot,
    ws: &'a mut CrbaLanes,
    q: &'a [f64],
    rows: usize,
    pad: usize,
    groups: usize,
    modified: bool,
    out: MassOut<'a>,
}

impl WithSimd for CrbaOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { robot, ws, q, rows, pad, groups, modified, mut out } = self;
        // inside the dispatched target features: these loops vectorise at this width
        ws.dh.fill::<S>(robot, q, rows, pad, true);
        for g in 0..groups {
            let CrbaLanes { model, dh, wrench, lines, group_mass, .. } = &mut *ws;
            let mut data = CrbaData { dh: dh.vars(), wrench, lines, mass: group_mass };
            if modified {
                rnea_dynamics::crba_kernel::<Pack<S>, true>(s, model, &mut data, g);
            } else {
                rnea_dynamics::crba_kernel::<Pack<S>, false>(s, model, &mut data, g);
            }
            let (nn, lanes) = (ws.n * ws.n, S::F64_LANES);
            match &mut out {
                MassOut::Rows(out) => to_rows(&ws.group_mass, lanes, nn, g * lanes..((g + 1) * lanes).min(rows), out),
                MassOut::Soa(out) => (0..nn).for_each(|k| {
                    Pack::<S>::load(s, &ws.group_mass, k * lanes).store(out, soa_index::<Pack<S>>(k, g, CHUNK_ROWS));
                }),
            }
        }
    }
}
