//! The simulator's contract: recording, options, actuation, divergence reports, integrators.

use dh_model::Robot;
use fdyn_sim::{
    ComputedTorque, ConstantTorque, Dopri5Options, DynamicsError, FdMethod, Integrator, PdController, RneaOptions,
    SimError, SimOptions, Simulator, Trajectory, ZeroTorque,
};
use test_kit::{SplitMix64, random_configuration, random_vector};

fn planar3() -> Robot {
    Robot::builtin("planar3").unwrap()
}

#[test]
fn records_every_kth_step_and_the_final_state() {
    let opts = SimOptions { dt: 1e-3, duration: 0.1, record_every: 7, ..SimOptions::default() };
    let mut sim = Simulator::new(&planar3(), opts).unwrap();
    let tr = sim.simulate(&[0.1, 0.2, 0.3], &[0.0; 3], &mut ZeroTorque).unwrap();
    // t = 0, 7 ms … 98 ms (14 samples), 100 ms
    assert_eq!(tr.len(), 16);
    assert_eq!(tr.time(0), 0.0);
    assert!((tr.time(1) - 0.007).abs() < 1e-15);
    assert_eq!(tr.time(tr.last()), 0.1);
    assert_eq!(sim.steps_done(), 100);
    assert_eq!(tr.q(0), [0.1, 0.2, 0.3]);
    // the recorded q̈ is the acceleration at the recorded state
    let mut ws = rnea_dynamics::FdWorkspace::new(&planar3());
    let k = 5;
    let qdd = rnea_dynamics::forward_dynamics(
        &planar3(),
        &mut ws,
        FdMethod::Crba,
        tr.q(k),
        tr.qd(k),
        tr.tau(k),
        RneaOptions::FULL,
    )
    .unwrap();
    assert!(qdd.iter().zip(tr.qdd(k)).all(|(a, b)| (a - b).abs() < 1e-10));
}

#[test]
fn last_step_is_shortened_to_the_duration() {
    let opts = SimOptions { dt: 1e-3, duration: 0.0105, ..SimOptions::default() };
    assert_eq!(opts.steps(), 11);
    assert_eq!(SimOptions { duration: 0.01, ..opts }.steps(), 10);
    let mut sim = Simulator::new(&planar3(), opts).unwrap();
    let tr = sim.simulate(&[0.0; 3], &[0.0; 3], &mut ZeroTorque).unwrap();
    assert_eq!(tr.time(tr.last()), 0.0105);
    assert_eq!(tr.len(), 12);
}

#[test]
fn csv_has_the_issue_header_and_one_line_per_sample() {
    let opts = SimOptions { dt: 1e-2, duration: 0.05, ..SimOptions::default() };
    let mut sim = Simulator::new(&planar3(), opts).unwrap();
    let tr = sim.simulate(&[0.0; 3], &[0.0; 3], &mut ConstantTorque::new(&[1.0, 2.0, 3.0]).unwrap()).unwrap();
    let csv = tr.to_csv_string();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau1,tau2,tau3,kinetic,potential,dissipated");
    assert_eq!(lines[0], Trajectory::csv_header(3));
    assert_eq!(lines.len(), tr.len() + 1);
    let row: Vec<f64> = lines[3].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(row.len(), 16);
    assert_eq!(row[0], tr.time(2));
    assert_eq!(&row[1..4], tr.q(2));
    assert_eq!(&row[10..13], [1.0, 2.0, 3.0]);
    assert_eq!(row[13], tr.kinetic(2));
    assert_eq!(row[15], tr.dissipated(2));
}

#[test]
fn diverging_explicit_euler_is_a_typed_error_naming_the_step() {
    // a stiff PD loop: explicit Euler at Δt = 10 ms amplifies every step; RK4 at 1 ms is stable
    let robot = planar3();
    let pd = || PdController::new(&[0.5, 0.0, 0.0], &[1e6; 3], &[0.0; 3]).unwrap();
    let opts = SimOptions { integrator: Integrator::ExplicitEuler, dt: 1e-2, duration: 100.0, ..SimOptions::default() };
    let mut sim = Simulator::new(&robot, opts).unwrap();
    let err = sim.simulate(&[0.0; 3], &[0.0; 3], &mut pd()).unwrap_err();
    let SimError::NonFinite { step, time, .. } = err else { panic!("{err:?}") };
    assert!(step > 10 && step < 10_000, "step {step}");
    assert!((time - (step - 1) as f64 * 1e-2).abs() < 1e-9);
    assert!(err.to_string().contains(&format!("step {step}")), "{err}");
    let rk4_opts = SimOptions { integrator: Integrator::Rk4, dt: 1e-3, duration: 1.0, ..opts };
    let mut rk4 = Simulator::new(&robot, rk4_opts).unwrap();
    assert!(rk4.simulate(&[0.0; 3], &[0.0; 3], &mut pd()).is_ok());
}

#[test]
fn invalid_options_and_inputs_are_errors() {
    let r = planar3();
    for opts in [
        SimOptions { dt: 0.0, ..SimOptions::default() },
        SimOptions { dt: f64::NAN, ..SimOptions::default() },
        SimOptions { duration: -1.0, ..SimOptions::default() },
        SimOptions { record_every: 0, ..SimOptions::default() },
        SimOptions {
            integrator: Integrator::Dopri5(Dopri5Options { atol: 0.0, ..Default::default() }),
            ..SimOptions::default()
        },
    ] {
        assert!(matches!(Simulator::new(&r, opts), Err(SimError::InvalidOption { .. })), "{opts:?}");
    }
    let p3 = Robot::builtin("pendulum3").unwrap();
    let aba = SimOptions { fd_method: FdMethod::Aba, ..SimOptions::default() };
    assert!(matches!(
        Simulator::new(&p3, aba),
        Err(SimError::Dynamics(DynamicsError::Unsupported { algorithm: "aba", .. }))
    ));
    assert_eq!(Simulator::new(&p3, SimOptions::default()).unwrap().fd_method(), FdMethod::Crba);
    assert_eq!(Simulator::new(&r, SimOptions::default()).unwrap().fd_method(), FdMethod::Aba);

    let mut sim = Simulator::new(&r, SimOptions { duration: 0.01, ..SimOptions::default() }).unwrap();
    assert!(matches!(sim.simulate(&[0.0; 2], &[0.0; 3], &mut ZeroTorque), Err(SimError::Input(_))));
    assert!(matches!(sim.simulate(&[0.0, f64::NAN, 0.0], &[0.0; 3], &mut ZeroTorque), Err(SimError::Input(_))));
    let mut wrong = ConstantTorque::new(&[1.0, 2.0]).unwrap();
    assert!(matches!(sim.simulate(&[0.0; 3], &[0.0; 3], &mut wrong), Err(SimError::Input(_))));
    let mut nan_torque = |_t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]| tau.fill(f64::NAN);
    let err = sim.simulate(&[0.0; 3], &[0.0; 3], &mut nan_torque).unwrap_err();
    assert!(matches!(err, SimError::NonFinite { what: "tau", step: 0, .. }), "{err:?}");
    assert!(PdController::new(&[0.0; 3], &[1.0; 2], &[1.0; 3]).is_err());
    assert!(ComputedTorque::new(&r, &[0.0; 2], &[1.0; 3], &[1.0; 3], RneaOptions::FULL).is_err());
}

#[test]
fn closures_and_ready_made_actuations_agree() {
    let r = planar3();
    let opts = SimOptions { duration: 0.3, record_every: 50, ..SimOptions::default() };
    let mut sim = Simulator::new(&r, opts).unwrap();
    let a = sim.simulate(&[0.1; 3], &[0.0; 3], &mut ConstantTorque::new(&[5.0, -1.0, 0.5]).unwrap()).unwrap();
    let mut closure = |_t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]| tau.copy_from_slice(&[5.0, -1.0, 0.5]);
    let b = sim.simulate(&[0.1; 3], &[0.0; 3], &mut closure).unwrap();
    assert_eq!(a, b);
    // actuator work is ∫τ·q̇ dt: energy gained = work done (no friction in planar3)
    let k = a.last();
    let balance = a.total_energy(k) - a.total_energy(0) - a.actuator_work(k);
    assert!(balance.abs() < 1e-9 * (1.0 + a.actuator_work(k).abs()), "{balance:e}");
}

#[test]
fn computed_torque_drives_puma560_to_the_setpoint() {
    let r = Robot::builtin("puma560").unwrap();
    let q_ref = [0.3, 0.5, -0.4, 0.2, 0.4, -0.3];
    // critically damped error dynamics ë + 2ω ė + ω² e = 0, ω = 10 rad/s
    let mut ct = ComputedTorque::new(&r, &q_ref, &[100.0; 6], &[20.0; 6], RneaOptions::FULL).unwrap();
    let opts = SimOptions { duration: 3.0, record_every: 100, ..SimOptions::default() };
    let mut sim = Simulator::new(&r, opts).unwrap();
    let tr = sim.simulate(&[0.0; 6], &[0.0; 6], &mut ct).unwrap();
    let q = tr.q(tr.last());
    let e = q.iter().zip(&q_ref).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    // e(t) = e₀·(1 + ωt)·e^(−ωt): 0.5·31·e^(−30) ≈ 1.5e-12 rad
    assert!(e < 1e-8, "tracking error {e:e}");
    // a plain PD loop without gravity compensation settles with an offset
    let mut pd = PdController::new(&q_ref, &[500.0; 6], &[50.0; 6]).unwrap();
    let tr = sim.simulate(&[0.0; 6], &[0.0; 6], &mut pd).unwrap();
    let q = tr.q(tr.last());
    let e = q.iter().zip(&q_ref).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(e > 1e-3 && e < 0.2, "PD offset {e}");
}

#[test]
fn dopri5_and_rk4_agree() {
    let r = Robot::builtin("panda").unwrap();
    let mut rng = SplitMix64::new(3);
    let q0 = random_configuration(&r, &mut rng);
    let qd0 = random_vector(7, -1.0, 1.0, &mut rng);
    let run = |integrator, dt| {
        let opts = SimOptions { integrator, dt, duration: 1.0, record_every: 4000, ..SimOptions::default() };
        let mut sim = Simulator::new(&r, opts).unwrap();
        let tr = sim.simulate(&q0, &qd0, &mut ZeroTorque).unwrap();
        assert_eq!(tr.time(tr.last()), 1.0);
        (tr.q(tr.last()).to_vec(), sim.adaptive_steps())
    };
    let dist = |a: &[f64], b: &[f64]| a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let tight = Dopri5Options { atol: 1e-12, rtol: 1e-12, h_min: 1e-14 };
    let (exact, (accepted, _)) = run(Integrator::Dopri5(tight), 1e-3);
    assert!(accepted >= 1000, "at least one step per output interval: {accepted}");
    let (loose, _) = run(Integrator::Dopri5(Dopri5Options { atol: 1e-7, rtol: 1e-7, h_min: 1e-14 }), 1e-3);
    let (coarse, _) = run(Integrator::Rk4, 1e-3);
    let (fine, _) = run(Integrator::Rk4, 2.5e-4);
    let (e_coarse, e_fine, e_loose) = (dist(&coarse, &exact), dist(&fine, &exact), dist(&loose, &exact));
    assert!(e_coarse < 1e-5, "RK4 at 1 ms vs DOPRI5: {e_coarse:e}");
    // fourth order: a 4× smaller step, ≈ 256× smaller error
    assert!(e_fine < e_coarse / 50.0, "RK4 convergence {e_coarse:e} → {e_fine:e}");
    assert!(e_loose < 1e-4 && e_loose > e_fine, "DOPRI5 tolerance 1e-7: {e_loose:e}");
}

#[test]
fn without_stick_slip_the_plain_law_never_holds_the_pendulum() {
    let p = Robot::builtin("pendulum1").unwrap();
    let opts = SimOptions { dt: 2e-3, duration: 200.0, record_every: 1000, stick_slip: false, ..SimOptions::default() };
    let mut sim = Simulator::new(&p, opts).unwrap();
    let tr = sim.simulate(&[0.0], &[0.0], &mut ZeroTorque).unwrap();
    assert!(!sim.stuck()[0]);
    assert_ne!(tr.qd(tr.last())[0], 0.0, "Tc(0) = 0 cannot hold it exactly");
    let mut with = Simulator::new(&p, SimOptions { stick_slip: true, ..opts }).unwrap();
    let tr = with.simulate(&[0.0], &[0.0], &mut ZeroTorque).unwrap();
    assert!(with.stuck()[0]);
    assert_eq!(tr.qd(tr.last())[0], 0.0);
}
