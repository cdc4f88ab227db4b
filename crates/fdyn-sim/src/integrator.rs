//! Integrator choice and the first-order ODE interface the integrators share.

use crate::SimError;

/// The right-hand side of `ẏ = f(t, y)` as the integrators see it.
pub(crate) trait Rhs {
    /// Writes f(t, y) into `dy` (same length as `y`).
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError>;
}

/// Time integrator of a simulation.
///
/// The state is `y = (q, q̇, dissipated energy, actuator work)`; one step goes from t to t + Δt
/// with Δt = [`SimOptions::dt`](crate::SimOptions::dt).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Integrator {
    /// Explicit (forward) Euler: `y ← y + Δt·f(t, y)`. First order, not energy-stable: it gains
    /// energy on every oscillation and diverges for large steps.
    ExplicitEuler,
    /// Semi-implicit (symplectic) Euler, the seed's loop: `q̇ ← q̇ + Δt·q̈(q, q̇)`, then
    /// `q ← q + Δt·q̇` with the **new** q̇. First order, symplectic for conservative systems: the
    /// energy error stays bounded instead of drifting.
    SemiImplicitEuler,
    /// Classic fourth-order Runge–Kutta (the default; Hairer, Nørsett & Wanner, *Solving Ordinary
    /// Differential Equations I*, 1993, §II.1), four evaluations per step.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with error control (Dormand & Prince 1980; Hairer, Nørsett &
    /// Wanner 1993, §II.4–II.5, Table 5.2): as many internal steps per Δt as the tolerances ask.
    Dopri5(Dopri5Options),
}

impl Integrator {
    /// Short name (`"euler"`, `"semi_implicit_euler"`, `"rk4"`, `"dopri5"`).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::ExplicitEuler => "euler",
            Integrator::SemiImplicitEuler => "semi_implicit_euler",
            Integrator::Rk4 => "rk4",
            Integrator::Dopri5(_) => "dopri5",
        }
    }
}

impl std::str::FromStr for Integrator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "euler" | "explicit_euler" => Ok(Integrator::ExplicitEuler),
            "semi_implicit_euler" | "semi-implicit" | "symplectic_euler" => Ok(Integrator::SemiImplicitEuler),
            "rk4" => Ok(Integrator::Rk4),
            "dopri5" => Ok(Integrator::Dopri5(Dopri5Options::default())),
            _ => Err(format!("unknown integrator `{s}` (euler, semi_implicit_euler, rk4, dopri5)")),
        }
    }
}

/// Tolerances of the adaptive Dormand–Prince integrator. A step is accepted when
/// `sqrt(mean_i (e_i / (atol + rtol·max(|y_i|, |y_new_i|)))²) ≤ 1`, e the difference of the
/// embedded 5th- and 4th-order solutions (Hairer, Nørsett & Wanner 1993, eq. II.4.11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Absolute tolerance (units of the state: rad, rad/s, m, m/s, J). Default 1e-9.
    pub atol: f64,
    /// Relative tolerance (dimensionless). Default 1e-9.
    pub rtol: f64,
    /// Smallest internal step (s) before the run stops with
    /// [`SimError::StepSizeTooSmall`]. Default 1e-12.
    pub h_min: f64,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self { atol: 1e-9, rtol: 1e-9, h_min: 1e-12 }
    }
}
