//! Forward kinematics and the geometric Jacobian of the Puma 560 at one configuration.
//!
//! ```text
//! cargo run --example puma_fk -p kinematics             # q = [0, 0.7, -0.4, 0.1, 0.5, 0]
//! cargo run --example puma_fk -p kinematics -- 0 0.5 0 0 0 0
//! ```

use dh_model::Robot;
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::affine_to_rows;

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let puma = Robot::builtin("puma560")?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let q: Vec<f64> = if args.is_empty() {
        vec![0.0, 0.7, -0.4, 0.1, 0.5, 0.0]
    } else {
        args.iter().map(|a| a.parse::<f64>()).collect::<Result<_, _>>()?
    };
    let mut ws = KinematicsWorkspace::new(&puma);
    // six decimals; a value that rounds to zero prints as 0.000000, never -0.000000
    let fmt = |v: f64| format!("{:>10.6}", if v.abs() < 5e-7 { 0.0 } else { v });

    let t = affine_to_rows(forward_kinematics(&puma, &mut ws, &q)?);
    println!("{} ({} joints, {:?} DH) at q = {q:?} rad", puma.name(), puma.dof(), puma.convention());
    println!("\nend-effector pose T (base frame, m):");
    for row in &t {
        println!("  [{}]", row.iter().map(|&v| fmt(v)).collect::<Vec<_>>().join(" "));
    }

    let j = jacobian(&puma, &mut ws, &q)?;
    println!("\ngeometric Jacobian J (6 × {}, base frame; rows vx vy vz ωx ωy ωz):", puma.dof());
    for (r, name) in ["vx", "vy", "vz", "ωx", "ωy", "ωz"].iter().enumerate() {
        let row: Vec<String> = (0..puma.dof()).map(|c| fmt(j[(r, c)])).collect();
        println!("  {name} [{}]", row.join(" "));
    }
    for w in puma.warnings() {
        println!("\nnote: {w}");
    }
    Ok(())
}
