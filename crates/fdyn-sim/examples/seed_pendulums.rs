//! The seed's experiment: `pendulum1` and `pendulum3` let go from the horizontal (q = 0,
//! q̇ = 0, τ = 0) until they hang at rest, once with RK4 at Δt = 2 ms and once with the seed's
//! own semi-implicit Euler at Δt = 0.5 s.
//!
//! `cargo run --release -p fdyn-sim --example seed_pendulums [out_dir]` prints a summary and, with
//! `out_dir`, writes one CSV per run.

use dh_model::Robot;
use fdyn_sim::{Integrator, SimError, SimOptions, Simulator, ZeroTorque};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_dir = std::env::args().nth(1).map(std::path::PathBuf::from);
    for name in ["pendulum1", "pendulum3"] {
        let robot = Robot::builtin(name)?;
        let n = robot.dof();
        let runs = [
            (
                "rk4",
                SimOptions {
                    integrator: Integrator::Rk4,
                    dt: 2e-3,
                    duration: 600.0,
                    record_every: 50,
                    ..SimOptions::default()
                },
            ),
            ("seed", SimOptions::seed(600.0)),
        ];
        for (label, opts) in runs {
            let mut sim = Simulator::new(&robot, opts)?;
            match sim.simulate(&vec![0.0; n], &vec![0.0; n], &mut ZeroTorque) {
                Ok(traj) => {
                    let k = traj.last();
                    let rest = (1..traj.len()).find(|&i| traj.qd(i).iter().all(|v| *v == 0.0));
                    println!(
                        "{name} {label:<4} ({}, Δt = {} s): q(end) = {:?}, at rest from t = {}, stuck {:?}, \
                         dissipated {:.6} J, energy balance {:.2e} J",
                        opts.integrator.name(),
                        opts.dt,
                        traj.q(k),
                        rest.map_or("never".to_string(), |i| format!("{} s", traj.time(i))),
                        sim.stuck(),
                        traj.dissipated(k),
                        traj.total_energy(k) + traj.dissipated(k) - traj.total_energy(0),
                    );
                    if let Some(dir) = &out_dir {
                        let path = dir.join(format!("{name}_{label}.csv"));
                        traj.write_csv(std::io::BufWriter::new(std::fs::File::create(&path)?))?;
                        println!("  wrote {}", path.display());
                    }
                }
                Err(e @ SimError::NonFinite { .. }) => println!("{name} {label:<4}: {e}"),
                Err(e) => return Err(e.into()),
            }
        }
    }
    Ok(())
}
