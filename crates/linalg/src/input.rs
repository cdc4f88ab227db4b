//! The one error type for bad input to an algorithm: a joint-space vector of the wrong length
//! or with NaN/∞, or a workspace built for another robot size; and the checks that produce it.
//!
//! Every algorithm crate of the workspace reports these failures through its error enum's
//! `Input(InputError)` variant and nowhere else, so a caller matches them the same way
//! whichever algorithm failed.

use thiserror::Error;

/// Bad input to an algorithm, caught at its boundary before any computation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputError {
    /// A joint-space vector (q, q̇, q̈, τ …) has the wrong length.
    #[error("`{what}` has length {got}, expected {expected} (the robot's number of joints)")]
    DimensionMismatch {
        /// Which argument (`"q"`, `"qd"`, `"tau"` …).
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length received.
        got: usize,
    },
    /// An entry of an argument is NaN or infinite.
    #[error("`{what}[{index}]` is not finite ({value})")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// 0-based index of the entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The workspace (or solver) was built for a robot with another number of joints.
    #[error("workspace built for {workspace} joints, robot has {robot}")]
    WorkspaceMismatch {
        /// Joints the workspace was built for.
        workspace: usize,
        /// Joints of the robot passed in.
        robot: usize,
    },
}

/// Checks that `v` has length `n`.
///
/// # Errors
/// [`InputError::DimensionMismatch`] naming `what`.
#[inline]
pub fn check_len<T>(what: &'static str, v: &[T], n: usize) -> Result<(), InputError> {
    if v.len() == n { Ok(()) } else { Err(InputError::DimensionMismatch { what, expected: n, got: v.len() }) }
}

/// Checks that every entry of `v` is finite.
///
/// # Errors
/// [`InputError::NonFinite`] naming `what` and the first entry that is NaN or ∞.
#[inline]
pub fn check_finite(what: &'static str, v: &[f64]) -> Result<(), InputError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(InputError::NonFinite { what, index, value: v[index] }),
        None => Ok(()),
    }
}

/// Checks that `v` has length `n` and finite entries: [`check_len`], then [`check_finite`].
///
/// # Errors
/// As [`check_len`] and [`check_finite`].
#[inline]
pub fn check_vector(what: &'static str, v: &[f64], n: usize) -> Result<(), InputError> {
    check_len(what, v, n)?;
    check_finite(what, v)
}

/// Checks that a workspace built for `workspace` joints serves a robot with `robot` joints.
///
/// # Errors
/// [`InputError::WorkspaceMismatch`].
#[inline]
pub fn check_workspace(workspace: usize, robot: usize) -> Result<(), InputError> {
    if workspace == robot { Ok(()) } else { Err(InputError::WorkspaceMismatch { workspace, robot }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_argument() {
        assert_eq!(check_vector("q", &[0.0, 1.0], 2), Ok(()));
        let e = check_vector("q", &[0.0; 5], 6).unwrap_err();
        assert_eq!(e, InputError::DimensionMismatch { what: "q", expected: 6, got: 5 });
        assert_eq!(e.to_string(), "`q` has length 5, expected 6 (the robot's number of joints)");
        let e = check_vector("qd", &[0.0, f64::NAN, f64::INFINITY], 3).unwrap_err();
        assert!(matches!(e, InputError::NonFinite { what: "qd", index: 1, value } if value.is_nan()));
        assert_eq!(e.to_string(), "`qd[1]` is not finite (NaN)");
        assert_eq!(check_len("actuation", &[(); 2], 2), Ok(()));
        assert_eq!(check_finite("tau", &[]), Ok(()));
        assert_eq!(check_workspace(6, 6), Ok(()));
        let e = check_workspace(6, 7).unwrap_err();
        assert_eq!(e.to_string(), "workspace built for 6 joints, robot has 7");
    }
}
