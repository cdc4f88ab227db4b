//! `serialink demo [--out DIR]`: see [`crate::demo`].

use crate::cli::DemoArgs;
use crate::error::CliError;

/// Runs the command.
pub fn run(args: &DemoArgs) -> Result<(), CliError> {
    let length = if args.quick { crate::demo::Length::Quick } else { crate::demo::Length::Full };
    crate::demo::run(&args.out, length)
}
