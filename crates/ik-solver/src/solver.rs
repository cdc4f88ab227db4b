//! The solver: options, workspace, and the driver that runs the attempts (the start, then
//! random restarts inside the joint limits) and keeps the best iterate.

use dh_model::Robot;
use linalg::SplitMix64;

use crate::task::CompiledTask;
use crate::workspace::{AttemptEnd, Work};
use crate::{IkError, IkOptions, IkOutcome, IkResult, IkStatus, Method, Target, TaskError, Trajectory, dls, lm};

/// A reusable inverse-kinematics solver for one robot: the options and every buffer the
/// iterations need, built once. Solves allocate nothing but their result
/// ([`solve_in_place`](Self::solve_in_place) not even that), plus the trajectory when it is
/// recorded.
#[derive(Debug)]
pub struct IkSolver {
    options: IkOptions,
    work: Work,
}

impl IkSolver {
    /// A solver for `robot` with `options`.
    ///
    /// # Errors
    /// [`IkError::InvalidOption`] if an option is out of range.
    pub fn new(robot: &Robot, options: IkOptions) -> Result<Self, IkError> {
        options.validate()?;
        Ok(Self { options, work: Work::new(robot) })
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> &IkOptions {
        &self.options
    }

    /// Replaces the options.
    ///
    /// # Errors
    /// [`IkError::InvalidOption`] if an option is out of range (the old ones are kept).
    pub fn set_options(&mut self, options: IkOptions) -> Result<(), IkError> {
        options.validate()?;
        self.options = options;
        Ok(())
    }

    /// Solves for `target` from the start configuration `q0` (length n, rad or m), without a
    /// secondary goal.
    ///
    /// # Errors
    /// [`IkError::Input`] if `q0` has the wrong length or a NaN/∞ or if the solver was built
    /// for another robot size; [`IkError::NonFiniteTarget`], [`IkError::InvalidRotation`],
    /// [`IkError::EmptyMask`] for a bad target.
    /// An unreachable target is not an error: see [`IkResult::status`].
    pub fn solve(&mut self, robot: &Robot, target: &Target, q0: &[f64]) -> Result<IkResult, IkError> {
        self.solve_full(robot, target, q0, None)
    }

    /// Solves for `target` from `q0` and, when [`IkOptions::secondary_goal`] is on (the seed's
    /// Mq), pursues the configuration `q_des` (length n) in the null space of the task.
    ///
    /// # Errors
    /// As [`solve`](Self::solve), and [`IkError::Input`] for a bad `q_des`.
    pub fn solve_with_secondary(
        &mut self,
        robot: &Robot,
        target: &Target,
        q0: &[f64],
        q_des: &[f64],
    ) -> Result<IkResult, IkError> {
        self.solve_full(robot, target, q0, Some(q_des))
    }

    fn solve_full(
        &mut self,
        robot: &Robot,
        target: &Target,
        q0: &[f64],
        q_des: Option<&[f64]>,
    ) -> Result<IkResult, IkError> {
        self.check(robot, q0)?;
        let mut q = q0.to_vec();
        let outcome = self.solve_in_place(robot, target, &mut q, q_des)?;
        let trajectory = self
            .options
            .record_trajectory
            .then(|| Trajectory::from_rows(self.work.n, std::mem::take(&mut self.work.traj)));
        Ok(IkResult {
            q,
            status: outcome.status,
            error: outcome.error,
            iterations: outcome.iterations,
            restarts: outcome.restarts,
            trajectory,
        })
    }

    fn check(&self, robot: &Robot, q: &[f64]) -> Result<(), IkError> {
        linalg::check_workspace(self.work.n, robot.dof())?;
        robot.check_vector("q0", q)?;
        Ok(())
    }

    /// Solves in place: `q` holds the start configuration on entry and the solution (or the
    /// best iterate) on return. `q_des` is the secondary goal, pursued only when
    /// [`IkOptions::secondary_goal`] is on. Allocates nothing (unless the trajectory is
    /// recorded: it is then available from [`trajectory`](Self::trajectory)).
    ///
    /// # Errors
    /// As [`solve_with_secondary`](Self::solve_with_secondary).
    pub fn solve_in_place(
        &mut self,
        robot: &Robot,
        target: &Target,
        q: &mut [f64],
        q_des: Option<&[f64]>,
    ) -> Result<IkOutcome, IkError> {
        self.check(robot, q)?;
        if let Some(qd) = q_des {
            robot.check_vector("q_des", qd)?;
        }
        target.validate()?;
        let q_des = q_des.filter(|_| self.options.secondary_goal);
        let task = CompiledTask::new(target);
        let o = self.options;
        let w = &mut self.work;
        w.rng = SplitMix64::new(restart_seed(o.random_seed, &task, q));
        w.record = o.record_trajectory;
        w.traj.clear();
        w.limited = o.respect_limits;
        w.q.copy_from_slice(q);
        let mut best: Option<TaskError> = None;
        let mut total = 0usize;
        let mut last = AttemptEnd::IterationLimit;
        let mut restarts = 0;
        for attempt in 0..=o.max_restarts {
            if attempt > 0 {
                w.limits.draw(&mut w.rng, &mut w.q);
                restarts = attempt;
            } else if w.limited {
                w.limits.project(&mut w.q);
            }
            w.record_q();
            let (end, err, iterations) = match &o.method {
                Method::Dls(p) => dls::attempt(robot, w, &task, p, &o.tolerance, o.max_iterations, q_des),
                Method::LevenbergMarquardt(p) => lm::attempt(robot, w, &task, p, &o.tolerance, o.max_iterations, q_des),
            };
            total += iterations;
            last = end;
            if end == AttemptEnd::Converged {
                q.copy_from_slice(&w.q);
                return Ok(IkOutcome {
                    status: IkStatus::Converged { iterations: total },
                    error: err,
                    iterations: total,
                    restarts,
                });
            }
            if err.norm.is_finite() && best.is_none_or(|b| err.norm < b.norm) {
                best = Some(err);
                w.q_best.copy_from_slice(&w.q);
            }
        }
        let error = match best {
            Some(b) => {
                q.copy_from_slice(&w.q_best);
                b
            }
            // no finite iterate at all: keep the (projected) start
            None => TaskError { norm: f64::NAN, position: f64::NAN, orientation: f64::NAN },
        };
        let status = match last {
            AttemptEnd::NonFinite => IkStatus::NonFinite { iterations: total },
            AttemptEnd::Stalled => IkStatus::Stalled { error: error.norm },
            _ => IkStatus::IterationLimit { error: error.norm },
        };
        Ok(IkOutcome { status, error, iterations: total, restarts })
    }

    /// The trajectory recorded by the last [`solve_in_place`](Self::solve_in_place), row-major
    /// (rows of length n); empty when recording is off.
    #[must_use]
    pub fn trajectory(&self) -> &[f64] {
        &self.work.traj
    }
}

/// The seed of a solve's restarts: `random_seed` mixed with the start and the target, so that
/// restarts differ from problem to problem but equal inputs give equal results.
fn restart_seed(seed: u64, task: &CompiledTask, q: &[f64]) -> u64 {
    let p = task.p_des;
    let r = task.r_des.x_axis + task.r_des.y_axis * 2.0;
    let mut h = SplitMix64::new(seed);
    let mut acc = h.next_u64();
    for x in q.iter().chain(&[p.x, p.y, p.z, r.x, r.y, r.z, task.phi_des]) {
        acc = SplitMix64::new(acc ^ x.to_bits()).next_u64();
    }
    h = SplitMix64::new(acc);
    h.next_u64()
}

/// Solves once with a fresh solver: a convenience outside loops (allocates the workspace).
///
/// # Errors
/// As [`IkSolver::new`] and [`IkSolver::solve`].
pub fn solve_ik(robot: &Robot, target: &Target, q0: &[f64], options: IkOptions) -> Result<IkResult, IkError> {
    IkSolver::new(robot, options)?.solve(robot, target, q0)
}

#[cfg(test)]
mod tests {
    use dh_model::Robot;
    use linalg::{DAffine3, DVec3, InputError};

    use super::*;
    use crate::{DlsParams, Tolerance};

    #[test]
    fn bad_input_is_an_error() {
        let puma = Robot::builtin("puma560").unwrap();
        let mut s = IkSolver::new(&puma, IkOptions::default()).unwrap();
        let t = Target::pose(DAffine3::from_translation(DVec3::new(0.3, 0.1, 0.4)));
        assert!(matches!(
            s.solve(&puma, &t, &[0.0; 5]),
            Err(IkError::Input(InputError::DimensionMismatch { what: "q0", expected: 6, got: 5 }))
        ));
        assert!(matches!(
            s.solve(&puma, &t, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]),
            Err(IkError::Input(InputError::NonFinite { what: "q0", index: 1, .. }))
        ));
        assert!(matches!(
            s.solve_with_secondary(&puma, &t, &[0.0; 6], &[0.0; 7]),
            Err(IkError::Input(InputError::DimensionMismatch { what: "q_des", .. }))
        ));
        let nan = Target::pose(DAffine3::from_translation(DVec3::new(f64::NAN, 0.0, 0.0)));
        assert!(matches!(s.solve(&puma, &nan, &[0.0; 6]), Err(IkError::NonFiniteTarget { .. })));
        assert!(matches!(
            s.solve(&puma, &Target::planar(0.0, f64::INFINITY, 0.0), &[0.0; 6]),
            Err(IkError::NonFiniteTarget { component: "y", .. })
        ));
        let panda = Robot::builtin("panda").unwrap();
        assert!(matches!(
            s.solve(&panda, &t, &[0.0; 7]),
            Err(IkError::Input(InputError::WorkspaceMismatch { workspace: 6, robot: 7 }))
        ));
        let bad = IkOptions::default().with_tolerance(Tolerance::Separate { position: -1.0, orientation: 1e-6 });
        assert!(IkSolver::new(&puma, bad).is_err());
        assert!(s.set_options(bad).is_err());
        assert_eq!(s.options(), &IkOptions::default());
    }

    #[test]
    fn runaway_iterates_end_with_a_status() {
        // absurd gains overflow q to ∞: the solve stops with NonFinite and the best finite iterate
        let planar3 = Robot::builtin("planar3").unwrap();
        let options = IkOptions {
            method: Method::Dls(DlsParams { gain: [1e300; 6], dt: 1e10, ..DlsParams::seed() }),
            ..IkOptions::seed()
        };
        let mut s = IkSolver::new(&planar3, options).unwrap();
        let r = s.solve(&planar3, &Target::planar(1.0, 1.0, 0.0), &[0.1, 0.2, 0.3]).unwrap();
        assert!(matches!(r.status, IkStatus::NonFinite { .. }), "{:?}", r.status);
        assert!(r.q.iter().all(|x| x.is_finite()));
        assert!(r.error.norm.is_finite());
    }

    #[test]
    fn iterations_are_bounded_and_results_reproducible() {
        let puma = Robot::builtin("puma560").unwrap();
        let options = IkOptions::default().with_max_iterations(7).with_max_restarts(4).with_trajectory(true);
        let mut s = IkSolver::new(&puma, options).unwrap();
        let far = Target::position(DVec3::new(0.0, 0.0, 5.0));
        let a = s.solve(&puma, &far, &[0.1; 6]).unwrap();
        assert!(!a.converged());
        assert!(a.iterations <= 7 * 5, "{}", a.iterations);
        let b = s.solve(&puma, &far, &[0.1; 6]).unwrap();
        assert_eq!(a, b);
        // the trajectory starts at the start and holds only in-limit rows
        let traj = a.trajectory.unwrap();
        assert_eq!(traj.row(0).unwrap(), &[0.1; 6]);
        assert!(traj.rows().all(|q| puma.within_limits(q)));
        assert_eq!(traj.to_rows().len(), traj.len());
    }

    #[test]
    fn in_place_solve_agrees_with_solve() {
        let panda = Robot::builtin("panda").unwrap();
        let goal = kinematics::end_effector_pose(&panda, &[0.2, 0.3, -0.1, -1.9, 0.2, 1.7, 0.4]).unwrap();
        let mut s = IkSolver::new(&panda, IkOptions::default()).unwrap();
        let start = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];
        let r = s.solve(&panda, &Target::pose(goal), &start).unwrap();
        let mut q = start;
        let o = s.solve_in_place(&panda, &Target::pose(goal), &mut q, None).unwrap();
        assert!(o.converged() && r.converged());
        assert_eq!(q.as_slice(), r.q.as_slice());
        assert_eq!((o.iterations, o.restarts, o.error), (r.iterations, r.restarts, r.error));
        assert!(r.trajectory.is_none() && s.trajectory().is_empty());
        let via_fn = solve_ik(&panda, &Target::pose(goal), &start, IkOptions::default()).unwrap();
        assert_eq!(via_fn, r);
    }

    #[test]
    fn limits_hold_from_a_start_outside_them() {
        let panda = Robot::builtin("panda").unwrap();
        let goal = kinematics::end_effector_pose(&panda, &[0.2, 0.3, -0.1, -1.9, 0.2, 1.7, 0.4]).unwrap();
        let mut s = IkSolver::new(&panda, IkOptions::default().with_trajectory(true)).unwrap();
        // q4 = 0 lies above panda's upper limit −0.0698
        let r = s.solve(&panda, &Target::pose(goal), &[0.0; 7]).unwrap();
        assert!(r.converged(), "{:?}", r.status);
        assert!(panda.within_limits(&r.q));
        assert!(r.trajectory.unwrap().rows().all(|q| panda.within_limits(q)));
    }
}
