//! `serialink fk ROBOT --q Q [--frames] [--json]`: end-effector pose and geometric Jacobian.

use std::fmt::Write as _;

use kinematics::{KinematicsWorkspace, jacobian};
use serde_json::json;

use crate::args::{joint_vector, load_robot};
use crate::cli::FkArgs;
use crate::error::CliError;
use crate::output::{JACOBIAN_ROWS, emit, json_text, matrix_rows, robot_line, section, transform_rows, vector_text};

/// Runs the command.
pub fn run(args: &FkArgs) -> Result<(), CliError> {
    let robot = load_robot(&args.robot)?;
    let q = joint_vector("q", &args.q, &robot)?;
    let mut ws = KinematicsWorkspace::new(&robot);
    let j = matrix_rows(jacobian(&robot, &mut ws, &q).map_err(|e| CliError::algorithm("forward kinematics", e))?);
    let t = transform_rows(ws.end_effector());
    let frames: Vec<Vec<Vec<f64>>> = ws.frames().iter().map(transform_rows).collect();

    if args.json {
        let mut v = json!({ "robot": robot.name(), "q": q, "T": t, "J": j });
        if args.frames {
            v["frames"] = json!(frames);
        }
        return emit(&json_text(&v));
    }
    let mut s = String::new();
    let _ = writeln!(s, "{}\nq:{}", robot_line(&robot), vector_text(&q));
    section(&mut s, "T (end-effector pose in the world frame, m)", &t, None);
    section(
        &mut s,
        &format!("J (6×{}, geometric, world frame; rows vx vy vz in m/s, wx wy wz in rad/s)", robot.dof()),
        &j,
        Some(&JACOBIAN_ROWS),
    );
    if args.frames {
        for (i, f) in frames.iter().enumerate() {
            let name = if i == 0 { "frame {0} (base)".to_string() } else { format!("frame {{{i}}}") };
            section(&mut s, &name, f, None);
        }
    }
    emit(&s)
}
