//! The buffers every iteration works in, sized once per robot.

use dh_model::Robot;
use kinematics::KinematicsWorkspace;
use linalg::{DenseBackend, Mat, NativeBackend, SplitMix64};

use crate::damped::DampedSolve;
use crate::limits::JointBox;

/// How one attempt (the start or a restart) ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AttemptEnd {
    Converged,
    IterationLimit,
    Stalled,
    NonFinite,
}

/// Buffers of the solvers for one robot with n joints. After construction nothing here
/// allocates, except `traj` when the trajectory is recorded.
#[derive(Debug)]
pub(crate) struct Work {
    pub n: usize,
    pub kin: KinematicsWorkspace,
    /// Cholesky of the damped systems (at most 6 × 6: the native loops).
    pub backend: NativeBackend,
    pub damped: DampedSolve,
    /// Controlled rows of the Jacobian at `q` (first m of 6 rows, n columns).
    pub j: Mat,
    /// `j` with the columns of joints held at a limit zeroed.
    pub j_held: Mat,
    /// Task error at `q` (first m entries).
    pub e: [f64; 6],
    /// Task error at the candidate `q_c`.
    pub e_c: [f64; 6],
    /// Right-hand side of the damped solve.
    pub r: [f64; 6],
    /// Current iterate.
    pub q: Vec<f64>,
    /// Candidate iterate / scratch.
    pub q_c: Vec<f64>,
    /// Best iterate over all attempts.
    pub q_best: Vec<f64>,
    /// Damped least-squares step.
    pub dq: Vec<f64>,
    /// Secondary joint velocity q̇₀ (or step).
    pub qd0: Vec<f64>,
    pub limits: JointBox,
    /// Project iterates onto the joint-limit box.
    pub limited: bool,
    pub rng: SplitMix64,
    /// Recorded rows (row-major).
    pub traj: Vec<f64>,
    pub record: bool,
}

impl Work {
    pub(crate) fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        Self {
            n,
            kin: KinematicsWorkspace::new(robot),
            backend: NativeBackend::with_capacity(6),
            damped: DampedSolve::new(),
            j: Mat::zeros(6, n),
            j_held: Mat::zeros(6, n),
            e: [0.0; 6],
            e_c: [0.0; 6],
            r: [0.0; 6],
            q: vec![0.0; n],
            q_c: vec![0.0; n],
            q_best: vec![0.0; n],
            dq: vec![0.0; n],
            qd0: vec![0.0; n],
            limits: JointBox::new(robot),
            limited: false,
            rng: SplitMix64::new(0),
            traj: Vec::new(),
            record: false,
        }
    }

    /// Appends `q` to the trajectory when recording.
    #[inline]
    pub(crate) fn record_q(&mut self) {
        if self.record {
            self.traj.extend_from_slice(&self.q);
        }
    }
}
