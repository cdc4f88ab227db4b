//! Dynamics across crates: rnea-dynamics against the reference files (through dh-model's
//! loader and the test kit's key map) and against quantities computed independently from
//! kinematics' world-frame FK and Jacobians.

use dh_model::{Convention, Robot, RotorModel};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::{DMat3, DVec3};
use rnea_dynamics::{
    DynamicsWorkspace, EndEffectorWrench, Motors, RneaOptions, crba, kinetic_energy, rnea, rnea_with_wrench,
};
use test_kit::quantity::{Tol, check_reference, ways};
use test_kit::{SplitMix64, max_rel_err, random_configuration, random_vector};

/// Every dynamics quantity of every reference file, every case, by every algorithm that
/// computes it (M and M_rigid by CRBA and by RNEA columns).
#[test]
fn reference_files_every_case_every_quantity() {
    let keys = ["tau", "tau_rigid", "M", "M_rigid", "gravity_torque", "coriolis_torque", "kinetic_energy"];
    let checked: usize =
        keys.iter().flat_map(|&key| ways(key).iter().map(move |&via| check_reference(key, via, Tol::Rel(1e-10)))).sum();
    assert_eq!(checked, 8 * 20 * 8 + 3 * 20);
}

/// Kinetic energy of every link and rotor from world-frame FK: link velocities from the
/// joint axes and points (no recursion), rotor spin per the ROTORS paragraph.
fn kinetic_energy_from_fk(robot: &Robot, q: &[f64], qd: &[f64], motors: Motors) -> f64 {
    let mut kws = KinematicsWorkspace::new(robot);
    forward_kinematics(robot, &mut kws, q).unwrap();
    let (frames, axes, points) = (kws.frames(), kws.joint_axes(), kws.joint_points());
    let joints = robot.joints();
    // velocity of a point carried by the body that joints 0..k move, and that body's ω
    let point_velocity = |p: DVec3, k: usize| -> DVec3 {
        (0..k)
            .map(|j| if joints[j].is_revolute() { axes[j].cross(p - points[j]) * qd[j] } else { axes[j] * qd[j] })
            .sum()
    };
    let omega = |k: usize| -> DVec3 { (0..k).filter(|&j| joints[j].is_revolute()).map(|j| axes[j] * qd[j]).sum() };
    let mut t = 0.0;
    for (i, j) in joints.iter().enumerate() {
        // link i is attached to frame {i+1}
        let f = &frames[i + 1];
        let l = j.link();
        let v = point_velocity(f.transform_point3(l.com), i + 1);
        let w = omega(i + 1);
        let inertia: DMat3 = f.matrix3 * l.inertia * f.matrix3.transpose();
        t += 0.5 * l.mass * v.dot(v) + 0.5 * w.dot(inertia * w);
        if motors == Motors::Model {
            // rotor i on link i − 1, centre on joint i's axis
            let d = j.drive();
            let p = match robot.convention() {
                Convention::Standard => frames[i].translation,
                Convention::Modified => frames[i].transform_point3(DVec3::new(j.a(), 0.0, 0.0)),
            };
            let vm = point_velocity(p, i);
            let spin = match robot.rotor_model() {
                RotorModel::Reflected => d.gear_ratio * qd[i],
                RotorModel::Full => axes[i].dot(omega(i)) + d.gear_ratio * qd[i],
            };
            t += 0.5 * d.motor_mass * vm.dot(vm) + 0.5 * d.motor_inertia * spin * spin;
        }
    }
    t
}

fn random_robots() -> Vec<Robot> {
    let mut v = test_kit::random_robots(24);
    v.extend(["puma560", "stanford", "panda", "pendulum1", "pendulum3"].map(|n| Robot::builtin(n).unwrap()));
    v
}

#[test]
fn half_qd_m_qd_is_the_kinetic_energy_of_every_body_from_fk() {
    let mut rng = SplitMix64::new(11);
    for robot in random_robots() {
        let n = robot.dof();
        let mut ws = DynamicsWorkspace::new(&robot);
        for _ in 0..10 {
            let q = random_configuration(&robot, &mut rng);
            let qd = random_vector(n, -2.0, 2.0, &mut rng);
            for motors in [Motors::None, Motors::Model] {
                let want = kinetic_energy_from_fk(&robot, &q, &qd, motors);
                let m = crba(&robot, &mut ws, &q, motors).unwrap();
                let quad: f64 = (0..n).map(|i| (0..n).map(|j| 0.5 * qd[i] * m[(i, j)] * qd[j]).sum::<f64>()).sum();
                assert!((quad - want).abs() < 1e-12 * (1.0 + want), "{} {motors:?}: {quad} vs {want}", robot.name());
                let t = kinetic_energy(&robot, &mut ws, &q, &qd, motors).unwrap();
                assert!((t - want).abs() < 1e-12 * (1.0 + want), "{} {motors:?}: {t} vs {want}", robot.name());
            }
        }
    }
}

#[test]
fn end_effector_wrench_adds_jacobian_transpose_times_wrench() {
    let mut rng = SplitMix64::new(12);
    for robot in random_robots() {
        let n = robot.dof();
        let mut ws = DynamicsWorkspace::new(&robot);
        let mut kws = KinematicsWorkspace::new(&robot);
        for _ in 0..5 {
            let q = random_configuration(&robot, &mut rng);
            let qd = random_vector(n, -2.0, 2.0, &mut rng);
            let qdd = random_vector(n, -2.0, 2.0, &mut rng);
            let w = random_vector(6, -10.0, 10.0, &mut rng);
            let wrench =
                EndEffectorWrench { force: DVec3::new(w[0], w[1], w[2]), moment: DVec3::new(w[3], w[4], w[5]) };
            let base = rnea(&robot, &mut ws, &q, &qd, &qdd, RneaOptions::FULL).unwrap().to_vec();
            let with = rnea_with_wrench(&robot, &mut ws, &q, &qd, &qdd, RneaOptions::FULL, &wrench).unwrap().to_vec();
            let j = jacobian(&robot, &mut kws, &q).unwrap();
            let want: Vec<f64> = (0..n).map(|c| base[c] + (0..6).map(|r| j[(r, c)] * w[r]).sum::<f64>()).collect();
            assert!(max_rel_err(&with, &want) < 1e-12, "{}", robot.name());
        }
    }
    let r = Robot::builtin("puma560").unwrap();
    let mut ws = DynamicsWorkspace::new(&r);
    let bad = EndEffectorWrench { force: DVec3::new(0.0, f64::NAN, 0.0), moment: DVec3::ZERO };
    assert!(rnea_with_wrench(&r, &mut ws, &[0.0; 6], &[0.0; 6], &[0.0; 6], RneaOptions::FULL, &bad).is_err());
}
