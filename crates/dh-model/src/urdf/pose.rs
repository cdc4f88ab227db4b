//! Poses: URDF `<origin xyz rpy>` ↔ rigid transforms, and the DH transform of one row.

use linalg::{DAffine3, DMat3, DVec3};

use crate::Convention;

/// The rotation of a URDF `rpy`: fixed axes X, Y, Z, i.e. `Rz(yaw)·Ry(pitch)·Rx(roll)`.
#[must_use]
pub(crate) fn rpy_to_mat3([roll, pitch, yaw]: [f64; 3]) -> DMat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    DMat3::from_cols(
        DVec3::new(cy * cp, sy * cp, -sp),
        DVec3::new(cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr),
        DVec3::new(cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr),
    )
}

/// `rpy` of a rotation matrix, accurate to rounding also at and near gimbal lock (pitch ±π/2):
/// yaw and pitch come from the first column, then roll from what remains, so that
/// `rpy_to_mat3(mat3_to_rpy(r))` reproduces `r` to a few ulps whatever the angles.
#[must_use]
pub(crate) fn mat3_to_rpy(r: &DMat3) -> [f64; 3] {
    let c0 = r.x_axis; // (cy·cp, sy·cp, −sp)
    let h = c0.x.hypot(c0.y);
    let pitch = (-c0.z).atan2(h);
    let yaw = if h > 0.0 { c0.y.atan2(c0.x) } else { 0.0 };
    // Rx(roll) = Ry(pitch)ᵀ · Rz(yaw)ᵀ · r
    let rest = (rpy_to_mat3([0.0, pitch, yaw])).transpose() * *r;
    let roll = rest.y_axis.z.atan2(rest.y_axis.y);
    [roll, pitch, yaw]
}

/// The transform of a URDF `<origin xyz rpy>`.
#[must_use]
pub(crate) fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> DAffine3 {
    DAffine3::from_mat3_translation(rpy_to_mat3(rpy), DVec3::from_array(xyz))
}

/// `A_i` of one DH row at DH variables `θ`, `d` (offset included): standard
/// `Rz(θ)·Tz(d)·Tx(a)·Rx(α)` or modified `Tx(a)·Rx(α)·Rz(θ)·Tz(d)`.
#[must_use]
pub(crate) fn dh_transform(convention: Convention, a: f64, alpha: f64, d: f64, theta: f64) -> DAffine3 {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    match convention {
        Convention::Standard => DAffine3::from_mat3_translation(
            DMat3::from_cols(
                DVec3::new(ct, st, 0.0),
                DVec3::new(-st * ca, ct * ca, sa),
                DVec3::new(st * sa, -ct * sa, ca),
            ),
            DVec3::new(a * ct, a * st, d),
        ),
        Convention::Modified => DAffine3::from_mat3_translation(
            DMat3::from_cols(
                DVec3::new(ct, st * ca, st * sa),
                DVec3::new(-st, ct * ca, ct * sa),
                DVec3::new(0.0, -sa, ca),
            ),
            DVec3::new(a, -sa * d, ca * d),
        ),
    }
}

/// The rigid inverse of a transform whose rotation is orthonormal (transpose, not inverse).
#[must_use]
pub(crate) fn rigid_inverse(t: &DAffine3) -> DAffine3 {
    let rt = t.matrix3.transpose();
    DAffine3::from_mat3_translation(rt, -(rt * t.translation))
}

#[cfg(test)]
mod tests {
    use super::*;
    use linalg::SplitMix64;

    fn max_diff(a: &DMat3, b: &DMat3) -> f64 {
        (*a - *b).to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn rpy_is_fixed_axes_xyz() {
        let (r, p, y) = (0.3, -1.1, 2.5);
        let want = DMat3::from_rotation_z(y) * DMat3::from_rotation_y(p) * DMat3::from_rotation_x(r);
        assert!(max_diff(&rpy_to_mat3([r, p, y]), &want) < 1e-15);
    }

    #[test]
    fn rpy_round_trips_everywhere_including_gimbal_lock() {
        let mut rng = SplitMix64::new(3);
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut worst = 0.0f64;
        for k in 0..20_000 {
            let mut rpy = [rng.uniform(-3.2, 3.2), rng.uniform(-1.6, 1.6), rng.uniform(-3.2, 3.2)];
            match k % 4 {
                0 => rpy[1] = half_pi * if k % 8 == 0 { 1.0 } else { -1.0 },
                1 => rpy[1] = half_pi - 1e-9 * rng.unit(),
                _ => {}
            }
            let m = rpy_to_mat3(rpy);
            let back = rpy_to_mat3(mat3_to_rpy(&m));
            worst = worst.max(max_diff(&m, &back));
        }
        assert!(worst < 2e-15, "{worst:e}");
        // DH rotations at exact multiples of π/2 (the common gimbal-lock case of DH origins)
        for conv in [Convention::Standard, Convention::Modified] {
            for i in -4..=4 {
                for j in -4..=4 {
                    let t = dh_transform(conv, 0.1, f64::from(i) * half_pi, 0.2, f64::from(j) * half_pi);
                    let back = rpy_to_mat3(mat3_to_rpy(&t.matrix3));
                    assert!(max_diff(&t.matrix3, &back) < 2e-15);
                }
            }
        }
    }

    #[test]
    fn dh_transforms_are_the_textbook_products() {
        let (a, alpha, d, theta) = (0.3, 0.7, -0.2, 1.9);
        let tz = DAffine3::from_translation(DVec3::Z * d);
        let tx = DAffine3::from_translation(DVec3::X * a);
        let rz = DAffine3::from_rotation_z(theta);
        let rx = DAffine3::from_rotation_x(alpha);
        let std_want = rz * tz * tx * rx;
        let mod_want = tx * rx * rz * tz;
        let close = |a: &DAffine3, b: &DAffine3| {
            max_diff(&a.matrix3, &b.matrix3) < 1e-15 && (a.translation - b.translation).length() < 1e-15
        };
        assert!(close(&dh_transform(Convention::Standard, a, alpha, d, theta), &std_want));
        assert!(close(&dh_transform(Convention::Modified, a, alpha, d, theta), &mod_want));
    }
}
