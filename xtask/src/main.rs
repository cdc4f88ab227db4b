//! `cargo xtask validate | bench`: see the `xtask` library and `cargo xtask help`.

use std::process::ExitCode;

use xtask::cli::{Command, USAGE, parse};
use xtask::{bench, validate};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let command = match parse(&args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let result = match command {
        Command::Help => {
            println!("{USAGE}");
            Ok(true)
        }
        Command::Validate(args) => validate::run_cli(&args),
        Command::Bench(bench_args) => bench::run_cli(&bench_args, &args),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
