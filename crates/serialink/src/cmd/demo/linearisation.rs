//! Question 4: the pendulums linearised at rest and upright, the eigenvalues of A.

use std::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;

use dh_model::Robot;
use linalg::MatRef;
use rnea_dynamics::{DerivativesWorkspace, DynamicsWorkspace, Motors, RneaOptions, gravity_torques, linearize};

use super::report::{Demo, fmt_q};
use crate::error::CliError;

/// The eigenvalues of a dense square matrix (faer's real Schur decomposition) as (re, im),
/// sorted by real part, largest first, then by imaginary part.
///
/// # Errors
/// [`CliError::Algorithm`] if the iteration does not converge or a value is not finite.
pub fn eigenvalues(a: MatRef<'_>) -> Result<Vec<(f64, f64)>, CliError> {
    let values = a.eigenvalues().map_err(|e| CliError::algorithm("eigenvalues", format!("{e:?}")))?;
    // + 0.0 turns −0 into 0, so that ±0 sort as one value
    let mut v: Vec<(f64, f64)> = values.iter().map(|z| (z.re + 0.0, z.im + 0.0)).collect();
    if v.iter().any(|(re, im)| !re.is_finite() || !im.is_finite()) {
        return Err(CliError::algorithm("eigenvalues", "not a finite number"));
    }
    v.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.total_cmp(&y.1)));
    Ok(v)
}

/// An eigenvalue in the report: `-0.00038 ± 0.869i` style, one sign per conjugate pair.
fn fmt_eigenvalue((re, im): (f64, f64)) -> String {
    let re = if re.abs() < 5e-13 { 0.0 } else { re };
    if im.abs() < 5e-13 { format!("{re:.4}") } else { format!("{re:.2e} ± {:.4}i", im.abs()) }
}

/// The eigenvalues of A, conjugate pairs shown once (the member with im > 0).
fn eigen_text(values: &[(f64, f64)]) -> String {
    values.iter().filter(|(_, im)| *im > -5e-13).map(|&z| fmt_eigenvalue(z)).collect::<Vec<_>>().join(", ")
}

/// Linearises `robot` at q with q̇ = 0 and the holding torque τ = g(q) (an equilibrium; the
/// Coulomb friction's kink at q̇ = 0 taken one-sided, viscous friction only): the eigenvalues
/// of the state-space A (2n of them), largest real part first.
fn equilibrium_eigenvalues(robot: &Robot, q: &[f64]) -> Result<Vec<(f64, f64)>, CliError> {
    let mut dynamics = DynamicsWorkspace::new(robot);
    let tau = gravity_torques(robot, &mut dynamics, q, Motors::Model)
        .map_err(|e| CliError::algorithm("gravity torques", e))?
        .to_vec();
    let qd = vec![0.0; robot.dof()];
    let mut ws = DerivativesWorkspace::new(robot);
    let lin = linearize(robot, &mut ws, q, &qd, &tau, RneaOptions::FULL)
        .map_err(|e| CliError::algorithm("linearisation", e))?;
    eigenvalues(lin.a)
}

/// The pendulums of Question 4 linearised at rest (q₁ = −π/2) and upright (q₁ = +π/2), the
/// other joints straight: the eigenvalues of A in a table.
pub(super) fn linearisation(demo: &mut Demo) -> Result<(), CliError> {
    let _ = writeln!(
        demo.md,
        "### Linearisation at rest and upright\n\n\
         `rnea_dynamics::linearize` gives ẋ ≈ A·δx + B·δτ for the state x = (q, q̇), from the analytic derivatives \
         of the forward dynamics, at q̇ = 0 with the holding torque τ = g(q) (zero at both points: the arm is \
         vertical). Hanging down every eigenvalue of A has a negative real part: the pendulum oscillates, \
         damped by the viscous friction; upright one eigenvalue is positive: it falls. At q̇ = 0 Coulomb \
         friction has no derivative (its torque jumps across q̇ = 0); the linearisation takes the one-sided \
         value, viscous friction only.\n\n\
         | robot | point | q (rad) | eigenvalues of A (1/s; a complex pair once, as re ± im·i) | max Re λ (1/s) | stable |\n\
         |---|---|---|---|---|---|"
    );
    for name in ["pendulum1", "pendulum3"] {
        let robot = Robot::builtin(name).map_err(|e| CliError::algorithm("demo", e))?;
        for (point, q1) in [("at rest", -FRAC_PI_2), ("upright", FRAC_PI_2)] {
            let mut q = vec![0.0; robot.dof()];
            q[0] = q1;
            let values = equilibrium_eigenvalues(&robot, &q)?;
            let max_re = values.first().map_or(0.0, |z| z.0);
            let _ = writeln!(
                demo.md,
                "| {name} | {point} | {} | {} | {max_re:+.3e} | {} |",
                fmt_q(&q),
                eigen_text(&values),
                if max_re < 0.0 { "yes" } else { "no" },
            );
        }
    }
    let _ = writeln!(demo.md);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use dh_model::{CoulombSpec, pendulum_spec};
    use linalg::Mat;

    fn close(a: (f64, f64), b: (f64, f64)) -> bool {
        (a.0 - b.0).abs() < 1e-10 && (a.1 - b.1).abs() < 1e-10
    }

    #[test]
    fn eigenvalues_of_matrices_solved_by_hand() {
        // λ² = 4: ±2; λ² + 2λ + 5 = 0: −1 ± 2i; a triangular matrix: its diagonal
        let a = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [4.0, 0.0]][i][j]);
        let v = eigenvalues(a.as_ref()).unwrap();
        assert!(close(v[0], (2.0, 0.0)) && close(v[1], (-2.0, 0.0)), "{v:?}");
        let a = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-5.0, -2.0]][i][j]);
        let v = eigenvalues(a.as_ref()).unwrap();
        assert!(close(v[0], (-1.0, -2.0)) && close(v[1], (-1.0, 2.0)), "{v:?}");
        assert_eq!(eigen_text(&v), "-1.00e0 ± 2.0000i");
        let a = Mat::from_fn(3, 3, |i, j| if j >= i { [3.0, -1.0, 0.5][i] + j as f64 } else { 0.0 });
        let v = eigenvalues(a.as_ref()).unwrap();
        assert!(close(v[0], (3.0, 0.0)) && close(v[1], (2.5, 0.0)) && close(v[2], (0.0, 0.0)), "{v:?}");
    }

    /// The 1-link pendulum without friction: I·q̈ = −m·g·l·cos q, so at q = ∓π/2
    /// λ = ±i·sqrt(m·g·l / I) hanging and ±sqrt(m·g·l / I) upright, with I = 10 + 5·1² (link
    /// about the joint) + 100²·0.005 (rotor) = 65 kg·m², m·g·l = 5·9.81·1.
    #[test]
    fn the_frictionless_pendulum_has_the_textbook_eigenvalues() {
        let mut spec = pendulum_spec(1);
        spec.joints[0].link_viscous = 0.0;
        spec.joints[0].link_coulomb = CoulombSpec::Symmetric(0.0);
        let robot = Robot::new(&spec).unwrap();
        let w = (5.0 * 9.81 / 65.0f64).sqrt();
        let up = equilibrium_eigenvalues(&robot, &[FRAC_PI_2]).unwrap();
        assert!(close(up[0], (w, 0.0)) && close(up[1], (-w, 0.0)), "{up:?} vs ±{w}");
        let down = equilibrium_eigenvalues(&robot, &[-FRAC_PI_2]).unwrap();
        // real parts ±0 up to rounding: in either order
        assert_eq!(down.len(), 2);
        assert!(down.iter().any(|&z| close(z, (0.0, -w))) && down.iter().any(|&z| close(z, (0.0, w))), "{down:?}");
        // with the seed's viscous friction 0.05 N·m·s/rad: λ² + (0.05/65)·λ + w² = 0
        let robot = Robot::builtin("pendulum1").unwrap();
        let c = 0.05 / 65.0;
        let im = (w * w - c * c / 4.0).sqrt();
        let down = equilibrium_eigenvalues(&robot, &[-FRAC_PI_2]).unwrap();
        assert!(close(down[0], (-c / 2.0, -im)) && close(down[1], (-c / 2.0, im)), "{down:?}");
        let up = equilibrium_eigenvalues(&robot, &[FRAC_PI_2]).unwrap();
        let r = (w * w + c * c / 4.0).sqrt();
        assert!(close(up[0], (-c / 2.0 + r, 0.0)) && close(up[1], (-c / 2.0 - r, 0.0)), "{up:?}");
    }
}
