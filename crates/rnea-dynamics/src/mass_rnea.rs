//! The joint-space inertia matrix from n RNEA calls (the seed's method).

use dh_model::Robot;
use linalg::MatRef;

use crate::rnea::pass;
use crate::{DynamicsError, DynamicsWorkspace, Motors, RneaOptions};

/// Joint-space inertia matrix M(q) (n × n, kg·m², kg·m or kg per entry), column by column
/// from n inverse-dynamics calls: column i = RNEA(q, q̇ = 0, q̈ = e_i) with gravity and
/// friction switched off (Siciliano et al. 2009, §7.5/§7.6 application of the RNEA; the
/// seed's method).
///
/// The configuration is the **current q**; only the velocity is zero (q̇ = 0 removes the
/// velocity terms, gravity off removes g(q)). The seed's text says "q = q̇ = 0", which would
/// give M(0) for every configuration: wrong. The DH steps (sin/cos) are computed once for
/// all n columns. `motors` selects rigid links or links with rotors. The result lands in the
/// workspace ([`DynamicsWorkspace::mass_matrix`]); [`crba`](crate::crba) gives the same
/// matrix faster.
///
/// # Errors
/// [`DynamicsError::Input`] for a bad `q`, [`DynamicsError::WorkspaceMismatch`].
pub fn mass_matrix_rnea<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> Result<MatRef<'w>, DynamicsError> {
    ws.check_robot(robot)?;
    robot.check_vector("q", q)?;
    Ok(mass_matrix_rnea_unchecked(robot, ws, q, motors))
}

/// [`mass_matrix_rnea`] without the input checks.
pub fn mass_matrix_rnea_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> MatRef<'w> {
    let n = ws.n;
    ws.update_steps(q);
    let opts = RneaOptions { gravity: false, friction: false, motors };
    let zeros = std::mem::take(&mut ws.zeros);
    let mut unit = std::mem::take(&mut ws.scratch_a);
    unit.fill(0.0);
    for i in 0..n {
        unit[i] = 1.0;
        pass(robot, ws, &zeros, &unit, opts, None);
        unit[i] = 0.0;
        ws.mass.col_as_slice_mut(i).copy_from_slice(&ws.tau);
    }
    ws.zeros = zeros;
    ws.scratch_a = unit;
    ws.mass.as_ref()
}
