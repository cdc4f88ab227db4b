//! `serialink sample`: a dataset of N random states and the quantities `--compute` asks for,
//! streamed chunk by chunk (memory independent of N).
//!
//! Every row draws, from one SplitMix64 stream seeded with `--seed`, q uniform inside the
//! joint limits (revolute joints without limits in [−π, π], prismatic ones in [0, 1] m), then
//! q̇ uniform in [−1, 1] rad/s (m/s), q̈ in [−1, 1] rad/s² (m/s²) and τ_in in [−1, 1] N·m (N)
//! per joint; all four are drawn for every row, so a seed gives the same states whatever is
//! computed. The table holds q and the blocks the computation reads.

use std::path::Path;

use batch::BatchModel;
use dh_model::{JointType, Robot};
use linalg::SplitMix64;

use crate::args::{require_dense_size, use_threads};
use crate::cli::SampleArgs;
use crate::error::CliError;
use crate::outfile::check_outputs;
use crate::table::{column_names, format_of, needed_blocks, parse_compute, write_table};

/// One random state: q inside the limits, q̇, q̈, τ_in in [−1, 1].
fn draw(robot: &Robot, rng: &mut SplitMix64, r: batch::StateRowMut<'_>) {
    for (x, j) in r.q.iter_mut().zip(robot.joints()) {
        *x = match (j.qlim(), j.kind()) {
            (Some([lo, hi]), _) => rng.uniform(lo, hi),
            (None, JointType::Revolute) => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            (None, JointType::Prismatic) => rng.uniform(0.0, 1.0),
        };
    }
    for v in [r.qd, r.qdd, r.tau] {
        for x in v.iter_mut() {
            *x = rng.uniform(-1.0, 1.0);
        }
    }
}

/// `serialink sample`.
///
/// # Errors
/// Bad arguments or robot (exit code 2), a result that overflows, a write error.
pub fn run(a: &SampleArgs) -> Result<(), CliError> {
    let robot = a.robot.load()?;
    let what = parse_compute(&a.compute)?;
    if what.mass || what.tau_derivatives || what.qdd_derivatives {
        require_dense_size("sample --compute M, dtau or dqdd", &robot)?;
    }
    let output = Path::new(&a.output);
    let format = format_of("output", output)?;
    check_outputs(a.robot.file(), &[("output", output)])?;
    let n = robot.dof();
    let blocks = needed_blocks(what);
    let names = column_names(n, blocks, what);
    use_threads(a.threads)?;
    let model = BatchModel::new(&robot).map_err(|e| CliError::algorithm("sample", e))?;
    let mut rng = SplitMix64::new(a.seed);
    let mut left = a.n;
    write_table(&model, what, output, format, &names, blocks, a.n, |chunk| {
        while left > 0 {
            let Some(r) = chunk.push() else { break };
            draw(&robot, &mut rng, r);
            left -= 1;
        }
        Ok(())
    })
}
