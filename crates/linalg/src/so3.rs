//! Exponential and logarithm of rotations (axis–angle vectors).

use crate::{DMat3, DVec3};

/// Rotation matrix of the axis–angle vector `w` (Rodrigues' formula): a rotation by `|w|`
/// radians about `w / |w|`.
#[must_use]
pub fn so3_exp(w: DVec3) -> DMat3 {
    let theta = w.length();
    if theta < 1e-12 {
        // first-order: I + [w]x
        return DMat3::from_cols(DVec3::new(1.0, w.z, -w.y), DVec3::new(-w.z, 1.0, w.x), DVec3::new(w.y, -w.x, 1.0));
    }
    DMat3::from_axis_angle(w / theta, theta)
}

/// Axis–angle vector of the rotation `r` (the inverse of [`so3_exp`] for angles in [0, π]):
/// `so3_exp(so3_log(r)) == r`, `|so3_log(r)| ∈ [0, π]`.
///
/// Accurate near the identity (first-order series) and near π (axis from the symmetric part).
/// `r` must be a rotation matrix; the result is unspecified otherwise.
#[must_use]
pub fn so3_log(r: &DMat3) -> DVec3 {
    let (x, y, z) = (r.x_axis, r.y_axis, r.z_axis);
    // r[(row, col)]: x_axis is column 0
    let trace = x.x + y.y + z.z;
    let cos = ((trace - 1.0) * 0.5).clamp(-1.0, 1.0);
    // vee of the skew part: (r32 - r23, r13 - r31, r21 - r12)
    let v = DVec3::new(y.z - z.y, z.x - x.z, x.y - y.x);
    let sin: f64 = 0.5 * v.length();
    let theta = sin.atan2(cos);
    if theta < 1e-6 {
        // θ/(2 sin θ) ≈ 1/2 + θ²/12
        return v * (0.5 + theta * theta / 12.0);
    }
    if cos > -0.99 {
        return v * (theta / (2.0 * sin));
    }
    // near π: r = I + sinθ[k]x + (1-cosθ) (k kᵀ - I) → k kᵀ = (r + rᵀ)/2 - cosθ I) / (1 - cosθ)
    let s = 1.0 - cos;
    let diag = DVec3::new((x.x - cos) / s, (y.y - cos) / s, (z.z - cos) / s);
    let k = if diag.x >= diag.y && diag.x >= diag.z {
        let kx = diag.x.max(0.0).sqrt();
        DVec3::new(kx, (x.y + y.x) / (2.0 * s * kx), (x.z + z.x) / (2.0 * s * kx))
    } else if diag.y >= diag.z {
        let ky = diag.y.max(0.0).sqrt();
        DVec3::new((x.y + y.x) / (2.0 * s * ky), ky, (y.z + z.y) / (2.0 * s * ky))
    } else {
        let kz = diag.z.max(0.0).sqrt();
        DVec3::new((x.z + z.x) / (2.0 * s * kz), (y.z + z.y) / (2.0 * s * kz), kz)
    };
    let k = k.normalize();
    // fix the sign with the skew part (sin θ k = v/2)
    let k = if k.dot(v) < 0.0 { -k } else { k };
    k * theta
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    #[test]
    fn exp_log_round_trip_all_angles() {
        let mut rng = StdRng::seed_from_u64(7);
        for i in 0..2000 {
            let axis =
                DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                    .normalize();
            let angle = match i % 4 {
                0 => rng.random_range(0.0..1e-7),
                1 => std::f64::consts::PI - rng.random_range(0.0..1e-6),
                _ => rng.random_range(0.0..std::f64::consts::PI),
            };
            let w = axis * angle;
            let r = so3_exp(w);
            let w2 = so3_log(&r);
            let r2 = so3_exp(w2);
            let err = (r2 - r).to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(err < 1e-12, "angle {angle}: rotation error {err}");
            if angle < 3.0 {
                assert!((w2 - w).length() < 1e-10, "angle {angle}: {w2} vs {w}");
            }
        }
    }

    #[test]
    fn identity_is_zero() {
        assert_eq!(so3_log(&DMat3::IDENTITY), DVec3::ZERO);
    }
}
