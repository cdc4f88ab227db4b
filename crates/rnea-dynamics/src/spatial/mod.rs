//! The spatial layer of every dynamics algorithm, in local DH link frames: the link bodies
//! with their rotors (model data, computed once per robot: [`link_bodies`]), and over the
//! number type ([`linalg::Real`]: `f64` for one state, SIMD packs for many) the DH step
//! applied to vectors, symmetric inertias and wrenches, and the poses of the frames
//! ([`generic`]).
//!
//! Notation: link i's frame {i}; `R_i` = rotation of {i} relative to {i−1} (standard:
//! `Rz(θ_i)·Rx(α_i)`, modified: `Rx(α_i)·Rz(θ_i)`). The articulated-body algorithm describes
//! every chain, standard DH included, by steps of the modified form `Tx(a)·Rx(α)·Rz(θ)·Tz(d)`.

pub(crate) mod generic;

use dh_model::{Convention, Robot, RotorModel};
use linalg::{DMat3, DVec3};

/// Mass properties of a body about the origin O of the frame they are expressed in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Body {
    /// Mass m (kg).
    pub m: f64,
    /// First moment h = m·c (kg·m), c the centre of mass relative to O.
    pub h: DVec3,
    /// Rotational inertia about O (kg·m²), symmetric: `I_c − m·[c]×[c]×`.
    pub i_o: DMat3,
}

impl Body {
    /// A body of mass `m`, centre of mass `c`, inertia `i_c` about the centre of mass.
    pub(crate) fn from_com(m: f64, c: DVec3, i_c: DMat3) -> Self {
        Self { m, h: c * m, i_o: i_c + (DMat3::from_diagonal(DVec3::splat(c.dot(c))) - outer(c, c)) * m }
    }

    /// A point mass `m` at `p`.
    pub(crate) fn point(m: f64, p: DVec3) -> Self {
        Self::from_com(m, p, DMat3::ZERO)
    }

    pub(crate) fn add(&self, o: &Self) -> Self {
        Self { m: self.m + o.m, h: self.h + o.h, i_o: self.i_o + o.i_o }
    }
}

/// Whether rotor i (0-based) is coupled in Siciliano's full rotor model: a rotor inertia on a
/// moving link (joint 2 onwards).
pub(crate) fn rotor_coupled(robot: &Robot, i: usize) -> bool {
    robot.rotor_model() == RotorModel::Full && i > 0 && robot.joints()[i].drive().motor_inertia > 0.0
}

/// Spin axis of rotor i in the frame of the link carrying it (link i − 1): standard
/// (0, 0, 1), modified (0, −sin α_i, cos α_i).
pub(crate) fn rotor_axis(robot: &Robot, i: usize) -> DVec3 {
    let j = &robot.joints()[i];
    if robot.convention() == Convention::Modified { DVec3::new(0.0, -j.sin_alpha(), j.cos_alpha()) } else { DVec3::Z }
}

/// Link i in frame {i} about its origin, for every link: the rigid link (`with_rotors =
/// false`), or with the rotors it carries (`true`): rotor i + 1's mass at the origin of {i}
/// (standard) or at (a_{i+1}, 0, 0) (modified, before Rz(θ_{i+1})·Tz(d_{i+1})), and a coupled
/// full-model rotor's inertia Jm·z_m·z_mᵀ about its spin axis.
pub(crate) fn link_bodies(robot: &Robot, with_rotors: bool) -> Vec<Body> {
    let modified = robot.convention() == Convention::Modified;
    let mut b: Vec<Body> =
        robot.joints().iter().map(|j| Body::from_com(j.link().mass, j.link().com, j.link().inertia)).collect();
    if with_rotors {
        for (i, j) in robot.joints().iter().enumerate().skip(1) {
            let p = if modified { DVec3::new(j.a(), 0.0, 0.0) } else { DVec3::ZERO };
            let mut r = Body::point(j.drive().motor_mass, p);
            if rotor_coupled(robot, i) {
                let z = rotor_axis(robot, i);
                r.i_o += outer(z, z) * j.drive().motor_inertia;
            }
            b[i - 1] = b[i - 1].add(&r);
        }
    }
    b
}

/// `a·bᵀ`.
#[inline(always)]
pub(crate) fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body from its centre of mass carries h = m·c and the inertia about the origin by
    /// the parallel-axis theorem; a rotor adds its mass at its origin and Jm·z·zᵀ.
    #[test]
    fn bodies_are_about_the_frame_origin() {
        let (m, c) = (2.5, DVec3::new(0.1, -0.4, 0.3));
        let ic = DMat3::from_cols(DVec3::new(0.3, 0.01, 0.02), DVec3::new(0.01, 0.2, 0.0), DVec3::new(0.02, 0.0, 0.4));
        let b = Body::from_com(m, c, ic);
        assert_eq!(b.h, c * m);
        // I_O = I_c + m·(|c|²·1 − c·cᵀ): the (x, x) and (x, y) entries written out
        assert!((b.i_o.x_axis.x - (0.3 + m * (c.y * c.y + c.z * c.z))).abs() < 1e-15);
        assert!((b.i_o.y_axis.x - (0.01 - m * c.x * c.y)).abs() < 1e-15);
        let p = Body::point(1.5, DVec3::new(0.0, 0.0, 2.0));
        let sum = b.add(&p);
        assert_eq!((sum.m, sum.h), (m + 1.5, b.h + DVec3::new(0.0, 0.0, 3.0)));
        assert_eq!(outer(DVec3::X, DVec3::Y), DMat3::from_cols(DVec3::ZERO, DVec3::X, DVec3::ZERO));
    }
}
