//! `cargo xtask bench`.

use crate::XtaskError;
use crate::cli::BenchArgs;

/// `cargo xtask bench`.
///
/// # Errors
/// Not yet.
pub fn run_cli(_args: &BenchArgs) -> Result<bool, XtaskError> {
    Ok(false)
}
