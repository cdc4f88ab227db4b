//! `serialink sample`: a dataset of N random states and the quantities `--compute` asks for,
//! streamed chunk by chunk (memory independent of N).
//!
//! Every row draws, from one SplitMix64 stream seeded with `--seed`, q uniform inside the
//! joint limits (revolute joints without limits in [−π, π], prismatic ones in [0, 1] m), then
//! q̇ uniform in [−1, 1] rad/s (m/s), q̈ in [−1, 1] rad/s² (m/s²) and τ_in in [−1, 1] N·m (N)
//! per joint; all four are drawn for every row, so a seed gives the same states whatever is
//! computed. The table holds q and the blocks the computation reads.

use std::path::Path;

use batch::{BatchModel, for_each_chunk};
use dh_model::{JointType, Robot};
use linalg::SplitMix64;

use crate::args::{load_robot, require_dense_size, robot_file};
use crate::cli::SampleArgs;
use crate::error::CliError;
use crate::outfile::{AtomicFile, check_outputs};
use crate::table::{CHUNK_ROWS, Sink, column_names, format_of, needed_blocks, parse_compute, progress, write_chunk};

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
    let robot = load_robot(&a.robot)?;
    let what = parse_compute(&a.compute)?;
    if what.mass {
        require_dense_size("sample --compute M", &robot)?;
    }
    let output = Path::new(&a.output);
    let format = format_of("output", output)?;
    check_outputs(robot_file(&a.robot), &[("output", output)])?;
    let n = robot.dof();
    let blocks = needed_blocks(what);
    let names = column_names(n, blocks, what);
    let model = BatchModel::new(&robot).map_err(|e| CliError::algorithm("sample", e))?;
    let mut file = AtomicFile::create(output)?;
    let shown = output.display().to_string();
    let io_err = |e: std::io::Error| CliError::Write { path: shown.clone(), message: e.to_string() };
    let bar = progress(a.n);
    {
        let mut sink = Sink::new(format, file.writer(), &names, a.n).map_err(io_err)?;
        let mut rng = SplitMix64::new(a.seed);
        let mut left = a.n;
        let mut row_buf = Vec::with_capacity(names.len());
        for_each_chunk::<CliError, _, _>(
            &model,
            what,
            CHUNK_ROWS,
            |chunk| {
                while left > 0 {
                    let Some(r) = chunk.push() else { break };
                    draw(&robot, &mut rng, r);
                    left -= 1;
                }
                Ok(())
            },
            |res| {
                write_chunk(&mut sink, res, n, blocks, &names, &mut row_buf, &io_err)?;
                bar.inc(res.rows() as u64);
                Ok(())
            },
        )?;
        sink.finish().map_err(io_err)?;
    }
    bar.finish_and_clear();
    file.commit()
}
