//! Closed-form Lagrangian model of the 3-link planar arm (the seed's Question 3), an
//! independent check of the recursive algorithms.
//!
//! # Derivation
//! Joint i turns about the z axis (all axes parallel); with θ_i = q_i + offset_i the
//! absolute link angles are φ_1 = θ_1, φ_2 = θ_1 + θ_2, φ_3 = θ_1 + θ_2 + θ_3, i.e. φ = T·θ
//! with T the lower-triangular matrix of ones. With u(φ) = (cos φ, sin φ) and
//! e(φ) = (−sin φ, cos φ), the centre of mass of link k is
//! `p_k = Σ_{a<k} l_a·u(φ_a) + lc_k·u(φ_k)` and its velocity
//! `v_k = Σ_{a<k} l_a·φ̇_a·e(φ_a) + lc_k·φ̇_k·e(φ_k)`. Because `e(φ_a)·e(φ_b) = cos(φ_a − φ_b)`,
//! the kinetic energy `K = Σ_k ½·m_k·|v_k|² + ½·I_k·φ̇_k²` is
//!
//! `K = ½·Σ_a A_a·φ̇_a² + Σ_{a<b} B_ab·cos(φ_b − φ_a)·φ̇_a·φ̇_b`,
//!
//! `A_1 = I_1 + m_1·lc_1² + (m_2 + m_3)·l_1²`, `A_2 = I_2 + m_2·lc_2² + m_3·l_2²`,
//! `A_3 = I_3 + m_3·lc_3²`, `B_12 = (m_2·lc_2 + m_3·l_2)·l_1`, `B_13 = m_3·lc_3·l_1`,
//! `B_23 = m_3·lc_3·l_2` (every mass at its own centre of mass: the seed's KE puts the
//! masses at the link tips, a slip). The potential energy in the planar gravity g = (g_x, g_y) is
//!
//! `P = −Σ_k m_k·g·p_k = −Σ_a K_a·g·u(φ_a)`, `K_1 = m_1·lc_1 + (m_2 + m_3)·l_1`,
//! `K_2 = m_2·lc_2 + m_3·l_2`, `K_3 = m_3·lc_3`
//!
//! (link 3 with m_3: the seed's total uses m_2 there, a slip). Lagrange's equations
//! `d/dt ∂L/∂φ̇ − ∂L/∂φ = Q_φ`, L = K − P, give per pair (a < b), with Δ = φ_b − φ_a, the
//! velocity terms `−B_ab·sin Δ·φ̇_b²` in Q_a and `+B_ab·sin Δ·φ̇_a²` in Q_b, and the gravity
//! terms `K_a·(g_x·sin φ_a − g_y·cos φ_a)`. The joint torques are `τ = Tᵀ·Q_φ`
//! (τ_3 = Q_3, τ_2 = Q_2 + Q_3, τ_1 = Q_1 + Q_2 + Q_3), so with c_2 = cos θ_2, c_3 = cos θ_3,
//! c_23 = cos(θ_2 + θ_3) (s likewise), M = Tᵀ·M_φ·T:
//!
//! ```text
//! M11 = A1 + A2 + A3 + 2·B12·c2 + 2·B13·c23 + 2·B23·c3
//! M12 = A2 + A3 + B12·c2 + B13·c23 + 2·B23·c3      M13 = A3 + B13·c23 + B23·c3
//! M22 = A2 + A3 + 2·B23·c3                          M23 = A3 + B23·c3          M33 = A3
//! H1 = −B12·s2·φ̇2² − B13·s23·φ̇3²,  H2 = B12·s2·φ̇1² − B23·s3·φ̇3²,  H3 = B13·s23·φ̇1² + B23·s3·φ̇2²
//! C(q,q̇)·q̇ = (H1 + H2 + H3, H2 + H3, H3),   φ̇ = (q̇1, q̇1 + q̇2, q̇1 + q̇2 + q̇3)
//! G_φa = K_a·(g_x·sin φ_a − g_y·cos φ_a),   G(q) = (G_φ1 + G_φ2 + G_φ3, G_φ2 + G_φ3, G_φ3)
//! ```

use dh_model::{Convention, Robot};

use crate::DynamicsError;

/// A 3-link planar arm of revolute joints about parallel axes: link lengths, masses,
/// centre-of-mass distances and inertias about the centre of mass, in-plane gravity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planar3 {
    /// Link lengths l_i (m): joint i to joint i + 1.
    pub length: [f64; 3],
    /// Link masses m_i (kg).
    pub mass: [f64; 3],
    /// Distances lc_i (m) from joint i to the centre of mass of link i, along the link.
    pub com: [f64; 3],
    /// Moments of inertia I_i (kg·m²) of link i about the axis through its centre of mass
    /// parallel to the joint axes (I_zz).
    pub inertia: [f64; 3],
    /// Offsets added to q (rad): θ_i = q_i + offset_i.
    pub offset: [f64; 3],
    /// Gravitational acceleration (m/s²) in the plane of motion, in base-frame x, y.
    pub gravity: [f64; 2],
}

impl Planar3 {
    /// The closed-form model of a robot that is such an arm: 3 revolute joints, standard DH
    /// with α = 0 (parallel z axes), every link's centre of mass on its link's x axis
    /// (com y = 0 in frame {i}; com z and d are along the axes and do not matter).
    /// Rotors are ignored: the model is the rigid links' (`Motors::None`).
    ///
    /// # Errors
    /// [`DynamicsError::Unsupported`] naming what does not fit.
    pub fn from_robot(robot: &Robot) -> Result<Self, DynamicsError> {
        let unsupported = |feature| Err(DynamicsError::Unsupported { algorithm: "Planar3::from_robot", feature });
        if robot.dof() != 3 {
            return unsupported("a joint count other than 3");
        }
        if robot.convention() != Convention::Standard {
            return unsupported("modified DH");
        }
        let j = robot.joints();
        if j.iter().any(|j| !j.is_revolute()) {
            return unsupported("prismatic joints");
        }
        if j.iter().any(|j| j.alpha() != 0.0) {
            return unsupported("non-parallel joint axes (alpha != 0)");
        }
        if j.iter().any(|j| j.link().com.y != 0.0) {
            return unsupported("a centre of mass off the link's x axis");
        }
        let g = robot.base().matrix3.transpose() * robot.gravity();
        Ok(Self {
            length: [j[0].a(), j[1].a(), j[2].a()],
            mass: [j[0].link().mass, j[1].link().mass, j[2].link().mass],
            // frame {i} sits at the distal end of link i: com x = lc_i − l_i
            com: [j[0].a() + j[0].link().com.x, j[1].a() + j[1].link().com.x, j[2].a() + j[2].link().com.x],
            inertia: [j[0].link().inertia.z_axis.z, j[1].link().inertia.z_axis.z, j[2].link().inertia.z_axis.z],
            offset: [j[0].offset(), j[1].offset(), j[2].offset()],
            gravity: [g.x, g.y],
        })
    }

    /// (A_1, A_2, A_3, B_12, B_13, B_23) of the module doc.
    fn coefficients(&self) -> ([f64; 3], [f64; 3]) {
        let ([l1, l2, _], [m1, m2, m3], [c1, c2, c3], [i1, i2, i3]) = (self.length, self.mass, self.com, self.inertia);
        let a = [i1 + m1 * c1 * c1 + (m2 + m3) * l1 * l1, i2 + m2 * c2 * c2 + m3 * l2 * l2, i3 + m3 * c3 * c3];
        let b = [(m2 * c2 + m3 * l2) * l1, m3 * c3 * l1, m3 * c3 * l2];
        (a, b)
    }

    fn angles(&self, q: &[f64; 3]) -> [f64; 3] {
        [q[0] + self.offset[0], q[1] + self.offset[1], q[2] + self.offset[2]]
    }

    /// Joint-space inertia matrix M(q) (3 × 3, rows), `q` in rad.
    #[must_use]
    pub fn mass_matrix(&self, q: &[f64; 3]) -> [[f64; 3]; 3] {
        let ([a1, a2, a3], [b12, b13, b23]) = self.coefficients();
        let t = self.angles(q);
        let (c2, c3, c23) = (t[1].cos(), t[2].cos(), (t[1] + t[2]).cos());
        let m11 = a1 + a2 + a3 + 2.0 * (b12 * c2 + b13 * c23 + b23 * c3);
        let m12 = a2 + a3 + b12 * c2 + b13 * c23 + 2.0 * b23 * c3;
        let m13 = a3 + b13 * c23 + b23 * c3;
        let m22 = a2 + a3 + 2.0 * b23 * c3;
        let m23 = a3 + b23 * c3;
        [[m11, m12, m13], [m12, m22, m23], [m13, m23, a3]]
    }

    /// Coriolis and centrifugal torques C(q,q̇)·q̇ (N·m).
    #[must_use]
    pub fn coriolis_torques(&self, q: &[f64; 3], qd: &[f64; 3]) -> [f64; 3] {
        let (_, [b12, b13, b23]) = self.coefficients();
        let t = self.angles(q);
        let (s2, s3, s23) = (t[1].sin(), t[2].sin(), (t[1] + t[2]).sin());
        let p1 = qd[0];
        let p2 = p1 + qd[1];
        let p3 = p2 + qd[2];
        let h1 = -b12 * s2 * p2 * p2 - b13 * s23 * p3 * p3;
        let h2 = b12 * s2 * p1 * p1 - b23 * s3 * p3 * p3;
        let h3 = b13 * s23 * p1 * p1 + b23 * s3 * p2 * p2;
        [h1 + h2 + h3, h2 + h3, h3]
    }

    /// Gravity torques G(q) = ∂P/∂q (N·m).
    #[must_use]
    pub fn gravity_torques(&self, q: &[f64; 3]) -> [f64; 3] {
        let k = self.first_moments();
        let phi = self.absolute_angles(q);
        let [gx, gy] = self.gravity;
        let g: [f64; 3] = std::array::from_fn(|a| k[a] * (gx * phi[a].sin() - gy * phi[a].cos()));
        [g[0] + g[1] + g[2], g[1] + g[2], g[2]]
    }

    /// Inverse dynamics τ = M(q)·q̈ + C(q,q̇)·q̇ + G(q) (N·m).
    #[must_use]
    pub fn inverse_dynamics(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> [f64; 3] {
        let m = self.mass_matrix(q);
        let h = self.coriolis_torques(q, qd);
        let g = self.gravity_torques(q);
        std::array::from_fn(|i| m[i][0] * qdd[0] + m[i][1] * qdd[1] + m[i][2] * qdd[2] + h[i] + g[i])
    }

    /// Kinetic energy K (J).
    #[must_use]
    pub fn kinetic_energy(&self, q: &[f64; 3], qd: &[f64; 3]) -> f64 {
        let m = self.mass_matrix(q);
        (0..3).map(|i| (0..3).map(|j| 0.5 * qd[i] * m[i][j] * qd[j]).sum::<f64>()).sum()
    }

    /// Potential energy P = −Σ m_k·g·p_k (J), zero with every centre of mass at the base origin.
    #[must_use]
    pub fn potential_energy(&self, q: &[f64; 3]) -> f64 {
        let k = self.first_moments();
        let phi = self.absolute_angles(q);
        let [gx, gy] = self.gravity;
        -(0..3).map(|a| k[a] * (gx * phi[a].cos() + gy * phi[a].sin())).sum::<f64>()
    }

    /// The Lagrangian L = K − P (J).
    #[must_use]
    pub fn lagrangian(&self, q: &[f64; 3], qd: &[f64; 3]) -> f64 {
        self.kinetic_energy(q, qd) - self.potential_energy(q)
    }

    fn first_moments(&self) -> [f64; 3] {
        let ([l1, l2, _], [m1, m2, m3], [c1, c2, c3]) = (self.length, self.mass, self.com);
        [m1 * c1 + (m2 + m3) * l1, m2 * c2 + m3 * l2, m3 * c3]
    }

    fn absolute_angles(&self, q: &[f64; 3]) -> [f64; 3] {
        let t = self.angles(q);
        [t[0], t[0] + t[1], t[0] + t[1] + t[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DynamicsWorkspace, Motors, RneaOptions, crba, potential_energy, rnea};
    use dh_model::{PlanarParams, planar_spec};
    use test_kit::{SplitMix64, max_rel_err, random_vector};

    /// A planar arm with random lengths, masses, centres of mass, inertias, offsets and
    /// in-plane gravity (plus off-plane inertia entries and com z that must not matter).
    fn random_arm(rng: &mut SplitMix64) -> Robot {
        let mut spec = planar_spec(3, PlanarParams::default());
        for j in &mut spec.joints {
            let l = rng.uniform(0.2, 2.0);
            let lc = rng.uniform(0.0, l);
            j.a = l;
            j.d = rng.uniform(-0.3, 0.3);
            j.offset = rng.uniform(-1.0, 1.0);
            let (ixx, iyy) = (rng.uniform(0.1, 1.0), rng.uniform(0.1, 1.0));
            let izz = rng.uniform((ixx - iyy).abs() + 0.05, ixx + iyy);
            *j = j.clone().with_inertia(
                rng.uniform(0.5, 8.0),
                [lc - l, 0.0, rng.uniform(-0.2, 0.2)],
                [[ixx, 0.01, 0.02], [0.01, iyy, -0.01], [0.02, -0.01, izz]],
            );
        }
        spec.gravity = vec![rng.uniform(-5.0, 5.0), rng.uniform(-10.0, 10.0), rng.uniform(-3.0, 3.0)];
        Robot::new(&spec).unwrap()
    }

    #[test]
    fn closed_form_equals_rnea_and_crba() {
        let mut rng = SplitMix64::new(3);
        let mut robots = vec![Robot::builtin("planar3").unwrap()];
        robots.extend((0..20).map(|_| random_arm(&mut rng)));
        for robot in &robots {
            let arm = Planar3::from_robot(robot).unwrap();
            let mut ws = DynamicsWorkspace::new(robot);
            for _ in 0..20 {
                let q: [f64; 3] = random_vector(3, -3.2, 3.2, &mut rng).try_into().unwrap();
                let qd: [f64; 3] = random_vector(3, -2.0, 2.0, &mut rng).try_into().unwrap();
                let qdd: [f64; 3] = random_vector(3, -2.0, 2.0, &mut rng).try_into().unwrap();
                let tau = rnea(robot, &mut ws, &q, &qd, &qdd, RneaOptions::RIGID).unwrap();
                let e = max_rel_err(&arm.inverse_dynamics(&q, &qd, &qdd), tau);
                assert!(e < 1e-12, "tau {e:e}");
                let g = rnea(robot, &mut ws, &q, &[0.0; 3], &[0.0; 3], RneaOptions::RIGID).unwrap();
                assert!(max_rel_err(&arm.gravity_torques(&q), g) < 1e-12);
                let no_gravity = RneaOptions { gravity: false, ..RneaOptions::RIGID };
                let h = rnea(robot, &mut ws, &q, &qd, &[0.0; 3], no_gravity).unwrap();
                assert!(max_rel_err(&arm.coriolis_torques(&q, &qd), h) < 1e-12);
                let m = crba(robot, &mut ws, &q, Motors::None).unwrap();
                let mc = arm.mass_matrix(&q);
                let (a, b): (Vec<f64>, Vec<f64>) = (0..9).map(|k| (mc[k / 3][k % 3], m[(k / 3, k % 3)])).unzip();
                assert!(max_rel_err(&a, &b) < 1e-12);
                // potential energies agree up to the base-frame constant (identity base here)
                let p = potential_energy(robot, &mut ws, &q, Motors::None).unwrap();
                let gz = robot.gravity().z;
                let z_moment: f64 = robot.joints().iter().map(|j| j.link().mass * (j.d() + j.link().com.z)).sum();
                let cum_z: f64 = {
                    // z of com k = Σ_{a≤k} d_a + com_z,k
                    let d: Vec<f64> = robot.joints().iter().map(|j| j.d()).collect();
                    robot.joints().iter().enumerate().map(|(k, j)| j.link().mass * d[..k].iter().sum::<f64>()).sum()
                };
                let expected = arm.potential_energy(&q) - gz * (z_moment + cum_z);
                assert!((p - expected).abs() < 1e-12 * (1.0 + p.abs()), "{p} vs {expected}");
            }
        }
    }

    #[test]
    fn lagrange_equations_hold_numerically() {
        // d/dt ∂L/∂q̇ − ∂L/∂q = τ, differentiated by central differences along a motion
        let robot = Robot::builtin("planar3").unwrap();
        let arm = Planar3::from_robot(&robot).unwrap();
        let (q, qd, qdd) = ([0.3, -0.7, 1.1], [0.5, -1.2, 0.8], [0.4, 0.9, -1.5]);
        let h = 1e-5;
        let dl_dqd = |q: &[f64; 3], qd: &[f64; 3], i: usize| {
            let (mut p, mut m) = (*qd, *qd);
            p[i] += h;
            m[i] -= h;
            (arm.lagrangian(q, &p) - arm.lagrangian(q, &m)) / (2.0 * h)
        };
        let tau = arm.inverse_dynamics(&q, &qd, &qdd);
        for i in 0..3 {
            let at = |t: f64| {
                let qt: [f64; 3] = std::array::from_fn(|k| q[k] + qd[k] * t + 0.5 * qdd[k] * t * t);
                let qdt: [f64; 3] = std::array::from_fn(|k| qd[k] + qdd[k] * t);
                dl_dqd(&qt, &qdt, i)
            };
            let ddt = (at(h) - at(-h)) / (2.0 * h);
            let (mut qp, mut qm) = (q, q);
            qp[i] += h;
            qm[i] -= h;
            let dl_dq = (arm.lagrangian(&qp, &qd) - arm.lagrangian(&qm, &qd)) / (2.0 * h);
            assert!((ddt - dl_dq - tau[i]).abs() < 1e-4 * (1.0 + tau[i].abs()), "joint {i}");
        }
    }

    #[test]
    fn robots_that_are_not_such_an_arm_are_refused() {
        for name in ["puma560", "panda", "planar20"] {
            let r = Robot::builtin(name).unwrap();
            assert!(matches!(Planar3::from_robot(&r), Err(DynamicsError::Unsupported { .. })));
        }
    }
}
