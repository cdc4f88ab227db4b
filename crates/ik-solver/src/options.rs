//! Tunables of the solvers, every field with its unit, and the named presets.

use crate::IkError;

/// Parameters of the seed's damped least-squares iteration (Siciliano et al. 2009, §3.7,
/// eqs. 3.51–3.54 with the damped inverse of §3.5.4):
/// `q(t+1) = q(t) + q̇(t)·Δt`, `q̇ = J*·K·e + (I − J*·J)·q̇₀`, `J* = Jᵀ(J·Jᵀ + k²·I)⁻¹`,
/// `q̇₀ = K₀·(q_des − q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsParams {
    /// k: damping factor of J*, in the units of the entries of J (m/rad on position rows of a
    /// revolute arm, dimensionless on orientation rows); must be > 0. Seed: 0.3.
    pub damping: f64,
    /// Diagonal of the gain matrix K per Jacobian row (vx, vy, vz, ωx, ωy, ωz), 1/s; only the
    /// controlled rows are used. Seed: 1 (K = I).
    pub gain: [f64; 6],
    /// Δt: integration step, s; must be > 0. Seed: 0.05.
    pub dt: f64,
    /// K₀: gain of the secondary joint velocity `q̇₀ = K₀·(q_des − q)`, 1/s. Seed: 1.
    pub secondary_gain: f64,
}

impl DlsParams {
    /// The seed's values: k = 0.3, K = I, Δt = 0.05 s, K₀ = 1/s.
    #[must_use]
    pub const fn seed() -> Self {
        Self { damping: 0.3, gain: [1.0; 6], dt: 0.05, secondary_gain: 1.0 }
    }
}

impl Default for DlsParams {
    fn default() -> Self {
        Self::seed()
    }
}

/// Parameters of the Levenberg–Marquardt iteration with Sugihara's damping
/// (Sugihara 2011, "Solvability-unconcerned inverse kinematics by the Levenberg–Marquardt
/// method", IEEE T-RO 27(5)): `Δq = (JᵀJ + λ·I)⁻¹·Jᵀ·e = Jᵀ(J·Jᵀ + λ·I)⁻¹·e` with
/// `λ = μ·(w·E + w_n)`, `E = ½·eᵀe`, and μ ≥ 1 raised after every step that does not lower E.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmParams {
    /// w: weight of the squared error E in the damping λ, 1/(unit of E) so that w·E has the
    /// units of JᵀJ (m² per rad² on position rows); ≥ 0. Sugihara: 1; default 0.01 (fewer
    /// heavily damped steps far from the target: over 10,000 random puma560 and panda targets
    /// 0.003–0.1 perform alike, 1 needs more iterations, 0 fails often).
    pub error_weight: f64,
    /// w_n: bias of the damping, keeps λ > 0 at solutions and at singular configurations, in
    /// the units of JᵀJ; must be > 0. Sugihara: 1e-3; default 1e-10, because with 1e-3 the
    /// steps towards targets near the workspace boundary (a nearly stretched Puma elbow, whose
    /// smallest singular value is below 0.03) contract the error by only ~0.9 per iteration,
    /// and a target on the boundary (a singular solution) converges only while the squared
    /// singular value stays above w_n; rejected steps still raise the damping where needed.
    pub bias: f64,
    /// Factor (> 1) by which μ grows after a rejected step and shrinks (down to 1) after an
    /// accepted one.
    pub rejection_factor: f64,
    /// An attempt counts as stalled (and the solver restarts from a random configuration)
    /// after `stall_iterations` consecutive iterations that each lower E by less than the
    /// fraction `stall_ratio`; 0 disables the test.
    pub stall_iterations: usize,
    /// Least relative decrease of E per iteration that counts as progress (dimensionless).
    pub stall_ratio: f64,
    /// Gain g of the secondary goal per iteration: the step adds `(I − J*J)·g·(q_des − q)`,
    /// dimensionless (a fraction of the distance to `q_des`). The solver quarters g after a
    /// rejected step and halves it after a step slower than Gauss–Newton (E lowered by less
    /// than half), so the null-space motion shapes the path early and never blocks convergence.
    pub secondary_gain: f64,
}

impl Default for LmParams {
    fn default() -> Self {
        Self {
            error_weight: 0.01,
            bias: 1e-10,
            rejection_factor: 10.0,
            stall_iterations: 3,
            stall_ratio: 0.05,
            secondary_gain: 0.1,
        }
    }
}

/// The iteration rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// The seed's fixed-step damped least-squares integration ([`dls`](crate::DlsParams)).
    Dls(DlsParams),
    /// Levenberg–Marquardt with adaptive damping and step acceptance (the fast solver).
    LevenbergMarquardt(LmParams),
}

/// When a solve counts as converged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// `‖e‖ < value` over all controlled rows (m and rad mixed), the seed's rule.
    ErrorNorm(f64),
    /// Position error norm < `position` (m) and orientation error norm < `orientation` (rad).
    Separate {
        /// Position tolerance, m.
        position: f64,
        /// Orientation tolerance, rad.
        orientation: f64,
    },
}

impl Tolerance {
    pub(crate) fn met(&self, e: &crate::TaskError) -> bool {
        match *self {
            Self::ErrorNorm(t) => e.norm < t,
            Self::Separate { position, orientation } => e.position < position && e.orientation < orientation,
        }
    }
}

/// Options of an inverse-kinematics solve.
///
/// The default is the fast solver: Levenberg–Marquardt, tolerance 1e-6 m and 1e-6 rad, joint
/// limits respected, random restarts. [`IkOptions::seed`] reproduces the seed exactly and
/// [`IkOptions::precise`] asks for 1e-9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Iteration rule and its parameters.
    pub method: Method,
    /// Convergence test.
    pub tolerance: Tolerance,
    /// Most iterations of one attempt (the start and every restart); each iteration is one
    /// damped solve and one forward-kinematics evaluation. The seed's Nit.
    pub max_iterations: usize,
    /// Random restarts (configurations drawn uniformly inside the joint limits; [−π, π] for a
    /// revolute and [0, 1] m for a prismatic joint without limits) after an attempt that fails.
    /// A solve therefore runs at most `max_iterations · (1 + max_restarts)` iterations.
    pub max_restarts: usize,
    /// Keep every iterate inside the joint limits `qlim` (projection onto the box after each
    /// step; a start outside the limits is first projected too). Off in the seed.
    pub respect_limits: bool,
    /// Pursue the secondary goal `q_des` in the null space of the task (the seed's flag Mq);
    /// only used by [`IkSolver::solve_with_secondary`](crate::IkSolver::solve_with_secondary).
    pub secondary_goal: bool,
    /// Record every iterate (one row per iteration, the start first) as the seed's `q_new`.
    /// Recording allocates (the trajectory grows); nothing else in the iterations does.
    pub record_trajectory: bool,
    /// Seed of the random restarts (the solver's generator is reseeded at every solve, so
    /// equal inputs give equal results).
    pub random_seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            method: Method::LevenbergMarquardt(LmParams::default()),
            tolerance: Tolerance::Separate { position: 1e-6, orientation: 1e-6 },
            max_iterations: 60,
            max_restarts: 50,
            respect_limits: true,
            secondary_goal: false,
            record_trajectory: false,
            random_seed: 0x5EED,
        }
    }
}

impl IkOptions {
    /// The seed's algorithm and values: damped least squares with k = 0.3, K = I, Δt = 0.05 s,
    /// stop when ‖e‖ < 0.5 or after Nit = 1000 iterations, secondary goal on (Mq = 1; switch it
    /// off with [`with_secondary_goal`](Self::with_secondary_goal)), no joint limits, no
    /// restarts, trajectory recorded.
    #[must_use]
    pub fn seed() -> Self {
        Self {
            method: Method::Dls(DlsParams::seed()),
            tolerance: Tolerance::ErrorNorm(0.5),
            max_iterations: 1000,
            max_restarts: 0,
            respect_limits: false,
            secondary_goal: true,
            record_trajectory: true,
            random_seed: 0x5EED,
        }
    }

    /// The fast solver with tolerance 1e-9 m on position and 1e-9 rad on orientation.
    #[must_use]
    pub fn precise() -> Self {
        Self { tolerance: Tolerance::Separate { position: 1e-9, orientation: 1e-9 }, ..Self::default() }
    }

    /// These options with the secondary goal (Mq) on or off.
    #[must_use]
    pub fn with_secondary_goal(mut self, on: bool) -> Self {
        self.secondary_goal = on;
        self
    }

    /// These options with another convergence test.
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: Tolerance) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// These options with another iteration limit per attempt.
    #[must_use]
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }

    /// These options with another number of random restarts.
    #[must_use]
    pub fn with_max_restarts(mut self, n: usize) -> Self {
        self.max_restarts = n;
        self
    }

    /// These options with trajectory recording on or off.
    #[must_use]
    pub fn with_trajectory(mut self, on: bool) -> Self {
        self.record_trajectory = on;
        self
    }

    /// These options with joint limits respected or not.
    #[must_use]
    pub fn with_limits(mut self, on: bool) -> Self {
        self.respect_limits = on;
        self
    }

    /// Checks every numeric field.
    ///
    /// # Errors
    /// [`IkError::InvalidOption`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), IkError> {
        let bad = |field, value, reason| Err(IkError::InvalidOption { field, value, reason });
        let positive =
            |field, v: f64| if v.is_finite() && v > 0.0 { Ok(()) } else { bad(field, v, "must be finite and > 0") };
        let nonneg =
            |field, v: f64| if v.is_finite() && v >= 0.0 { Ok(()) } else { bad(field, v, "must be finite and ≥ 0") };
        match self.tolerance {
            Tolerance::ErrorNorm(t) => positive("tolerance", t)?,
            Tolerance::Separate { position, orientation } => {
                positive("tolerance.position", position)?;
                positive("tolerance.orientation", orientation)?;
            }
        }
        match self.method {
            Method::Dls(p) => {
                positive("damping", p.damping)?;
                positive("dt", p.dt)?;
                for g in p.gain {
                    if !g.is_finite() {
                        return bad("gain", g, "must be finite");
                    }
                }
                if !p.secondary_gain.is_finite() {
                    return bad("secondary_gain", p.secondary_gain, "must be finite");
                }
            }
            Method::LevenbergMarquardt(p) => {
                nonneg("error_weight", p.error_weight)?;
                positive("bias", p.bias)?;
                if !(p.rejection_factor.is_finite() && p.rejection_factor > 1.0) {
                    return bad("rejection_factor", p.rejection_factor, "must be finite and > 1");
                }
                nonneg("stall_ratio", p.stall_ratio)?;
                if !p.secondary_gain.is_finite() {
                    return bad("secondary_gain", p.secondary_gain, "must be finite");
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_validate() {
        IkOptions::default().validate().unwrap();
        IkOptions::seed().validate().unwrap();
        IkOptions::precise().validate().unwrap();
        let Method::Dls(p) = IkOptions::seed().method else { panic!("seed is DLS") };
        assert_eq!((p.damping, p.gain, p.dt), (0.3, [1.0; 6], 0.05));
        assert_eq!(IkOptions::seed().tolerance, Tolerance::ErrorNorm(0.5));
    }

    #[test]
    fn invalid_options_are_named() {
        let o = IkOptions::seed().with_tolerance(Tolerance::ErrorNorm(f64::NAN));
        assert!(matches!(o.validate(), Err(IkError::InvalidOption { field: "tolerance", .. })));
        let o = IkOptions { method: Method::Dls(DlsParams { dt: 0.0, ..DlsParams::seed() }), ..IkOptions::seed() };
        assert!(matches!(o.validate(), Err(IkError::InvalidOption { field: "dt", .. })));
        let o = IkOptions {
            method: Method::LevenbergMarquardt(LmParams { bias: 0.0, ..LmParams::default() }),
            ..IkOptions::default()
        };
        assert!(matches!(o.validate(), Err(IkError::InvalidOption { field: "bias", .. })));
    }
}
