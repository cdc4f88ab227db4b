//! Rigid-body bookkeeping in local DH link frames: the rotation of one DH step applied to
//! vectors and inertias without forming matrices, and inertias shifted between origins.
//!
//! Notation: link i's frame {i}; `R_i` = rotation of {i} relative to {i−1}
//! (standard: `Rz(θ_i)·Rx(α_i)`, modified: `Rx(α_i)·Rz(θ_i)`); `rot` maps frame-{i}
//! coordinates to frame {i−1}, `rot_t` the other way.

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
    pub(crate) const ZERO: Self = Self { m: 0.0, h: DVec3::ZERO, i_o: DMat3::ZERO };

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

    /// The same body about the origin O′ with O = O′ + r (same axes).
    #[inline(always)]
    pub(crate) fn shift(&self, r: DVec3) -> Self {
        let (m, h) = (self.m, self.h);
        let s = m * r.dot(r) + 2.0 * r.dot(h);
        let hr = h + r * m; // new first moment
        // I' = I + s·1 − m·r·rᵀ − h·rᵀ − r·hᵀ = I + s·1 − hr·rᵀ − r·hᵀ
        let i = self.i_o;
        let col = |c: DVec3, rk: f64, hk: f64| -> DVec3 { c - hr * rk - r * hk };
        let mut x = col(i.x_axis, r.x, h.x);
        let mut y = col(i.y_axis, r.y, h.y);
        let mut z = col(i.z_axis, r.z, h.z);
        x.x += s;
        y.y += s;
        z.z += s;
        Self { m, h: hr, i_o: DMat3::from_cols(x, y, z) }
    }
}

/// The symmetric matrix with these six entries.
#[inline(always)]
fn sym(xx: f64, yy: f64, zz: f64, xy: f64, xz: f64, yz: f64) -> DMat3 {
    DMat3::from_cols(DVec3::new(xx, xy, xz), DVec3::new(xy, yy, yz), DVec3::new(xz, yz, zz))
}

/// `Rz(θ)·S·Rz(θ)ᵀ` of a symmetric S, (c, s) = (cos θ, sin θ).
#[inline(always)]
fn sym_rot_z(m: &DMat3, c: f64, s: f64) -> DMat3 {
    let (xx, yy, zz, xy, xz, yz) = (m.x_axis.x, m.y_axis.y, m.z_axis.z, m.y_axis.x, m.z_axis.x, m.z_axis.y);
    let (c2, s2) = (c * c - s * s, 2.0 * c * s);
    let diff = xx - yy;
    let d = s * s * diff + s2 * xy;
    sym(xx - d, yy + d, zz, 0.5 * s2 * diff + c2 * xy, c * xz - s * yz, s * xz + c * yz)
}

/// `Rx(α)·S·Rx(α)ᵀ` of a symmetric S, (c, s) = (cos α, sin α).
#[inline(always)]
fn sym_rot_x(m: &DMat3, c: f64, s: f64) -> DMat3 {
    let (xx, yy, zz, xy, xz, yz) = (m.x_axis.x, m.y_axis.y, m.z_axis.z, m.y_axis.x, m.z_axis.x, m.z_axis.y);
    let (c2, s2) = (c * c - s * s, 2.0 * c * s);
    let diff = yy - zz;
    let d = s * s * diff + s2 * yz;
    sym(xx, yy - d, zz + d, c * xy - s * xz, s * xy + c * xz, 0.5 * s2 * diff + c2 * yz)
}

/// `a·bᵀ`.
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

    /// `R_i·I·R_iᵀ` of a symmetric matrix, as two rotations about coordinate axes.
    #[inline(always)]
    pub(crate) fn rot_sym<const MODIFIED: bool>(&self, i: &DMat3) -> DMat3 {
        if MODIFIED {
            sym_rot_x(&sym_rot_z(i, self.ct, self.st), self.ca, self.sa)
        } else {
            sym_rot_z(&sym_rot_x(i, self.ca, self.sa), self.ct, self.st)
        }
    }

    /// A body expressed in frame {i} (about the origin of {i}) re-expressed in frame {i−1}
    /// about the origin of {i−1}.
    #[inline(always)]
    pub(crate) fn body_to_parent<const MODIFIED: bool>(&self, b: &Body) -> Body {
        if MODIFIED {
            let rotated = Body { m: b.m, h: self.rot::<MODIFIED>(b.h), i_o: self.rot_sym::<MODIFIED>(&b.i_o) };
            rotated.shift(self.r)
        } else {
            let s = b.shift(self.r);
            Body { m: s.m, h: self.rot::<MODIFIED>(s.h), i_o: self.rot_sym::<MODIFIED>(&s.i_o) }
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
}

impl Step {
    /// The z component of [`wrench_to_parent`](Self::wrench_to_parent)'s moment (`revolute`)
    /// or force: the projection on the parent joint's axis, without the rest of the transform.
    #[inline(always)]
    pub(crate) fn projected_to_parent<const MODIFIED: bool>(&self, f: DVec3, n: DVec3, revolute: bool) -> f64 {
        let (st, ct, sa, ca, r) = (self.st, self.ct, self.sa, self.ca, self.r);
        if MODIFIED {
            if revolute {
                let (fx, fy) = (ct * f.x - st * f.y, st * f.x + ct * f.y);
                let fy = ca * fy - sa * f.z;
                sa * (st * n.x + ct * n.y) + ca * n.z + r.x * fy - r.y * fx
            } else {
                sa * (st * f.x + ct * f.y) + ca * f.z
            }
        } else if revolute {
            let uy = n.y + r.z * f.x - r.x * f.z;
            let uz = n.z + r.x * f.y - r.y * f.x;
            sa * uy + ca * uz
        } else {
            sa * f.y + ca * f.z
        }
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

    #[test]
    fn rotations_match_matrices() {
        let (t, a) = (0.7f64, -1.3f64);
        let s = Step { st: t.sin(), ct: t.cos(), sa: a.sin(), ca: a.cos(), r: DVec3::new(0.1, 0.2, 0.3) };
        let v = DVec3::new(0.3, -1.1, 2.0);
        let i = DMat3::from_cols(DVec3::new(2.0, 0.1, 0.2), DVec3::new(0.1, 3.0, -0.3), DVec3::new(0.2, -0.3, 4.0));
        for modified in [false, true] {
            let r = rmat(&s, modified);
            let (rv, rtv, rir) = if modified {
                (s.rot::<true>(v), s.rot_t::<true>(v), s.rot_sym::<true>(&i))
            } else {
                (s.rot::<false>(v), s.rot_t::<false>(v), s.rot_sym::<false>(&i))
            };
            assert!((rv - r * v).length() < 1e-15);
            assert!((rtv - r.transpose() * v).length() < 1e-15);
            assert!((rir - r * i * r.transpose()).to_cols_array().iter().all(|e| e.abs() < 1e-14));
            let (f, n) = (DVec3::new(0.4, -0.9, 1.3), DVec3::new(-0.2, 0.5, 0.8));
            for revolute in [true, false] {
                let ((fp, np), p) = if modified {
                    (s.wrench_to_parent::<true>(f, n), s.projected_to_parent::<true>(f, n, revolute))
                } else {
                    (s.wrench_to_parent::<false>(f, n), s.projected_to_parent::<false>(f, n, revolute))
                };
                assert!((p - if revolute { np.z } else { fp.z }).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn shift_is_the_parallel_axis_theorem() {
        let (m, c) = (2.5, DVec3::new(0.1, -0.4, 0.3));
        let ic = DMat3::from_cols(DVec3::new(0.3, 0.01, 0.02), DVec3::new(0.01, 0.2, 0.0), DVec3::new(0.02, 0.0, 0.4));
        let r = DVec3::new(-0.5, 0.25, 1.0);
        let shifted = Body::from_com(m, c, ic).shift(r);
        let direct = Body::from_com(m, c + r, ic);
        assert!((shifted.h - direct.h).length() < 1e-15);
        assert!((shifted.i_o - direct.i_o).to_cols_array().iter().all(|e| e.abs() < 1e-14));
    }
}
