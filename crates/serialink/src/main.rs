//! `serialink`: the command line of the serialink workspace.
//!
//! One subcommand per task (`info`, `fk`, `dynamics`, `ik`, `simulate`, `demo`), each in its
//! own module under `cmd/`. A command never uses another: what several share lives in `args`
//! (robots and vectors from the command line), `output` (text and JSON), `figures` (figures
//! and the CSV behind them), `plot` (drawing, SVG or PNG), `legend` (legends and where they go)
//! and `raster` (the bundled font, PNG and GIF encoding). Every user error (a bad robot file, an
//! unknown robot, a vector of the wrong length or with NaN, an unreachable target) ends with
//! one message on stderr and exit code 2; clap's usage errors exit with 2 as well.

mod args;
mod cli;
mod cmd;
mod error;
mod figures;
mod legend;
mod output;
mod plot;
mod raster;

use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::error::CliError;

fn main() -> ExitCode {
    // No user input reaches a panic (every check returns a `CliError`); should a bug panic
    // anyway, say so in one line instead of printing a backtrace hint.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("error: internal error in serialink ({info}); please report it with the command line used");
    }));
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info(a) => cmd::info::run(&a),
        Command::Fk(a) => cmd::fk::run(&a),
        Command::Dynamics(a) => cmd::dynamics::run(&a),
        Command::Ik(a) => cmd::ik::run(&a),
        Command::Simulate(a) => cmd::simulate::run(&a),
        Command::Demo(a) => cmd::demo::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::BrokenPipe) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
