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
use crate::crba_lanes::{CrbaLanes, MassOut, crba_lanes_cover};
use crate::drive::CHUNK_ROWS;
use crate::lanes::{Lanes, V, check_states, dispatch, from_soa, lane_count, padded, to_soa};
use crate::rnea_lanes::RneaLanes;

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
    /// M as the CRBA lane kernel writes it in SoA form, then L in its lower triangle (entry
    /// (r, c) at quantity r·n + c), n² × CHUNK_ROWS.
    l: Vec<f64>,
    /// τ − τ′, then q̈; the pivots of the factorisation and the inverses of L's diagonal
    /// (as the scalar backend keeps them); n × CHUNK_ROWS each.
    b: Vec<f64>,
    pivots: Vec<f64>,
    inv: Vec<f64>,
    /// A scalar workspace for a row whose pivot fails on the lanes, built when one does.
    scalar: Option<FdWorkspace>,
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
            bias: z(n),
            l: z(n * n),
            b: z(n),
            pivots: z(n),
            inv: z(n),
            scalar: None,
        }
    }

    /// q̈ (rows × n into `qdd`) of the chunk's `q`, `qd`, `tau` (rows × n, rows ≤
    /// CHUNK_ROWS), `first_row` its first row in the call.
    ///
    /// # Errors
    /// The lowest row's NaN/∞ (q before q̇ before τ within a row), else the lowest row whose
    /// M is not positive definite (the scalar kernel's error for that row, which also gives
    /// the q̈ of a row whose factorisation failed on the lanes alone).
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
        check_states(q, qd, tau, n, first_row)?;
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
        self.settle_failed_rows(robot, q, qd, tau, first_row, qdd)
    }

    /// The rows whose M did not factor on the lanes (a pivot ≤ 0 or not finite) decided by
    /// the scalar kernel: its q̈ into `qdd`, or its error (the lowest such row's).
    fn settle_failed_rows(
        &mut self,
        robot: &Robot,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        first_row: usize,
        qdd: &mut [f64],
    ) -> Result<(), BatchError> {
        let n = self.n;
        let bad = |p: f64| !p.is_finite() || p <= 0.0;
        for r in (0..q.len() / n).filter(|&r| (0..n).any(|c| bad(self.pivots[c * CHUNK_ROWS + r]))) {
            let at = r * n..(r + 1) * n;
            let scalar = self.scalar.get_or_insert_with(|| FdWorkspace::new(robot));
            let a = fdyn_sim::forward_dynamics(
                robot,
                scalar,
                FdMethod::Crba,
                &q[at.clone()],
                &qd[at.clone()],
                &tau[at.clone()],
                self.opts,
            )
            .map_err(|e| BatchError::simulation(first_row + r, e))?;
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
        ws.settle_failed_rows(&robot, &q, &qd, &tau, 0, &mut qdd).unwrap();
        let mut fdw = FdWorkspace::new(&robot);
        let at = 2 * n..3 * n;
        let want = fdyn_sim::forward_dynamics(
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
