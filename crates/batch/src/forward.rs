//! Forward dynamics of many configurations: `rnea_dynamics::aba_kernel` on SIMD lanes where
//! the ABA supports the model, else CRBA + Cholesky on SIMD lanes (chains shorter than
//! `rnea_dynamics::BASE_FRAME_FROM`), else one state at a time; and their per-chunk buffers
//! ([`AbaLanes`], [`FdCrbaLanes`]).

use dh_model::{Convention, Robot};

use linalg::{DVec3, Pack, Real, soa_index};
use pulp::{Simd, WithSimd};
use rnea_dynamics::{
    AbaData, AbaModel, DhVariables, DynamicsError, FdMethod, FdWorkspace, RneaOptions, aba_supports,
    forward_dynamics as fd,
};

use crate::crba::{CrbaLanes, MassOut, crba_lanes_cover};
use crate::drive::{CHUNK_ROWS, RowCost, drive1};
use crate::lanes::{ChunkDh, Lanes, check_states, dispatch, from_soa, lane_count, padded, to_soa};
use crate::model::check_len;
use crate::rnea::RneaLanes;
use crate::workspaces::variant;
use crate::{BatchError, BatchModel};

/// Forward dynamics q̈(q, q̇, τ) of the **full model** (gravity, friction, rotors: the
/// reference key `qdd_fd`, as `rnea_dynamics::forward_dynamics` with [`FdMethod::Auto`]): the ABA
/// where it supports the model, CRBA + Cholesky otherwise (Siciliano's full rotor model),
/// both on SIMD lanes (CRBA + Cholesky for chains of fewer than
/// `rnea_dynamics::BASE_FRAME_FROM` joints; longer ones row by row).
///
/// `q`, `qd`, `tau`: N × n (τ link side, N·m or N); `qdd`: N × n (rad/s² or m/s²).
///
/// # Errors
/// [`BatchError::Length`] for buffers of the wrong size,
/// [`BatchError::Input`] naming the row for a NaN/∞, [`BatchError::Algorithm`] naming the row
/// where M is not positive definite or a joint has no inertia.
pub fn forward_dynamics(m: &BatchModel, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) -> Result<(), BatchError> {
    forward_dynamics_with(m, m.lanes(), [q, qd, tau], qdd, RneaOptions::FULL)
}

/// Forward dynamics of the **rigid links alone** with gravity (no rotors, no friction: the
/// reference key `qdd_fd_rigid`). Arguments as [`forward_dynamics`].
///
/// # Errors
/// As [`forward_dynamics`].
pub fn forward_dynamics_rigid(
    m: &BatchModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<(), BatchError> {
    forward_dynamics_with(m, m.lanes(), [q, qd, tau], qdd, RneaOptions::RIGID)
}

/// q̈ of the states `[q, qd, tau]` with `opts` at `lanes` ([`Lanes::PerRow`]: the scalar
/// kernel row by row).
pub(crate) fn forward_dynamics_with(
    m: &BatchModel,
    lanes: Lanes,
    [q, qd, tau]: [&[f64]; 3],
    qdd: &mut [f64],
    opts: RneaOptions,
) -> Result<(), BatchError> {
    let n = m.dof();
    let rows = m.rows("q", q)?;
    check_len("qd", qd, rows, n)?;
    check_len("tau", tau, rows, n)?;
    check_len("qdd", qdd, rows, n)?;
    let robot = m.robot();
    if lanes != Lanes::PerRow && aba_supports(robot, opts) {
        return on_lanes::<AbaLanes>(m, lanes, RowCost::aba(n), [q, qd, tau], qdd, opts);
    }
    if lanes != Lanes::PerRow && fd_crba_lanes_cover(robot) {
        return on_lanes::<FdCrbaLanes>(m, lanes, RowCost::crba_cholesky(n), [q, qd, tau], qdd, opts);
    }
    drive1(
        rows,
        RowCost::PER_ROW,
        qdd,
        n,
        || m.workspaces().lease(0, || FdWorkspace::new(robot)),
        |ws, range, out| {
            for (k, row) in range.enumerate() {
                let r = row * n..(row + 1) * n;
                let a = fd(robot, ws, FdMethod::Auto, &q[r.clone()], &qd[r.clone()], &tau[r], opts)
                    .map_err(|e| BatchError::dynamics(row, e))?;
                out[k * n..(k + 1) * n].copy_from_slice(a);
            }
            Ok(())
        },
    )
}

/// A chunk's states (rows × n each, rows ≤ CHUNK_ROWS), checked finite, `first_row` its first
/// row in the call.
#[derive(Clone, Copy)]
struct Chunk<'a> {
    q: &'a [f64],
    qd: &'a [f64],
    tau: &'a [f64],
    rows: usize,
    first_row: usize,
}

/// A lane kernel of forward dynamics: its per-chunk buffers, built once per rayon task.
trait FdLanes: Send + 'static {
    /// Buffers for `robot` with `opts`.
    fn new(robot: &Robot, opts: RneaOptions) -> Self;

    /// Joints n.
    fn dof(&self) -> usize;

    /// q̈ (rows × n into `qdd`) of the chunk's finite states.
    ///
    /// # Errors
    /// The lowest row where the algorithm fails on the lanes.
    fn solve(&mut self, robot: &Robot, lanes: Lanes, chunk: Chunk<'_>, qdd: &mut [f64]) -> Result<(), BatchError>;

    /// q̈ (rows × n into `qdd`) of the chunk's `q`, `qd`, `tau` (rows × n, rows ≤
    /// CHUNK_ROWS), `first_row` its first row in the call.
    ///
    /// # Errors
    /// The lowest row's NaN/∞ (q before q̇ before τ within a row), else [`FdLanes::solve`]'s.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        first_row: usize,
        qdd: &mut [f64],
    ) -> Result<(), BatchError> {
        let n = self.dof();
        check_states(q, qd, tau, n, first_row)?;
        self.solve(robot, lanes, Chunk { q, qd, tau, rows: q.len() / n, first_row }, qdd)
    }
}

/// Forward dynamics of the states `[q, qd, tau]` into `qdd` on the lane kernel `W` at `lanes`.
fn on_lanes<W: FdLanes>(
    m: &BatchModel,
    lanes: Lanes,
    cost: RowCost,
    [q, qd, tau]: [&[f64]; 3],
    qdd: &mut [f64],
    opts: RneaOptions,
) -> Result<(), BatchError> {
    let (n, robot) = (m.dof(), m.robot());
    drive1(
        q.len() / n,
        cost,
        qdd,
        n,
        || m.workspaces().lease(variant(opts), || W::new(robot, opts)),
        |ws, range, out| {
            let r = range.start * n..range.end * n;
            ws.run(robot, lanes, &q[r.clone()], &qd[r.clone()], &tau[r], range.start, out)
        },
    )
}

/// Per-chunk buffers of the ABA kernel, built once per rayon task.
#[derive(Debug)]
pub(crate) struct AbaLanes {
    n: usize,
    opts: RneaOptions,
    model: AbaModel,
    /// The DH variables, q̇_i and τ_i minus friction of the chunk's rows, n × CHUNK_ROWS each.
    dh: ChunkDh,
    qd: Vec<f64>,
    tau: Vec<f64>,
    /// Velocity-product accelerations c_i (angular, linear) and rigid bias forces p_i
    /// (moment, force) of pass 1, 6n × CHUNK_ROWS each.
    c: Vec<f64>,
    p: Vec<f64>,
    /// U_i = I^A_i·S_i (angular, linear), 6n × CHUNK_ROWS; D_i and u_i, n × CHUNK_ROWS.
    u6: Vec<f64>,
    dd: Vec<f64>,
    u: Vec<f64>,
    /// q̈, n × CHUNK_ROWS.
    qdd: Vec<f64>,
}

impl FdLanes for AbaLanes {
    /// Buffers for `robot` with `opts` (which the ABA must support:
    /// `rnea_dynamics::aba_supports`).
    fn new(robot: &Robot, opts: RneaOptions) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        Self {
            n,
            opts,
            model: AbaModel::new(robot),
            dh: ChunkDh::new(n),
            qd: z(n),
            tau: z(n),
            c: z(6 * n),
            p: z(6 * n),
            u6: z(6 * n),
            dd: z(n),
            u: z(n),
            qdd: z(n),
        }
    }

    fn dof(&self) -> usize {
        self.n
    }

    /// # Errors
    /// The lowest row where a joint has no articulated inertia (D_i ≤ 0 or not finite, the
    /// joint nearest the tip, as the scalar kernel reports it).
    fn solve(&mut self, robot: &Robot, lanes: Lanes, chunk: Chunk<'_>, qdd: &mut [f64]) -> Result<(), BatchError> {
        let Chunk { q, qd, tau, rows, first_row } = chunk;
        let n = self.n;
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        let modified = robot.convention() == Convention::Modified;
        let gravity =
            if self.opts.gravity { -(robot.base().matrix3.transpose() * robot.gravity()) } else { DVec3::ZERO };
        let op = AbaOp { robot, ws: self, q, qd, tau, rows, pad, groups: pad / lane_count, modified, gravity };
        if !dispatch(lanes, op) {
            for r in 0..rows {
                let bad =
                    (0..n).rev().map(|i| (i, self.dd[i * CHUNK_ROWS + r])).find(|(_, d)| !d.is_finite() || *d <= 0.0);
                if let Some((joint, pivot)) = bad {
                    return Err(BatchError::dynamics(first_row + r, DynamicsError::Singular { joint, pivot }));
                }
            }
        }
        from_soa(&self.qdd, n, rows, qdd);
        Ok(())
    }
}

impl AbaLanes {
    /// The chunk's inputs in SoA: the DH variables, with linalg's unfused fdlibm sines and
    /// cosines (the scalar kernels' bit for bit: stanford's rigid q̈ amplifies their rounding,
    /// see `rnea_dynamics`'s ABA), q̇ and τ minus friction.
    #[inline(always)]
    fn prepare<S: Simd>(&mut self, robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64], rows: usize, pad: usize) {
        let n = self.n;
        self.dh.fill::<S>(robot, q, rows, pad, false);
        to_soa(qd, n, rows, pad, 0.0, &mut self.qd);
        to_soa(tau, n, rows, pad, 0.0, &mut self.tau);
        if self.opts.friction {
            rnea_dynamics::subtract_friction(&self.model, &self.qd, CHUNK_ROWS, pad, &mut self.tau);
        }
    }
}

struct AbaOp<'a> {
    robot: &'a Robot,
    ws: &'a mut AbaLanes,
    q: &'a [f64],
    qd: &'a [f64],
    tau: &'a [f64],
    rows: usize,
    pad: usize,
    groups: usize,
    modified: bool,
    /// The base's acceleration −g in frame {0}.
    gravity: DVec3,
}

impl WithSimd for AbaOp<'_> {
    /// Whether every row's D_i is positive and finite.
    type Output = bool;
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) -> bool {
        let Self { robot, ws, q, qd, tau, rows, pad, groups, modified, gravity } = self;
        // inside the dispatched target features: these loops vectorise at this width
        ws.prepare::<S>(robot, q, qd, tau, rows, pad);
        let AbaLanes { opts, model, dh, qd, tau, c, p, u6, u, dd, qdd, .. } = &mut *ws;
        let DhVariables { sin, cos, d, stride } = dh.vars();
        let mut data = AbaData { sin, cos, d, qd, tau, stride, c, p, u6, u, dd, qdd };
        for g in 0..groups {
            if modified {
                rnea_dynamics::aba_kernel::<Pack<S>, true>(s, model, opts.motors, &mut data, g, gravity);
            } else {
                rnea_dynamics::aba_kernel::<Pack<S>, false>(s, model, opts.motors, &mut data, g, gravity);
            }
        }
        // 0 < D ≤ f64::MAX (false for NaN), without a branch per value
        let dd = &ws.dd;
        (0..ws.n).all(|i| dd[i * CHUNK_ROWS..][..rows].iter().fold(true, |ok, &d| ok & (d > 0.0) & (d <= f64::MAX)))
    }
}

/// Whether the kernel covers `robot`: chains shorter than `rnea_dynamics::BASE_FRAME_FROM`.
/// Longer ones run the scalar kernel per row: the solve multiplies the rounding differences
/// of the lanes' M and τ′ (fused multiply-adds, ≤ 1.1e-15 of M's scale) by M's condition
/// number, and on random chains of 10 and 14 joints with the full rotor model that reached
/// 1.3e-14 and 4.9e-14 relative in q̈, past the 1e-14 the batch kernels keep to.
pub(crate) fn fd_crba_lanes_cover(robot: &Robot) -> bool {
    crba_lanes_cover(robot) && robot.dof() < rnea_dynamics::BASE_FRAME_FROM
}

/// Per-chunk buffers of the CRBA + Cholesky forward dynamics, built once per rayon task.
#[derive(Debug)]
pub(crate) struct FdCrbaLanes {
    n: usize,
    opts: RneaOptions,
    crba: CrbaLanes,
    rnea: RneaLanes,
    /// The chunk's τ′ (rows × n) from the RNEA lane kernel.
    bias: Vec<f64>,
    /// M as the CRBA lane kernel writes it in SoA form (symmetric), then L in its lower
    /// triangle (entry (r, c) at quantity c·n + r, `linalg::cholesky_update`), n² × CHUNK_ROWS.
    l: Vec<f64>,
    /// τ − τ′, then q̈; the pivots of the factorisation and the inverses of L's diagonal
    /// (as the scalar backend keeps them); n × CHUNK_ROWS each.
    b: Vec<f64>,
    pivots: Vec<f64>,
    inv: Vec<f64>,
    /// A scalar workspace for a row whose pivot fails on the lanes, built when one does.
    scalar: Option<FdWorkspace>,
}

impl FdLanes for FdCrbaLanes {
    fn new(robot: &Robot, opts: RneaOptions) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        Self {
            n,
            opts,
            crba: CrbaLanes::new(robot, opts.motors),
            rnea: RneaLanes::new(robot, opts),
            bias: z(n),
            l: z(n * n),
            b: z(n),
            pivots: z(n),
            inv: z(n),
            scalar: None,
        }
    }

    fn dof(&self) -> usize {
        self.n
    }

    /// # Errors
    /// The lowest row whose M is not positive definite (the scalar kernel's error for that
    /// row, which also gives the q̈ of a row whose factorisation failed on the lanes alone).
    fn solve(&mut self, robot: &Robot, lanes: Lanes, chunk: Chunk<'_>, qdd: &mut [f64]) -> Result<(), BatchError> {
        let Chunk { q, qd, tau, rows, first_row } = chunk;
        let n = self.n;
        // M straight into l in SoA form (its padded lanes are M at q = 0, which factors
        // harmlessly)
        self.crba.run(robot, lanes, q, first_row, MassOut::Soa(&mut self.l))?;
        self.rnea.run(robot, lanes, q, Some(qd), None, first_row, &mut self.bias[..rows * n])?;
        // τ − τ′ in the scalar order, then into SoA
        for (b, &t) in self.bias[..rows * n].iter_mut().zip(tau) {
            *b = t - *b;
        }
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        to_soa(&self.bias, n, rows, pad, 0.0, &mut self.b);
        dispatch(lanes, CholeskyOp { n, ws: self, groups: pad / lane_count });
        from_soa(&self.b, n, rows, qdd);
        self.settle_failed_rows(robot, chunk, qdd)
    }
}

impl FdCrbaLanes {
    /// The rows whose M did not factor on the lanes (a pivot ≤ 0 or not finite) decided by
    /// the scalar kernel: its q̈ into `qdd`, or its error (the lowest such row's).
    fn settle_failed_rows(&mut self, robot: &Robot, chunk: Chunk<'_>, qdd: &mut [f64]) -> Result<(), BatchError> {
        let Chunk { q, qd, tau, first_row, .. } = chunk;
        let n = self.n;
        let bad = |p: f64| !p.is_finite() || p <= 0.0;
        for r in (0..q.len() / n).filter(|&r| (0..n).any(|c| bad(self.pivots[c * CHUNK_ROWS + r]))) {
            let at = r * n..(r + 1) * n;
            let scalar = self.scalar.get_or_insert_with(|| FdWorkspace::new(robot));
            let a = rnea_dynamics::forward_dynamics(
                robot,
                scalar,
                FdMethod::Crba,
                &q[at.clone()],
                &qd[at.clone()],
                &tau[at.clone()],
                self.opts,
            )
            .map_err(|e| BatchError::dynamics(first_row + r, e))?;
            qdd[at].copy_from_slice(a);
        }
        Ok(())
    }
}

struct CholeskyOp<'a> {
    n: usize,
    ws: &'a mut FdCrbaLanes,
    groups: usize,
}

impl WithSimd for CholeskyOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        let Self { n, ws, groups } = self;
        type T<S> = Pack<S>;
        for g in 0..groups {
            for c in 0..n {
                let pivot = linalg::cholesky_update::<T<S>>(s, &mut ws.l, n, c, g, CHUNK_ROWS);
                pivot.store(&mut ws.pivots, soa_index::<T<S>>(c, g, CHUNK_ROWS));
                let inv = linalg::cholesky_scale::<T<S>>(s, &mut ws.l, n, c, g, CHUNK_ROWS, pivot);
                inv.store(&mut ws.inv, soa_index::<T<S>>(c, g, CHUNK_ROWS));
            }
            linalg::cholesky_solve::<T<S>>(s, &ws.l, &ws.inv, &mut ws.b, n, g, CHUNK_ROWS);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row whose factorisation failed on the lanes gets the scalar kernel's q̈, the others
    /// keep the lanes' values.
    #[test]
    fn a_row_that_fails_on_the_lanes_is_settled_by_the_scalar_kernel() {
        let robot = Robot::builtin("puma560").unwrap();
        let n = robot.dof();
        let rows = 5;
        let mut rng = test_kit::SplitMix64::new(3);
        let q: Vec<f64> = (0..rows).flat_map(|_| test_kit::random_configuration(&robot, &mut rng)).collect();
        let qd = test_kit::random_vector(rows * n, -2.0, 2.0, &mut rng);
        let tau = test_kit::random_vector(rows * n, -2.0, 2.0, &mut rng);
        let mut ws = FdCrbaLanes::new(&robot, RneaOptions::FULL);
        let mut qdd = vec![0.0; rows * n];
        ws.run(&robot, Lanes::Auto, &q, &qd, &tau, 0, &mut qdd).unwrap();
        let lanes = qdd.clone();
        qdd[2 * n..3 * n].fill(f64::NAN);
        ws.pivots[CHUNK_ROWS + 2] = -1.0;
        ws.settle_failed_rows(&robot, Chunk { q: &q, qd: &qd, tau: &tau, rows, first_row: 0 }, &mut qdd).unwrap();
        let mut fdw = FdWorkspace::new(&robot);
        let at = 2 * n..3 * n;
        let want = rnea_dynamics::forward_dynamics(
            &robot,
            &mut fdw,
            FdMethod::Crba,
            &q[at.clone()],
            &qd[at.clone()],
            &tau[at],
            RneaOptions::FULL,
        )
        .unwrap()
        .to_vec();
        assert_eq!(&qdd[2 * n..3 * n], &want[..]);
        assert_eq!(&qdd[..2 * n], &lanes[..2 * n]);
        assert_eq!(&qdd[3 * n..], &lanes[3 * n..]);
        assert!(test_kit::max_rel_err(&want, &lanes[2 * n..3 * n]) <= 1e-14);
    }
}
