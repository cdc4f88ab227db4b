//! `serialink fk ROBOT --q Q [--frame world|ee] [--frames] [--json]`: end-effector pose and
//! geometric Jacobian.

use std::fmt::Write as _;

use kinematics::{KinematicsWorkspace, jacobian, jacobian_ee};
use serde_json::json;

use crate::args::joint_vector;
use crate::cli::{FkArgs, FrameArg};
use crate::error::CliError;
use crate::output::{
    JACOBIAN_ROWS, check_finite_rows, emit, json_text, matrix_rows, robot_line, section, transform_rows, vector_text,
};

/// What overflows when a pose or Jacobian is not finite.
const INPUTS: &str = "the joint coordinates or the robot's lengths";

/// Runs the command.
pub fn run(args: &FkArgs) -> Result<(), CliError> {
    let robot = args.robot.load()?;
    let q = joint_vector("q", &args.q, &robot)?;
    let mut ws = KinematicsWorkspace::new(&robot);
    let fk_err = |e| CliError::algorithm("forward kinematics", e);
    let j = match args.frame {
        FrameArg::World => matrix_rows(jacobian(&robot, &mut ws, &q).map_err(fk_err)?),
        FrameArg::Ee => matrix_rows(jacobian_ee(&robot, &mut ws, &q).map_err(fk_err)?),
    };
    let t = transform_rows(ws.end_effector());
    let frames: Vec<Vec<Vec<f64>>> = ws.frames().iter().map(transform_rows).collect();
    check_finite_rows("T", &t, INPUTS)?;
    check_finite_rows("J", &j, INPUTS)?;
    if args.frames {
        for (i, f) in frames.iter().enumerate() {
            check_finite_rows(&format!("frame {i}"), f, INPUTS)?;
        }
    }
    let frame = match args.frame {
        FrameArg::World => "world",
        FrameArg::Ee => "ee",
    };

    if args.json {
        let mut v = json!({ "robot": robot.name(), "q": q, "T": t, "J": j, "J_frame": frame });
        if args.frames {
            v["frames"] = json!(frames);
        }
        return emit(&json_text(&v));
    }
    let mut s = String::new();
    let _ = writeln!(s, "{}\nq:{}", robot_line(&robot), vector_text(&q));
    section(&mut s, "T (end-effector pose in the world frame, m)", &t, None);
    let frame_words = match args.frame {
        FrameArg::World => "world frame",
        FrameArg::Ee => "end-effector frame",
    };
    section(
        &mut s,
        &format!("J (6×{}, geometric, {frame_words}; rows vx vy vz in m/s, wx wy wz in rad/s)", robot.dof()),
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
