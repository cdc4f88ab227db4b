//! Forward dynamics by CRBA + Cholesky across configurations, for the models the ABA kernel
//! does not cover (Siciliano's full rotor model with coupled rotors): `fdyn_sim::fd_crba`
//! one configuration per lane. M(q) comes from the CRBA lane kernel (`crba_lanes.rs`), the
//! bias τ′(q, q̇) from the RNEA lane kernel at q̈ = 0 (`rnea_lanes.rs`), and `L·Lᵀ = M`,
//! `q̈ = L⁻ᵀ·L⁻¹·(τ − τ′)` in the column order and operation order of linalg's native
//! Cholesky backend (what `fdyn_sim` uses below `AUTO_FAER_THRESHOLD` joints), unfused.

use dh_model::Robot;
use fdyn_sim::{FdMethod, FdWorkspace};
use pulp::{Simd, WithSimd};
use rnea_dynamics::RneaOptions;

use crate::BatchError;
use crate::crba_lanes::CrbaLanes;
use crate::drive::CHUNK_ROWS;
use crate::lanes::{Lanes, V, check_rows, dispatch, first_bad_row, from_soa, lane_count, padded, to_soa};
use crate::rnea_lanes::RneaLanes;

/// Per-chunk buffers of the CRBA + Cholesky forward dynamics, built once per rayon task.
#[derive(Debug)]
pub(crate) struct FdCrbaLanes {
    n: usize,
    opts: RneaOptions,
    crba: CrbaLanes,
    rnea: RneaLanes,
    /// The chunk's M (rows × n², row-major) and τ′ (rows × n) from the lane kernels.
    mass: Vec<f64>,
    bias: Vec<f64>,
    /// M, then L in its lower triangle (entry (r, c) at quantity r·n + c), n² × CHUNK_ROWS.
    l: Vec<f64>,
    /// τ − τ′, then q̈; the pivots of the factorisation and the inverses of L's diagonal
    /// (as the scalar backend keeps them); n × CHUNK_ROWS each.
    b: Vec<f64>,
    pivots: Vec<f64>,
    inv: Vec<f64>,
    /// A scalar workspace for a chunk where a pivot fails: the scalar kernel names the error.
    scalar: FdWorkspace,
}

impl FdCrbaLanes {
    /// Buffers for `robot` with `opts`.
    pub(crate) fn new(robot: &Robot, opts: RneaOptions) -> Self {
        let n = robot.dof();
        let z = |k: usize| vec![0.0; k * CHUNK_ROWS];
        Self {
            n,
            opts,
            crba: CrbaLanes::new(robot, opts.motors),
            rnea: RneaLanes::new(robot, opts),
            mass: z(n * n),
            bias: z(n),
            l: z(n * n),
            b: z(n),
            pivots: z(n),
            inv: z(n),
            scalar: FdWorkspace::new(robot),
        }
    }

    /// q̈ (rows × n into `qdd`) of the chunk's `q`, `qd`, `tau` (rows × n, rows ≤
    /// CHUNK_ROWS), `first_row` its first row in the call.
    ///
    /// # Errors
    /// The lowest row's NaN/∞ (q before q̇ before τ within a row), else the lowest row whose
    /// M is not positive definite (the scalar kernel's error for that row).
    pub(crate) fn run(
        &mut self,
        robot: &Robot,
        lanes: Lanes,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        first_row: usize,
        qdd: &mut [f64],
    ) -> Result<(), BatchError> {
        let n = self.n;
        let rows = q.len() / n;
        first_bad_row([
            check_rows("q", q, n, first_row),
            check_rows("qd", qd, n, first_row),
            check_rows("tau", tau, n, first_row),
        ])?;
        self.crba.run(robot, lanes, q, first_row, &mut self.mass[..rows * n * n])?;
        self.rnea.run(robot, lanes, q, Some(qd), None, first_row, &mut self.bias[..rows * n])?;
        // τ − τ′ in the scalar order, then both into SoA
        for (b, &t) in self.bias[..rows * n].iter_mut().zip(tau) {
            *b = t - *b;
        }
        let lane_count = lane_count(lanes);
        let pad = padded(rows, lane_count);
        to_soa(&self.mass, n * n, rows, pad, 0.0, &mut self.l);
        to_soa(&self.bias, n, rows, pad, 0.0, &mut self.b);
        // padded lanes: M = 1, so that they factor harmlessly
        for i in 0..n {
            self.l[(i * n + i) * CHUNK_ROWS + rows..(i * n + i) * CHUNK_ROWS + pad].fill(1.0);
        }
        dispatch(lanes, CholeskyOp { n, ws: self, groups: pad / lane_count });
        let bad = |p: f64| !p.is_finite() || p <= 0.0;
        if let Some(r) = (0..rows).find(|&r| (0..n).any(|c| bad(self.pivots[c * CHUNK_ROWS + r]))) {
            // M of row r is not positive definite: the scalar kernel says how
            let row = first_row + r;
            let at = r * n..(r + 1) * n;
            let e = fdyn_sim::forward_dynamics(
                robot,
                &mut self.scalar,
                FdMethod::Crba,
                &q[at.clone()],
                &qd[at.clone()],
                &tau[at],
                self.opts,
            )
            .err()
            .map_or_else(
                || BatchError::NonFinite { row, index: 0, value: f64::NAN },
                |e| BatchError::simulation(row, e),
            );
            return Err(e);
        }
        from_soa(&self.b, n, rows, qdd);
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
        let one = V::splat(s, 1.0);
        for g in 0..groups {
            // left-looking, column by column: L[r][c] for r ≥ c
            for c in 0..n {
                for r in c..n {
                    let mut x = V::load(s, &ws.l, r * n + c, g);
                    for p in 0..c {
                        x = x - V::load(s, &ws.l, c * n + p, g) * V::load(s, &ws.l, r * n + p, g);
                    }
                    x.store(&mut ws.l, r * n + c, g);
                }
                let pivot = V::load(s, &ws.l, c * n + c, g);
                pivot.store(&mut ws.pivots, c, g);
                let d = pivot.sqrt();
                let inv = one / d;
                d.store(&mut ws.l, c * n + c, g);
                inv.store(&mut ws.inv, c, g);
                for r in c + 1..n {
                    (V::load(s, &ws.l, r * n + c, g) * inv).store(&mut ws.l, r * n + c, g);
                }
            }
            // L·y = b, then Lᵀ·x = y
            for c in 0..n {
                let y = V::load(s, &ws.b, c, g) * V::load(s, &ws.inv, c, g);
                y.store(&mut ws.b, c, g);
                for r in c + 1..n {
                    (V::load(s, &ws.b, r, g) - V::load(s, &ws.l, r * n + c, g) * y).store(&mut ws.b, r, g);
                }
            }
            for c in (0..n).rev() {
                let mut acc = V::load(s, &ws.b, c, g);
                for r in c + 1..n {
                    acc = acc - V::load(s, &ws.l, r * n + c, g) * V::load(s, &ws.b, r, g);
                }
                (acc * V::load(s, &ws.inv, c, g)).store(&mut ws.b, c, g);
            }
        }
    }
}
