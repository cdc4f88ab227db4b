//! `serialink demo [--out DIR] [--format png|svg|both] [--quick]`: every experiment of the seed
//! report, reproduced with figures (PNG and/or SVG; animations as GIF and/or self-playing SVG),
//! the CSV behind each figure, and `report.md` that embeds them with captions and numbers.
//!
//! * Question 2, the 20-link planar arm (`planar20`, 1 m links) drawing letters: target
//!   (x, y, φ) = (0, 10, −π/4) from q₀ = 0 with the seed's DLS preset; q_des picks the letter
//!   (R, C, S), and with the secondary goal off the arm draws a half-heart (images A–D).
//! * Question 2, the 3-link comparison (`planar3`): target (2, 2, π/2), q_des = (0, π/2, 0),
//!   q₀ = 0, secondary goal off (image E) and on (image F).
//! * Question 4, the 1-link and 3-link pendulums (`pendulum1`, `pendulum3`) falling from
//!   q₀ = 0 under gravity with zero torque until they rest hanging down at q₁ = −π/2; their
//!   linearisation (`rnea_dynamics::linearize`) at rest and upright, with the eigenvalues of A.

//!
//! One file per experiment: [`letters`] (Question 2, inverse kinematics), [`pendulums`]
//! (Question 4, simulation) and [`linearisation`] (Question 4, the eigenvalues at rest and
//! upright); [`report`] the report they write into and its files; this file holds the command.

mod letters;
mod linearisation;
mod pendulums;
mod report;

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use crate::cli::{DemoArgs, FigureFormats};
use crate::error::CliError;
use crate::outfile::{prepare_fresh_dir, write_atomic};
use crate::output::diag;
use pendulums::Length;
use report::Demo;
/// Runs the command: every experiment, everything written into `--out`.
pub fn run(args: &DemoArgs) -> Result<(), CliError> {
    let length = if args.quick { Length::Quick } else { Length::Full };
    prepare_fresh_dir(&args.out, args.force || holds_earlier_demo(&args.out))?;
    run_all(&args.out, length, args.format)
}

/// The first line of every `report.md` the demo writes.
const REPORT_HEADING: &str = "# serialink demo: the seed report's experiments";

/// Whether `dir` holds an earlier demo's output: a regular file `report.md` (not a link) that
/// starts with the demo's heading. Such a folder is rewritten without `--force`.
fn holds_earlier_demo(dir: &Path) -> bool {
    let report = dir.join("report.md");
    std::fs::symlink_metadata(&report).is_ok_and(|m| m.is_file())
        && std::fs::read(&report).is_ok_and(|b| b.starts_with(REPORT_HEADING.as_bytes()))
}

/// Runs every experiment and writes everything into `out`, figures in `formats`.
fn run_all(out: &Path, length: Length, formats: FigureFormats) -> Result<(), CliError> {
    let started = Instant::now();
    let mut demo = Demo { out: out.to_path_buf(), md: String::new(), files: Vec::new(), formats };
    let files = match formats {
        FigureFormats::Png => "a PNG (1600 px wide; animations are GIFs)",
        FigureFormats::Svg => "an SVG (animations are self-playing SVGs: open them in a browser)",
        FigureFormats::Both => {
            "a PNG (1600 px wide) and an SVG (animations: a GIF and a self-playing SVG that opens in a browser)"
        }
    };
    let _ = writeln!(
        demo.md,
        "{REPORT_HEADING}\n\n\
         Written by `serialink demo` (`cargo run --release -p serialink -- demo`). Every figure is {files} \
         next to this file, and every figure has the CSV it was drawn from. Units: m, rad, s, J.\n"
    );
    letters::letters(&mut demo)?;
    diag(&format!("demo: inverse-kinematics experiments done ({:.1} s)", started.elapsed().as_secs_f64()));
    pendulums::pendulums(&mut demo, length)?;
    diag(&format!("demo: pendulum simulations done ({:.1} s)", started.elapsed().as_secs_f64()));
    linearisation::linearisation(&mut demo)?;
    let _ = writeln!(
        demo.md,
        "\n---\nFiles: {}.\n\nRun time of the demo: {:.1} s.",
        demo.files.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", "),
        started.elapsed().as_secs_f64()
    );
    let md = std::mem::take(&mut demo.md);
    write_atomic(&out.join("report.md"), md.as_bytes())?;
    diag(&format!(
        "demo: wrote {} files and report.md to {} in {:.1} s",
        demo.files.len(),
        out.display(),
        started.elapsed().as_secs_f64()
    ));
    Ok(())
}
