//! The batch model: the robot and what every batch kernel derives from it once.

use dh_model::Robot;

use crate::BatchError;
use crate::lanes::Lanes;
use crate::workspaces::Workspaces;

/// The model of the batch kernels, built once from a robot and shared by every call and
/// thread: the robot itself and the lane setting, immutable, and the kernels' workspaces,
/// which the calls' rayon tasks take at their start and give back at their end (one per task
/// running at a time, never one per configuration; built on first use and kept, so that calls
/// after the first build none). A clone starts with none kept.
#[derive(Debug)]
pub struct BatchModel {
    robot: Robot,
    lanes: Lanes,
    workspaces: Workspaces,
}

impl Clone for BatchModel {
    fn clone(&self) -> Self {
        Self { robot: self.robot.clone(), lanes: self.lanes, workspaces: Workspaces::default() }
    }
}

impl BatchModel {
    /// The batch model of `robot` (a copy of it is kept).
    ///
    /// # Errors
    /// None today for a valid [`Robot`] (every `Robot` is valid by construction); the
    /// `Result` leaves room for models a future kernel cannot take.
    pub fn new(robot: &Robot) -> Result<Self, BatchError> {
        Ok(Self { robot: robot.clone(), lanes: Lanes::Auto, workspaces: Workspaces::default() })
    }

    /// The batch model of a built-in robot (`puma560`, `panda`, `planar7` …).
    ///
    /// # Errors
    /// [`BatchError::Model`] for an unknown name.
    pub fn builtin(name: &str) -> Result<Self, BatchError> {
        Self::new(&Robot::builtin(name)?)
    }

    /// The same model with the kernels run at `lanes` ([`Lanes::Auto`] by default; the
    /// others are for tests and comparisons).
    #[must_use]
    pub fn with_lanes(mut self, lanes: Lanes) -> Self {
        self.lanes = lanes;
        self
    }

    /// The lane setting.
    #[must_use]
    pub fn lanes(&self) -> Lanes {
        self.lanes
    }

    /// The robot.
    #[must_use]
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The workspaces the kernels keep between calls.
    pub(crate) fn workspaces(&self) -> &Workspaces {
        &self.workspaces
    }

    /// Number of joints n: the width of a row of q, q̇, q̈, τ.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// Rows of a joint-space buffer (`what`: its name in errors): `buf.len() / n`.
    ///
    /// # Errors
    /// [`BatchError::Length`] if `buf.len()` is not a multiple of n.
    pub fn rows(&self, what: &'static str, buf: &[f64]) -> Result<usize, BatchError> {
        let n = self.dof();
        if buf.len().is_multiple_of(n) {
            Ok(buf.len() / n)
        } else {
            Err(BatchError::Length { what, got: buf.len(), width: n, rows: None })
        }
    }
}

/// Checks that `buf` holds `rows` rows of `width` values.
pub(crate) fn check_len<T>(what: &'static str, buf: &[T], rows: usize, width: usize) -> Result<(), BatchError> {
    if rows.checked_mul(width) == Some(buf.len()) {
        Ok(())
    } else {
        Err(BatchError::Length { what, got: buf.len(), width, rows: Some(rows) })
    }
}
