//! Forward dynamics and simulation across crates: reference files through every FD method,
//! the seed's pendulum experiments, energy conservation and the friction energy balance.

use std::f64::consts::{FRAC_PI_2, PI};

use dh_model::Robot;
use fdyn_sim::{FdMethod, Integrator, RneaOptions, SimError, SimOptions, Simulator, Trajectory, ZeroTorque};
use rnea_dynamics::{DynamicsWorkspace, Motors, aba_supports, gravity_torques, rnea};
use test_kit::quantity::{Checked, Tol, Via, for_each_case};
use test_kit::{SplitMix64, max_rel_err, random_configuration, random_vector};

#[test]
fn fd_methods_match_every_reference_case() {
    let mut checked = 0;
    for_each_case(|case, eval| {
        let mut dws = DynamicsWorkspace::new(case.robot);
        let c = case.data;
        for (opts, key) in [(RneaOptions::FULL, "qdd_fd"), (RneaOptions::RIGID, "qdd_fd_rigid")] {
            for method in [FdMethod::RneaColumns, FdMethod::Crba, FdMethod::Aba] {
                if method == FdMethod::Aba && !aba_supports(case.robot, opts) {
                    continue;
                }
                let Checked::Passed(got) = eval.check(case, key, Via::ForwardDynamics(method), Tol::Rel(1e-10)) else {
                    panic!("{}: {method:?} computes nothing", case.at(key));
                };
                let back = rnea(case.robot, &mut dws, &c.q, &c.qd, &got.values, opts).unwrap();
                assert!(max_rel_err(back, &c.tau_in) < 1e-10, "{}: {method:?} round trip", case.at(key));
                checked += 1;
            }
        }
    });
    // 8 files × 20 cases × (3 + 3) methods, less ABA on the two files with the coupled full rotor model
    assert_eq!(checked, 8 * 20 * 6 - 2 * 20);
}

/// Wraps an angle to (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}

fn assert_energy_never_increases(tr: &Trajectory, tol: f64) {
    for k in 1..tr.len() {
        let (e0, e1) = (tr.total_energy(k - 1), tr.total_energy(k));
        assert!(e1 <= e0 + tol, "energy rose from {e0} to {e1} at t = {}", tr.time(k));
    }
}

/// Runs a seed pendulum from q = 0, q̇ = 0, τ = 0 with RK4 and checks that it ends at rest,
/// hanging down, inside the band that Coulomb friction allows: every gravity torque within the
/// Coulomb level 0.9 N·m (the only configurations where static friction can hold the arm).
fn pendulum_comes_to_rest(name: &str, dt: f64, duration: f64) -> (Robot, Trajectory) {
    let robot = Robot::builtin(name).unwrap();
    let n = robot.dof();
    let opts = SimOptions { dt, duration, record_every: (1.0 / dt) as usize, ..SimOptions::default() };
    let mut sim = Simulator::new(&robot, opts).unwrap();
    // the full rotor model couples rotors 2…n with their links: ABA cannot, CRBA can
    let expected = if robot.has_rotor_coupling() { FdMethod::Crba } else { FdMethod::Aba };
    assert_eq!(sim.fd_method(), expected);
    let tr = sim.simulate(&vec![0.0; n], &vec![0.0; n], &mut ZeroTorque).unwrap();
    let last = tr.last();
    assert!(sim.stuck().iter().all(|s| *s), "{name} not at rest: stuck {:?}", sim.stuck());
    assert!(tr.qd(last).iter().all(|v| *v == 0.0));
    let q = tr.q(last).to_vec();
    let mut ws = DynamicsWorkspace::new(&robot);
    let g = gravity_torques(&robot, &mut ws, &q, Motors::Model).unwrap();
    for (i, gi) in g.iter().enumerate() {
        assert!(gi.abs() <= 0.9 + 1e-9, "{name}: gravity torque {gi} of joint {} beyond the Coulomb level", i + 1);
    }
    // once at rest, it stays exactly there (no chattering)
    let rest_from = (0..tr.len()).find(|&k| tr.qd(k).iter().all(|v| *v == 0.0) && k > 0).unwrap();
    for k in rest_from..tr.len() {
        assert_eq!(tr.q(k), tr.q(last), "{name} moved after coming to rest");
    }
    assert!(tr.time(rest_from) < duration - 10.0, "{name} came to rest too late to be sure");
    // friction only removes energy; the loss equals the friction work
    assert_energy_never_increases(&tr, 1e-9);
    let e0 = tr.total_energy(0);
    let balance = tr.total_energy(last) + tr.dissipated(last) - e0;
    assert!(balance.abs() < 1e-8 * tr.dissipated(last), "{name}: energy balance {balance:e} J");
    (robot, tr)
}

#[test]
fn seed_pendulum1_comes_to_rest_hanging_down() {
    let (_, tr) = pendulum_comes_to_rest("pendulum1", 1e-3, 250.0);
    // band: |m·g·l_c·sin δ| ≤ Tc, m·g·l_c = 5·9.81·1 N·m ⇒ |δ| ≤ asin(0.9/49.05) = 0.01835 rad
    let band = (0.9f64 / 49.05).asin();
    let d = tr.q(tr.last())[0] + FRAC_PI_2;
    assert!(d.abs() <= band + 1e-12, "q1 + π/2 = {d}");
}

#[test]
fn seed_pendulum3_comes_to_rest_hanging_down() {
    let (_, tr) = pendulum_comes_to_rest("pendulum3", 2e-3, 600.0);
    // band from the three gravity torques (rotor masses included), linearised about hanging down:
    // |δ3| ≤ 0.0184, |q2| ≤ 0.0155, |q1 + π/2| ≤ 0.0082 (δ_i the absolute link angles' deviations)
    let q = tr.q(tr.last());
    assert!((q[0] + FRAC_PI_2).abs() <= 0.0083, "q = {q:?}");
    assert!(wrap(q[1]).abs() <= 0.0156, "q = {q:?}");
    assert!(wrap(q[2]).abs() <= 0.026, "q = {q:?}");
}

/// The seed's own loop and step: semi-implicit Euler, Δt = 0.5 s, M from RNEA columns.
/// pendulum1 (ω = √(49.05/65) ≈ 0.87 rad/s, ω·Δt ≈ 0.43 < 2) stays stable and comes to rest in
/// the band, with the O(ω·Δt) energy error of a first-order method (bounded: less than 20 % of
/// the 49 J swing above the initial energy); pendulum3 gains energy and diverges: the run stops
/// with a typed error instead of writing garbage.
#[test]
fn seed_step_half_second_semi_implicit_euler() {
    let p1 = Robot::builtin("pendulum1").unwrap();
    let mut sim = Simulator::new(&p1, SimOptions::seed(600.0)).unwrap();
    assert_eq!(sim.fd_method(), FdMethod::RneaColumns);
    let tr = sim.simulate(&[0.0], &[0.0], &mut ZeroTorque).unwrap();
    let last = tr.last();
    assert!(sim.stuck()[0]);
    assert!((tr.q(last)[0] + FRAC_PI_2).abs() <= (0.9f64 / 49.05).asin());
    let e_max = (0..tr.len()).map(|k| tr.total_energy(k)).fold(f64::MIN, f64::max);
    assert!(e_max < 0.2 * 49.05, "energy error {e_max} J beyond O(ω·Δt) of the 49 J swing");
    assert!(e_max > 0.01, "Δt = 0.5 s cannot be that accurate: {e_max} J");

    let p3 = Robot::builtin("pendulum3").unwrap();
    let mut sim = Simulator::new(&p3, SimOptions::seed(600.0)).unwrap();
    match sim.simulate(&[0.0; 3], &[0.0; 3], &mut ZeroTorque) {
        Err(SimError::NonFinite { step, time, .. }) => {
            assert!(step > 5 && step < 200, "diverged at step {step}");
            assert!((time - (step - 1) as f64 * 0.5).abs() < 1e-12);
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

fn energy_drift(robot: &Robot, integrator: Integrator, dt: f64, duration: f64, seed: u64) -> f64 {
    let n = robot.dof();
    let mut rng = SplitMix64::new(seed);
    let q0 = random_configuration(robot, &mut rng);
    let qd0 = random_vector(n, -1.0, 1.0, &mut rng);
    let opts = SimOptions {
        integrator,
        dt,
        duration,
        record_every: 10,
        model: RneaOptions::RIGID,
        fd_method: FdMethod::Aba,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(robot, opts).unwrap();
    let tr = sim.simulate(&q0, &qd0, &mut ZeroTorque).unwrap();
    let e0 = tr.total_energy(0);
    let scale = (0..tr.len()).map(|k| tr.kinetic(k)).fold(0.0, f64::max);
    assert!(scale > 1.0, "the arm must move");
    (0..tr.len()).map(|k| (tr.total_energy(k) - e0).abs()).fold(0.0, f64::max) / scale
}

/// Frictionless, motorless: RK4 with Δt = 1 ms over 10 s conserves energy to < 1e-8, relative to
/// the largest kinetic energy of the run.
#[test]
fn rk4_conserves_energy_planar3_and_puma560() {
    for name in ["planar3", "puma560"] {
        let robot = Robot::builtin(name).unwrap();
        let drift = energy_drift(&robot, Integrator::Rk4, 1e-3, 10.0, 5);
        assert!(drift < 1e-8, "{name}: relative energy drift {drift:e}");
    }
}

/// Semi-implicit Euler: first order, the energy error stays bounded (no drift) at Δt = 1 ms.
#[test]
fn semi_implicit_euler_energy_stays_bounded() {
    let robot = Robot::builtin("planar3").unwrap();
    let short = energy_drift(&robot, Integrator::SemiImplicitEuler, 1e-3, 5.0, 5);
    let long = energy_drift(&robot, Integrator::SemiImplicitEuler, 1e-3, 20.0, 5);
    assert!(long < 0.02, "relative energy error {long:e}");
    assert!(long < 4.0 * short.max(1e-3), "grows like a drift: {short:e} → {long:e}");
}

/// With friction (puma560: viscous and Coulomb, rotors): total energy never increases, and the
/// energy lost equals the friction work along the trajectory.
#[test]
fn friction_energy_balance_puma560() {
    let robot = Robot::builtin("puma560").unwrap();
    let mut rng = SplitMix64::new(9);
    let q0 = random_configuration(&robot, &mut rng);
    let qd0 = random_vector(6, -2.0, 2.0, &mut rng);
    for integrator in [Integrator::Rk4, Integrator::Dopri5(fdyn_sim::Dopri5Options::default())] {
        let opts = SimOptions { integrator, dt: 1e-3, duration: 3.0, record_every: 10, ..SimOptions::default() };
        let mut sim = Simulator::new(&robot, opts).unwrap();
        let tr = sim.simulate(&q0, &qd0, &mut ZeroTorque).unwrap();
        let last = tr.last();
        assert!(tr.dissipated(last) > 1.0, "friction must do work");
        assert_energy_never_increases(&tr, 1e-7);
        let balance = tr.total_energy(last) + tr.dissipated(last) - tr.total_energy(0);
        assert!(balance.abs() < 1e-6 * tr.dissipated(last), "{integrator:?}: balance {balance:e} J");
    }
}
