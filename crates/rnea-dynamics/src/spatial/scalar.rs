//! Rigid-body bookkeeping in local DH link frames, shared by every algorithm of the crate
//! (RNEA, the RNEA-column mass matrix, CRBA, ABA, energies): the rotation of one DH step applied
//! to vectors, symmetric and general 3 × 3 matrices without forming rotation matrices, inertias
//! shifted between origins, and the pose of each frame in the base frame.
//!
//! Notation: link i's frame {i}; `R_i` = rotation of {i} relative to {i−1}
//! (standard: `Rz(θ_i)·Rx(α_i)`, modified: `Rx(α_i)·Rz(θ_i)`); `rot` maps frame-{i}
//! coordinates to frame {i−1}, `rot_t` the other way. The articulated-body algorithm describes
//! every chain, standard DH included, by steps of the modified form `Tx(a)·Rx(α)·Rz(θ)·Tz(d)`.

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

/// The six entries of a symmetric matrix, read from its upper triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sym {
    pub xx: f64,
    pub yy: f64,
    pub zz: f64,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
}

impl Sym {
    /// The symmetric matrix's six entries, read from the upper triangle of `m`.
    #[inline(always)]
    pub(crate) fn from_mat(m: &DMat3) -> Self {
        Self { xx: m.x_axis.x, yy: m.y_axis.y, zz: m.z_axis.z, xy: m.y_axis.x, xz: m.z_axis.x, yz: m.z_axis.y }
    }

    /// `Rz(θ)·S·Rz(θ)ᵀ`, (c, s) = (cos θ, sin θ): as two plane rotations.
    #[inline(always)]
    pub(crate) fn rot_z(&self, c: f64, s: f64) -> Self {
        let Self { xx, yy, zz, xy, xz, yz } = *self;
        let (c2, s2) = (c * c - s * s, 2.0 * c * s);
        let diff = xx - yy;
        let d = s * s * diff + s2 * xy;
        Self { xx: xx - d, yy: yy + d, zz, xy: 0.5 * s2 * diff + c2 * xy, xz: c * xz - s * yz, yz: s * xz + c * yz }
    }

    /// `Rx(α)·S·Rx(α)ᵀ`, (c, s) = (cos α, sin α): as two plane rotations.
    #[inline(always)]
    pub(crate) fn rot_x(&self, c: f64, s: f64) -> Self {
        let Self { xx, yy, zz, xy, xz, yz } = *self;
        let (c2, s2) = (c * c - s * s, 2.0 * c * s);
        let diff = yy - zz;
        let d = s * s * diff + s2 * yz;
        Self { xx, yy: yy - d, zz: zz + d, xy: c * xy - s * xz, xz: s * xy + c * xz, yz: 0.5 * s2 * diff + c2 * yz }
    }
}

/// A [`Body`] with its rotational inertia as the six entries of the symmetric matrix (the
/// composite inertias of the CRBA: 10 numbers, no mirrored entries to carry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SymBody {
    pub m: f64,
    pub h: DVec3,
    pub i: Sym,
}

impl SymBody {
    pub(crate) const ZERO: Self =
        Self { m: 0.0, h: DVec3::ZERO, i: Sym { xx: 0.0, yy: 0.0, zz: 0.0, xy: 0.0, xz: 0.0, yz: 0.0 } };

    /// `b.add(o)` of a body and a composite.
    #[inline(always)]
    pub(crate) fn sum(b: &Body, o: &Self) -> Self {
        let i = Sym::from_mat(&b.i_o);
        let j = &o.i;
        Self {
            m: b.m + o.m,
            h: b.h + o.h,
            i: Sym {
                xx: i.xx + j.xx,
                yy: i.yy + j.yy,
                zz: i.zz + j.zz,
                xy: i.xy + j.xy,
                xz: i.xz + j.xz,
                yz: i.yz + j.yz,
            },
        }
    }

    /// The third column of the rotational inertia, `I·e_z`.
    #[inline(always)]
    pub(crate) fn i_z(&self) -> DVec3 {
        DVec3::new(self.i.xz, self.i.yz, self.i.zz)
    }

    /// The same body about the origin O′ with O = O′ + r (same axes): the parallel-axis
    /// theorem, `I′ = I + s·1 − h′·rᵀ − r·hᵀ` with `s = m·r·r + 2·r·h`, `h′ = h + m·r`.
    #[inline(always)]
    fn shift(&self, r: DVec3) -> Self {
        let (m, h, i) = (self.m, self.h, &self.i);
        let s = m * r.dot(r) + 2.0 * r.dot(h);
        let hr = h + r * m;
        // entry (j, k), j ≤ k, of column k: I_jk − hr_j·r_k − r_j·h_k
        Self {
            m,
            h: hr,
            i: Sym {
                xx: i.xx - hr.x * r.x - r.x * h.x + s,
                yy: i.yy - hr.y * r.y - r.y * h.y + s,
                zz: i.zz - hr.z * r.z - r.z * h.z + s,
                xy: i.xy - hr.x * r.y - r.x * h.y,
                xz: i.xz - hr.x * r.z - r.x * h.z,
                yz: i.yz - hr.y * r.z - r.y * h.z,
            },
        }
    }

    /// A body expressed in frame {i} (about the origin of {i}) re-expressed in frame {i−1}
    /// about the origin of {i−1}: `R_i·I·R_iᵀ` as two rotations about coordinate axes (one
    /// where α = 0), the translation by the parallel-axis theorem.
    #[inline(always)]
    pub(crate) fn moved_to_parent<const MODIFIED: bool>(&self, step: &Step) -> Self {
        // α = 0 (sin α = 0 exactly, so cos α = 1): Rx(α) is the identity, skipped
        let planar = step.sa == 0.0;
        if MODIFIED {
            let (h, i) = if planar {
                (step.rot_z(self.h), self.i.rot_z(step.ct, step.st))
            } else {
                (step.rot::<MODIFIED>(self.h), self.i.rot_z(step.ct, step.st).rot_x(step.ca, step.sa))
            };
            Self { m: self.m, h, i }.shift(step.r)
        } else {
            let s = self.shift(step.r);
            let (h, i) = if planar {
                (step.rot_z(s.h), s.i.rot_z(step.ct, step.st))
            } else {
                (step.rot::<MODIFIED>(s.h), s.i.rot_x(step.ca, step.sa).rot_z(step.ct, step.st))
            };
            Self { m: s.m, h, i }
        }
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

/// One joint's DH step at the current configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Step {
    /// sin θ_i, cos θ_i.
    pub st: f64,
    pub ct: f64,
    /// sin α_i, cos α_i.
    pub sa: f64,
    pub ca: f64,
    /// Standard DH: origin of {i} relative to the origin of {i−1}, in frame {i}:
    /// `(a_i, d_i·sin α_i, d_i·cos α_i)`. Modified DH: the same vector in frame {i−1}:
    /// `(a_{i−1}, −d_i·sin α_{i−1}, d_i·cos α_{i−1})`.
    pub r: DVec3,
}

impl Step {
    pub(crate) const IDENTITY: Self = Self { st: 0.0, ct: 1.0, sa: 0.0, ca: 1.0, r: DVec3::ZERO };

    /// `R_i·v` (frame {i} → frame {i−1}).
    #[inline(always)]
    pub(crate) fn rot<const MODIFIED: bool>(&self, v: DVec3) -> DVec3 {
        let (st, ct, sa, ca) = (self.st, self.ct, self.sa, self.ca);
        if MODIFIED {
            // Rx(α)·Rz(θ)
            let (x, y) = (ct * v.x - st * v.y, st * v.x + ct * v.y);
            DVec3::new(x, ca * y - sa * v.z, sa * y + ca * v.z)
        } else {
            // Rz(θ)·Rx(α)
            let (y, z) = (ca * v.y - sa * v.z, sa * v.y + ca * v.z);
            DVec3::new(ct * v.x - st * y, st * v.x + ct * y, z)
        }
    }

    /// `Rz(θ_i)·v`: [`rot`](Self::rot) of a step with α = 0 (sin α = 0, cos α = 1).
    #[inline(always)]
    pub(crate) fn rot_z(&self, v: DVec3) -> DVec3 {
        let (st, ct) = (self.st, self.ct);
        DVec3::new(ct * v.x - st * v.y, st * v.x + ct * v.y, v.z)
    }

    /// `R_iᵀ·v` (frame {i−1} → frame {i}).
    #[inline(always)]
    pub(crate) fn rot_t<const MODIFIED: bool>(&self, v: DVec3) -> DVec3 {
        let (st, ct, sa, ca) = (self.st, self.ct, self.sa, self.ca);
        if MODIFIED {
            let (y, z) = (ca * v.y + sa * v.z, -sa * v.y + ca * v.z);
            DVec3::new(ct * v.x + st * y, -st * v.x + ct * y, z)
        } else {
            let (x, y) = (ct * v.x + st * v.y, -st * v.x + ct * v.y);
            DVec3::new(x, ca * y + sa * v.z, -sa * y + ca * v.z)
        }
    }

    /// A wrench (force f, moment n about the origin of {i}) in frame {i}, re-expressed in
    /// frame {i−1} with the moment about the origin of {i−1}.
    #[inline(always)]
    pub(crate) fn wrench_to_parent<const MODIFIED: bool>(&self, f: DVec3, n: DVec3) -> (DVec3, DVec3) {
        if MODIFIED {
            let fr = self.rot::<MODIFIED>(f);
            (fr, self.rot::<MODIFIED>(n) + self.r.cross(fr))
        } else {
            (self.rot::<MODIFIED>(f), self.rot::<MODIFIED>(n + self.r.cross(f)))
        }
    }

    /// Frame {i} in the base frame, `(rotation, origin)`, from frame {i−1}'s: `R_{0,i} =
    /// R_{0,i−1}·R_i` and the origin moved by the step's offset `r`. The one place where the
    /// algorithms compose DH steps into poses (CRBA of long chains, potential energy, the
    /// end-effector wrench of RNEA).
    #[inline(always)]
    pub(crate) fn pose<const MODIFIED: bool>(&self, rot_prev: &DMat3, org_prev: DVec3) -> (DMat3, DVec3) {
        let rot = if self.sa == 0.0 {
            // α = 0 (sin α = 0 exactly, so cos α = 1): R_i = Rz(θ_i), the product written out
            // (the same arithmetic as the general product without its terms in the zeros)
            let (x, y) = (rot_prev.x_axis, rot_prev.y_axis);
            DMat3::from_cols(x * self.ct + y * self.st, x * (-self.st) + y * self.ct, rot_prev.z_axis)
        } else {
            *rot_prev
                * DMat3::from_cols(
                    self.rot::<MODIFIED>(DVec3::X),
                    self.rot::<MODIFIED>(DVec3::Y),
                    self.rot::<MODIFIED>(DVec3::Z),
                )
        };
        let org = if MODIFIED { org_prev + *rot_prev * self.r } else { org_prev + rot * self.r };
        (rot, org)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rmat(s: &Step, modified: bool) -> DMat3 {
        let rz = DMat3::from_rotation_z(s.st.atan2(s.ct));
        let rx = DMat3::from_rotation_x(s.sa.atan2(s.ca));
        if modified { rx * rz } else { rz * rx }
    }

    fn step(t: f64, a: f64) -> Step {
        Step { st: t.sin(), ct: t.cos(), sa: a.sin(), ca: a.cos(), r: DVec3::new(0.1, 0.2, 0.3) }
    }

    fn mat(b: &SymBody) -> DMat3 {
        let i = &b.i;
        DMat3::from_cols(DVec3::new(i.xx, i.xy, i.xz), DVec3::new(i.xy, i.yy, i.yz), DVec3::new(i.xz, i.yz, i.zz))
    }

    #[test]
    fn rotations_match_matrices() {
        let v = DVec3::new(0.3, -1.1, 2.0);
        // α = −1.3 and α = 0 (the plane-rotation shortcuts)
        for s in [step(0.7, -1.3), step(0.7, 0.0)] {
            for modified in [false, true] {
                let r = rmat(&s, modified);
                let (rv, rtv) = if modified {
                    (s.rot::<true>(v), s.rot_t::<true>(v))
                } else {
                    (s.rot::<false>(v), s.rot_t::<false>(v))
                };
                assert!((rv - r * v).length() < 1e-15);
                assert!((rtv - r.transpose() * v).length() < 1e-15);
                if s.sa == 0.0 {
                    assert!((s.rot_z(v) - r * v).length() < 1e-15);
                }
                let (f, n) = (DVec3::new(0.4, -0.9, 1.3), DVec3::new(-0.2, 0.5, 0.8));
                let (fp, np) =
                    if modified { s.wrench_to_parent::<true>(f, n) } else { s.wrench_to_parent::<false>(f, n) };
                // moment about the parent origin: the origin of {i} sits at r (modified: in
                // {i−1}; standard: in {i})
                let p = if modified { s.r } else { r * s.r };
                assert!((fp - r * f).length() < 1e-15);
                assert!((np - (r * n + p.cross(r * f))).length() < 1e-14);
            }
        }
    }

    #[test]
    fn body_to_parent_is_the_rotated_shifted_body() {
        let (m, c) = (2.5, DVec3::new(0.1, -0.4, 0.3));
        let ic = DMat3::from_cols(DVec3::new(0.3, 0.01, 0.02), DVec3::new(0.01, 0.2, 0.0), DVec3::new(0.02, 0.0, 0.4));
        let b = SymBody::sum(&Body::from_com(m, c, ic), &SymBody::ZERO);
        for s in [step(0.7, -1.3), step(-2.1, 0.0)] {
            for modified in [false, true] {
                let r = rmat(&s, modified);
                let moved = if modified { b.moved_to_parent::<true>(&s) } else { b.moved_to_parent::<false>(&s) };
                // centre of mass in {i−1}: the origin of {i} at r (modified: r in {i−1})
                let c_parent = if modified { r * c + s.r } else { r * (c + s.r) };
                let direct = Body::from_com(m, c_parent, r * ic * r.transpose());
                assert_eq!(moved.m, m);
                assert!((moved.h - direct.h).length() < 1e-14);
                assert!((mat(&moved) - direct.i_o).to_cols_array().iter().all(|e| e.abs() < 1e-14));
                assert_eq!(moved.i_z(), mat(&moved).z_axis);
            }
        }
    }

    #[test]
    fn poses_compose_the_steps() {
        let (rot0, org0) = (DMat3::from_rotation_y(0.4), DVec3::new(0.5, -0.2, 1.0));
        for s in [step(0.7, -1.3), step(-2.1, 0.0)] {
            for modified in [false, true] {
                let r = rmat(&s, modified);
                let (rot, org) = if modified { s.pose::<true>(&rot0, org0) } else { s.pose::<false>(&rot0, org0) };
                // the origin of {i}: at r in {i−1} (modified) or at r in {i} (standard)
                let want = if modified { org0 + rot0 * s.r } else { org0 + rot0 * r * s.r };
                assert!((rot - rot0 * r).to_cols_array().iter().all(|e| e.abs() < 1e-15));
                assert!((org - want).length() < 1e-15);
            }
        }
    }

    #[test]
    fn shift_is_the_parallel_axis_theorem() {
        let (m, c) = (2.5, DVec3::new(0.1, -0.4, 0.3));
        let ic = DMat3::from_cols(DVec3::new(0.3, 0.01, 0.02), DVec3::new(0.01, 0.2, 0.0), DVec3::new(0.02, 0.0, 0.4));
        let r = DVec3::new(-0.5, 0.25, 1.0);
        let shifted = SymBody::sum(&Body::from_com(m, c, ic), &SymBody::ZERO).shift(r);
        let direct = Body::from_com(m, c + r, ic);
        assert!((shifted.h - direct.h).length() < 1e-15);
        assert!((mat(&shifted) - direct.i_o).to_cols_array().iter().all(|e| e.abs() < 1e-14));
    }
}
