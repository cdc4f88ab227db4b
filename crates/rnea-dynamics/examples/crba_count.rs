//! Calls `crba_unchecked` 10 000 times per robot (puma560, panda, planar3, planar20) on
//! seeded random configurations, for deterministic instruction counts:
//!
//! ```text
//! cargo build --release -p rnea-dynamics --example crba_count
//! valgrind --tool=callgrind --toggle-collect='rnea_dynamics::crba::crba_unchecked' \
//!     target/release/examples/crba_count [robot]
//! ```
//!
//! (`'*crba*'` would also match this example's own `crba_count::main` and toggle collection
//! off inside the CRBA.) Collected instructions / 10 000 = instructions per call.
//!
//! Prints a checksum of the mass matrices so that two builds can be compared.

use dh_model::Robot;
use rnea_dynamics::{DynamicsWorkspace, Motors, crba_unchecked};
use std::hint::black_box;
use test_kit::{SplitMix64, random_configuration};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let only = std::env::args().nth(1);
    for name in ["puma560", "panda", "planar3", "planar20"] {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let robot = Robot::builtin(name)?;
        let mut rng = SplitMix64::new(1);
        let qs: Vec<Vec<f64>> = (0..100).map(|_| random_configuration(&robot, &mut rng)).collect();
        let mut ws = DynamicsWorkspace::new(&robot);
        let mut sum = 0.0;
        for k in 0..10_000 {
            let m = crba_unchecked(&robot, &mut ws, black_box(&qs[k % qs.len()]), Motors::Model);
            sum += m[(0, robot.dof() - 1)] + m[(robot.dof() - 1, robot.dof() - 1)];
        }
        let m = ws.mass_matrix();
        let bits: u64 = (0..robot.dof())
            .flat_map(|i| (0..robot.dof()).map(move |j| (i, j)))
            .fold(0u64, |acc, (i, j)| acc.rotate_left(5) ^ m[(i, j)].to_bits());
        println!("{name}: sum {sum:.17e} bits {bits:016x}");
    }
    Ok(())
}
