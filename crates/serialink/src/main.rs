//! `serialink`: the command line of the serialink workspace: kinematics, dynamics, inverse
//! kinematics and simulation of serial robot arms given by DH tables.
//!
//! ```text
//! serialink info ROBOT
//! serialink fk ROBOT --q Q [--frame world|ee] [--frames] [--json]
//! serialink dynamics ROBOT --q Q --qd QD --qdd QDD [--tau TAU] [--json]
//! serialink ik ROBOT (--position X,Y,Z [--rpy R,P,Y] | --planar X,Y,PHI | --target-q Q) [...]
//! serialink simulate ROBOT --duration S --dt S [...] [--csv FILE] [--plot FILE.svg|FILE.png] [--json]
//! serialink demo [--out DIR] [--force] [--format png|svg|both]
//! serialink convert IN OUT [--tip LINK] [--root LINK] [--convention standard|modified] [--force]
//! serialink batch ROBOT --input FILE.csv|FILE.npy --compute tau,M,T,J,qdd,dtau,dqdd --output FILE.csv|FILE.npy [--threads K]
//! serialink sample ROBOT --n N [--seed S] --compute tau,M,T,J,qdd,dtau,dqdd --output FILE.csv|FILE.npy [--threads K]
//! ```
//!
//! Every command that takes ROBOT takes a `.urdf` file too, with `--tip LINK`, `--root LINK`
//! and `--convention standard|modified` (default modified) choosing the chain and the DH
//! convention of its exact extraction; these flags on any other robot are a usage error.
//!
//! # Arguments
//! ROBOT is a robot file when it contains a path separator or ends in `.toml`, `.json` or
//! `.urdf`, and a built-in name otherwise (`puma560`, `stanford`, `panda`, `planar<N>`,
//! `pendulum1`, `pendulum3`): a file named like a built-in in the working folder is read as
//! `./panda`. Vectors are comma-separated numbers; `pi`, `PI` and `π` may appear in products
//! and quotients (`pi/2`, `-3*π/4`).
//!
//! # Exit codes
//! * 0: success;
//! * 1: the computation ran but did not succeed: inverse kinematics did not converge, or the
//!   simulation diverged. The result (the best iterate, the last sample) is still printed on
//!   stdout, and the files asked for are written;
//! * 2: bad input (arguments, robot file, a result that overflows) or an I/O error: one
//!   message on stderr, nothing on stdout, no file written.
//!
//! Interrupted (Ctrl-C, SIGTERM or SIGHUP), a command removes the output files it has not
//! finished (their temporaries: a file it replaces is untouched), says so on stderr and exits
//! with 1.
//!
//! # Output files
//! Every file is written atomically (a temporary file in the same folder, renamed at the
//! end), never through a symbolic link, never over the robot file the command reads, and never
//! two outputs on one path (`crate::outfile`). `demo --out DIR` writes into a new or empty
//! folder, or with `--force` replaces only the files it names.
//!
//! # Code map
//! One module per subcommand under `cmd/` (`info`, `fk`, `dynamics`, `ik`, `simulate`,
//! `demo`, `convert`); none uses another. What several share: `args` (robots and vectors from the
//! command line), `output` (text and JSON, stdout and stderr), `outfile` (safe, atomic output
//! files), `figures/` (figures and the CSV behind them: charts, arm drawings, GIF and SVG
//! animations, legends, the bundled font and PNG/GIF encoding, one concern per file); `error`
//! the one error type and its exit codes.

mod args;
mod cli;
mod cmd;
mod error;
mod figures;
mod interrupt;
mod outfile;
mod output;
mod table;

use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::output::diag;

fn main() -> ExitCode {
    // No user input reaches a panic (every check returns a `CliError`); should a bug panic
    // anyway, say so in one line (never aborting on a closed stderr) instead of a backtrace hint.
    std::panic::set_hook(Box::new(|info| {
        diag(&format!("error: internal error in serialink ({info}); please report it with the command line used"));
    }));
    interrupt::install();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // help and version go to stdout with code 0, usage errors to stderr with code 2;
            // a closed stream is ignored
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let result = match cli.command {
        Command::Info(a) => cmd::info::run(&a),
        Command::Fk(a) => cmd::fk::run(&a),
        Command::Dynamics(a) => cmd::dynamics::run(&a),
        Command::Ik(a) => cmd::ik::run(&a),
        Command::Simulate(a) => cmd::simulate::run(&a),
        Command::Demo(a) => cmd::demo::run(&a),
        Command::Convert(a) => cmd::convert::run(&a),
        Command::Batch(a) => cmd::batch::run(&a),
        Command::Sample(a) => cmd::sample::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            diag(&format!("error: {e}"));
            ExitCode::from(e.exit_code())
        }
    }
}
