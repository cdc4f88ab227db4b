//! Inverse dynamics of many configurations: τ (full and rigid), gravity and bias torques.

use std::ops::Range;

use dh_model::{Convention, Robot};
use linalg::Pack;
use pulp::{Simd, WithSimd};
use rnea_dynamics::{DynamicsWorkspace, Motors, RneaInputs, RneaModel, RneaOptions, bias_torques, gravity_torques};

use crate::drive::{CHUNK_ROWS, RowCost, drive1};
use crate::lanes::{ChunkDh, Lanes, check_rows, dispatch, first_bad_row, lane_count, padded, to_soa};
use crate::model::check_len;
use crate::workspaces::variant;
use crate::{BatchError, BatchModel};

/// Inverse dynamics τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) + τ_f(q̇) of the **full model**: gravity,
/// friction and the robot's rotors ([`RneaOptions::FULL`], the reference key `tau`, what
/// `rnea_dynamics::rnea` computes by default).
///
/// `q`, `qd`, `qdd`: N × n (rad, rad/s, rad/s², or m … for prismatic joints); `tau`: N × n
/// (N·m or N, link side).
///
/// # Errors
/// [`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row and the argument for a NaN/∞.
pub fn rnea(m: &BatchModel, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    rnea_with(m, q, qd, qdd, tau, RneaOptions::FULL)
}

/// Inverse dynamics of the **rigid links alone** with gravity, no rotors, no friction
/// ([`RneaOptions::RIGID`], the reference key `tau_rigid`). Arguments as [`rnea`].
///
/// # Errors
/// As [`rnea`].
pub fn rnea_rigid(m: &BatchModel, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    rnea_with(m, q, qd, qdd, tau, RneaOptions::RIGID)
}

/// Gravity torques g(q) with the rotor masses, without friction (the reference key
/// `gravity_torque`, `rnea_dynamics::gravity_torques` with [`Motors::Model`]).
/// `q`, `tau`: N × n.
///
/// # Errors
/// As [`rnea`].
pub fn gravity(m: &BatchModel, q: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    gravity_at(m, m.lanes(), q, tau)
}

/// [`gravity`] at `lanes` ([`Lanes::PerRow`]: the scalar kernel row by row).
pub(crate) fn gravity_at(m: &BatchModel, lanes: Lanes, q: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("tau", tau, rows, n)?;
    let robot = m.robot();
    let opts = RneaOptions { gravity: true, friction: false, motors: Motors::Model };
    inverse_dynamics((m, lanes), rows, [q, &[], &[]], tau, opts, |ws, row, out| {
        let r = row * n..(row + 1) * n;
        out.copy_from_slice(
            gravity_torques(robot, ws, &q[r], Motors::Model).map_err(|e| BatchError::dynamics(row, e))?,
        );
        Ok(())
    })
}

/// Bias torques τ′ = C(q, q̇)·q̇ + g(q) + τ_f(q̇) of the full model (rotors, friction:
/// `rnea_dynamics::bias_torques` with [`RneaOptions::FULL`], [`rnea`] at q̈ = 0).
/// `q`, `qd`, `tau`: N × n.
///
/// # Errors
/// As [`rnea`].
pub fn bias(m: &BatchModel, q: &[f64], qd: &[f64], tau: &mut [f64]) -> Result<(), BatchError> {
    torques(m, m.lanes(), [q, qd], None, tau, RneaOptions::FULL)
}

/// [`rnea`] with explicit options (gravity, friction, rotors).
///
/// # Errors
/// As [`rnea`].
pub fn rnea_with(
    m: &BatchModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
    opts: RneaOptions,
) -> Result<(), BatchError> {
    torques(m, m.lanes(), [q, qd], Some(qdd), tau, opts)
}

/// τ(q, q̇, q̈) with `opts`, or the bias torques τ(q, q̇, 0) (`rnea_dynamics::bias_torques`)
/// where `qdd` is `None`, at `lanes` ([`Lanes::PerRow`]: the scalar kernel row by row).
pub(crate) fn torques(
    m: &BatchModel,
    lanes: Lanes,
    [q, qd]: [&[f64]; 2],
    qdd: Option<&[f64]>,
    tau: &mut [f64],
    opts: RneaOptions,
) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("qd", qd, rows, n)?;
    if let Some(qdd) = qdd {
        check_len("qdd", qdd, rows, n)?;
    }
    check_len("tau", tau, rows, n)?;
    let robot = m.robot();
    inverse_dynamics((m, lanes), rows, [q, qd, qdd.unwrap_or(&[])], tau, opts, |ws, row, out| {
        let r = row * n..(row + 1) * n;
        let (q, qd) = (&q[r.clone()], &qd[r.clone()]);
        let t = match qdd {
            Some(qdd) => rnea_dynamics::rnea(robot, ws, q, qd, &qdd[r], opts),
            None => bias_torques(robot, ws, q, qd, opts),
        };
        out.copy_from_slice(t.map_err(|e| BatchError::dynamics(row, e))?);
        Ok(())
    })
}

/// Rows `r` of a state block, `None` for a block not given (empty).
fn part(v: &[f64], r: Range<usize>) -> Option<&[f64]> {
    (!v.is_empty()).then(|| &v[r])
}

/// The inverse-dynamics family over `rows` states `[q, qd, qdd]` (an empty `qd`/`qdd`: zero,
/// not read), model `opts`: on the lane kernel, or (`Lanes::PerRow`) row by row through
/// `scalar(ws, row, out)`, which writes row `row`'s n torques into `out`.
fn inverse_dynamics(
    (m, lanes): (&BatchModel, Lanes),
    rows: usize,
    [q, qd, qdd]: [&[f64]; 3],
    tau: &mut [f64],
    opts: RneaOptions,
    scalar: impl Fn(&mut DynamicsWorkspace, usize, &mut [f64]) -> Result<(), BatchError> + Sync + Send,
) -> Result<(), BatchError> {
    let n = m.dof();
    let robot = m.robot();
    if lanes != Lanes::PerRow {
        return drive1(
            rows,
            RowCost::rnea(n),
            tau,
            n,
            || m.workspaces().lease(variant(opts), || RneaLanes::new(robot, opts)),
            |ws, range, out| {
                let r = range.start * n..range.end * n;
                ws.run(robot, lanes, &q[r.clone()], part(qd, r.clone()), part(qdd, r.clone()), range.start, out)
            },
        );
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        tau,
        n,
        || m.workspaces().lease(0, || DynamicsWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                scalar(ws, row, &mut out[k * n..(k + 1) * n])?;
            }
            Ok(())
        },
    )
}

/// Per-chunk buffers of the RNEA kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct RneaLanes {
    n: usize,
    opts: RneaOptions,
    model: RneaModel,
    /// The DH variables, q̇_i, q̈_i and the joint-local torque (reflected inertia, friction)
    /// of the chunk's rows, n × CHUNK_ROWS each.
    dh: ChunkDh,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    /// Link forces and moments of the forward pass, 6n × CHUNK_ROWS.
    links: Vec<f64>,
}

impl RneaLanes {
    /// Buffers for `robot` with `opts`.
    pub(crate) fn new(robot: &Robot, opts: RneaOptions) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        Self {
            n,
            opts,
            model: RneaModel::new(robot),
            dh: ChunkDh::new(n),
            qd: z(n),
            qdd: z(n),
            tau: z(n),
            links: z(6 * n),
        }
    }

    /// τ (rows × n into `tau`) of the chunk's `q`, `qd`, `qdd` (rows × n; `None`: zero),
    /// `first_row` its first row in the call.
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        qd: Option<&[f64]>,
        qdd: Option<&[f64]>,
        first_row: usize,
        tau: &mut [f64],
    ) -> Result<(), crate::BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        // a NaN/∞ in the inputs: the first bad value's row (θ or d overflowing on finite
        // inputs computes on, as the scalar kernel would)
        let check = |what, v: Option<&[f64]>| v.map_or(Ok(()), |v| check_rows(what, v, n, first_row));
        first_bad_row([check("q", Some(q)), check("qd", qd), check("qdd", qdd)])?;
        dispatch(lanes, RneaOp { robot, ws: self, q, qd, qdd, rows, pad, lane_count });
        crate::lanes::from_soa(&self.tau, n, rows, tau);
        Ok(())
    }

    /// The chunk's inputs in SoA (the DH variables with their sines and cosines), and the
    /// joint-local torque (reflected inertia, friction), in the scalar kernel's order.
    #[inline(always)]
    fn prepare<S: Simd>(
        &mut self,
        robot: &Robot,
        q: &[f64],
        qd: Option<&[f64]>,
        qdd: Option<&[f64]>,
        rows: usize,
        pad: usize,
    ) {
        let n = self.n;
        self.dh.fill::<S>(robot, q, rows, pad, true);
        for (src, dst) in [(qd, &mut self.qd), (qdd, &mut self.qdd)] {
            match src {
                Some(v) => to_soa(v, n, rows, pad, 0.0, dst),
                None => (0..n).for_each(|i| dst[i * CHUNK_ROWS..i * CHUNK_ROWS + pad].fill(0.0)),
            }
        }
        rnea_dynamics::joint_local_torques(&self.model, self.opts, &self.qd, &self.qdd, CHUNK_ROWS, pad, &mut self.tau);
    }
}

struct RneaOp<'a> {
    robot: &'a Robot,
    ws: &'a mut RneaLanes,
    q: &'a [f64],
    qd: Option<&'a [f64]>,
    qdd: Option<&'a [f64]>,
    rows: usize,
    pad: usize,
    lane_count: usize,
}

impl WithSimd for RneaOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { robot, ws, q, qd, qdd, rows, pad, lane_count } = self;
        // inside the dispatched target features: these loops vectorise at this width
        ws.prepare::<S>(robot, q, qd, qdd, rows, pad);
        let groups = pad / lane_count;
        let modified = robot.convention() == Convention::Modified;
        for g in 0..groups {
            if modified {
                group::<S, true>(s, robot, ws, g);
            } else {
                group::<S, false>(s, robot, ws, g);
            }
        }
    }
}

/// One lane group: `rnea_dynamics::rnea_kernel` on the chunk's SoA buffers.
#[inline(always)]
fn group<S: Simd, const MODIFIED: bool>(s: S, robot: &Robot, ws: &mut RneaLanes, g: usize) {
    let RneaLanes { opts, model, dh, qd, qdd, tau, links, .. } = ws;
    let inp = RneaInputs { dh: dh.vars(), qd, qdd };
    rnea_dynamics::rnea_kernel::<Pack<S>, MODIFIED, ()>(
        s,
        robot,
        model,
        opts.motors,
        opts.gravity,
        &inp,
        g,
        None,
        links,
        tau,
        &mut (),
    );
}
