//! The joint-space inertia matrix from n RNEA calls (the seed's method).

use dh_model::Robot;
use linalg::{M3, MatRef, V3, dot};

use crate::{DynamicsError, DynamicsWorkspace, Motors};

/// Joint-space inertia matrix M(q) (n × n, kg·m², kg·m or kg per entry), column by column
/// from n inverse-dynamics calls: column i = RNEA(q, q̇ = 0, q̈ = e_i) with gravity and
/// friction switched off (Siciliano et al. 2009, §7.5/§7.6 application of the RNEA; the
/// seed's method).
///
/// The configuration is the **current q**; only the velocity is zero (q̇ = 0 removes the
/// velocity terms, gravity off removes g(q)). The seed's text says "q = q̇ = 0", which would
/// give M(0) for every configuration: wrong. The DH steps (sin/cos) are computed once for
/// all n columns, and each column runs the recursion without the terms that vanish at
/// q̇ = 0 and for the links before joint i, which do not move. `motors` selects rigid links or links with rotors. The result lands in the
/// workspace ([`DynamicsWorkspace::mass_matrix`]); [`crba`](crate::crba) gives the same
/// matrix faster.
///
/// # Errors
/// [`DynamicsError::Input`] for a bad `q` or a workspace built for another robot size.
pub fn mass_matrix_rnea<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> Result<MatRef<'w>, DynamicsError> {
    ws.check(robot, [("q", q)])?;
    Ok(mass_matrix_rnea_unchecked(robot, ws, q, motors))
}

/// [`mass_matrix_rnea`] without the input checks (as [`crba_unchecked`](crate::crba_unchecked)).
pub fn mass_matrix_rnea_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> MatRef<'w> {
    debug_assert_eq!(ws.n, robot.dof(), "workspace built for another robot");
    ws.update_steps(q);
    for col in 0..ws.n {
        if ws.modified {
            column::<true>(ws, col, motors);
        } else {
            column::<false>(ws, col, motors);
        }
    }
    ws.mass_matrix()
}

/// Column `col` of M: the RNEA recursion at q̇ = 0, q̈ = e_col, without gravity and friction.
/// With q̇ = 0 every velocity product vanishes, and links before joint `col` do not move, so
/// the forward pass starts at link `col` and the backward pass only carries the wrench of
/// subtree `col` (plus, full rotor model, rotor `col`'s reaction on link `col` − 1) to the
/// base. The same recursion as [`rnea`](crate::rnea), term for term, without its zero terms.
fn column<const MODIFIED: bool>(ws: &mut DynamicsWorkspace, col: usize, motors: Motors) {
    let n = ws.n;
    let model = motors == Motors::Model;
    let spin = model && ws.any_rotor_coupled;
    let DynamicsWorkspace { joints, rnea, steps, link_force, link_moment, mass, .. } = ws;
    let bodies = &rnea.bodies(motors)[..n];
    let (joints, steps) = (&joints[..n], &steps[..n]);
    let (link_force, link_moment) = (&mut link_force[..n], &mut link_moment[..n]);
    let out = &mut mass[col * n..(col + 1) * n];
    out.fill(0.0);
    if model {
        out[col] = joints[col].reflected;
    }
    // forward pass from link `col`: ω = 0, ω̇ and the origin acceleration in frame {i}
    let mut dw = V3::ZERO;
    let mut acc = V3::ZERO;
    for i in col..n {
        let (s, j, b) = (&steps[i], &joints[i], &bodies[i]);
        let (bh, bi) = (V3::from_dvec3(b.h), M3::from_dmat3(&b.i_o));
        let unit = i == col;
        if MODIFIED {
            let ap = acc + dw.cross(s.r);
            dw = s.rot_t::<true>(dw);
            acc = s.rot_t::<true>(ap);
            if unit {
                if j.revolute {
                    dw.z += 1.0;
                } else {
                    acc.z += 1.0;
                }
            }
        } else {
            if unit && j.revolute {
                dw.z += 1.0;
            }
            dw = s.rot_t::<false>(dw);
            if unit && !j.revolute {
                acc.z += 1.0;
            }
            acc = s.rot_t::<false>(acc) + dw.cross(s.r);
        }
        link_force[i] = acc * b.m + dw.cross(bh);
        link_moment[i] = bi.mul(dw) + bh.cross(acc);
        if spin && i + 1 < n && joints[i + 1].rotor_coupled {
            let jn = &joints[i + 1];
            out[i + 1] += jn.gear * jn.jm * dot(jn.rotor_axis, dw);
        }
    }
    // backward pass
    let (mut fc, mut nc) = (V3::ZERO, V3::ZERO);
    for i in (0..n).rev() {
        let s = &steps[i];
        let (mut f, mut m) = (fc, nc);
        if i >= col {
            f += link_force[i];
            m += link_moment[i];
        } else if spin && i + 1 == col && joints[col].rotor_coupled {
            // rotor `col` spins up on link `col` − 1: its reaction G·Jm·z_m
            let jc = &joints[col];
            m += jc.rotor_axis * (jc.gear * jc.jm);
        }
        if MODIFIED {
            out[i] += if joints[i].revolute { m.z } else { f.z };
            (fc, nc) = s.wrench_to_parent::<true>(f, m);
        } else {
            (fc, nc) = s.wrench_to_parent::<false>(f, m);
            out[i] += if joints[i].revolute { nc.z } else { fc.z };
        }
    }
}
