//! `serialink ik ROBOT (--position X,Y,Z [--rpy R,P,Y] | --planar X,Y,PHI | --target-q Q) …`:
//! damped least-squares inverse kinematics (the seed's preset, or the precise solver).

use std::fmt::Write as _;

use dh_model::Robot;
use ik_solver::{IkOptions, IkSolver, IkStatus, Method, Target, Tolerance};
use kinematics::end_effector_pose;
use linalg::{DAffine3, DMat3, DVec3};
use serde_json::json;

use crate::args::{joint_vector, joint_vector_or_zero, load_robot, task_vector};
use crate::cli::{IkArgs, Preset};
use crate::error::CliError;
use crate::figures::{TargetMark, error_text, ik_figure, ik_trajectory_csv, write_figure};
use crate::output::{
    emit, ik_status_text, json_text, matrix_text, robot_line, transform_rows, vector_text, write_file,
};
use crate::plot::{self, Format};

/// The options of a preset, with the secondary goal on or off and the trajectory recorded.
fn options(preset: Preset, secondary: bool) -> IkOptions {
    let base = match preset {
        Preset::Seed => IkOptions::seed(),
        Preset::Precise => IkOptions::precise(),
    };
    base.with_secondary_goal(secondary).with_trajectory(true)
}

/// One line describing a preset's parameters.
fn describe_options(o: &IkOptions) -> String {
    let method = match o.method {
        Method::Dls(p) => format!("damped least squares (k = {}, K = I, Δt = {} s)", p.damping, p.dt),
        Method::LevenbergMarquardt(_) => "Levenberg–Marquardt (Sugihara damping, restarts)".to_string(),
    };
    let tol = match o.tolerance {
        Tolerance::ErrorNorm(t) => format!("stop at ‖e‖ < {t}"),
        Tolerance::Separate { position, orientation } => {
            format!("stop at position < {position:e} m and orientation < {orientation:e} rad")
        }
    };
    format!("{method}, {tol}, at most {} iterations", o.max_iterations * (1 + o.max_restarts))
}

/// A short machine-readable status name.
fn status_key(s: &IkStatus) -> &'static str {
    match s {
        IkStatus::Converged { .. } => "converged",
        IkStatus::IterationLimit { .. } => "iteration_limit",
        IkStatus::Stalled { .. } => "stalled",
        IkStatus::NonFinite { .. } => "non_finite",
        _ => "not_converged",
    }
}

/// The rotation of roll, pitch, yaw: `Rz(yaw)·Ry(pitch)·Rx(roll)`.
fn rpy(r: f64, p: f64, y: f64) -> DMat3 {
    DMat3::from_rotation_z(y) * DMat3::from_rotation_y(p) * DMat3::from_rotation_x(r)
}

/// The task of the arguments, and the mark the figure draws for it.
fn target_of(args: &IkArgs, robot: &Robot) -> Result<(Target, TargetMark, String), CliError> {
    if let Some(text) = &args.planar {
        let [x, y, phi] = task_vector::<3>("planar", text, "x, y in m and phi in rad")?;
        return Ok((
            Target::planar(x, y, phi),
            TargetMark::Planar(x, y, phi),
            format!("planar (x, y, φ) = ({x}, {y}, {phi:.6})"),
        ));
    }
    if let Some(text) = &args.position {
        let [x, y, z] = task_vector::<3>("position", text, "x, y, z in m")?;
        let p = DVec3::new(x, y, z);
        return Ok(match &args.rpy {
            Some(r) => {
                let [r, pi, ya] = task_vector::<3>("rpy", r, "roll, pitch, yaw in rad")?;
                let t = DAffine3::from_mat3_translation(rpy(r, pi, ya), p);
                (
                    Target::pose(t),
                    TargetMark::Point(p),
                    format!("pose: position ({x}, {y}, {z}) m, rpy ({r}, {pi}, {ya}) rad"),
                )
            }
            None => (Target::position(p), TargetMark::Point(p), format!("position ({x}, {y}, {z}) m")),
        });
    }
    let text = args.target_q.as_deref().unwrap_or_default();
    let qt = joint_vector("target-q", text, robot)?;
    if args.preset == Preset::Precise && !robot.within_limits(&qt) {
        eprintln!("note: --target-q lies outside the joint limits; the precise preset keeps its solution inside them");
    }
    let t = end_effector_pose(robot, &qt).map_err(|e| CliError::algorithm("forward kinematics", e))?;
    let p = t.translation;
    Ok((
        Target::pose(t),
        TargetMark::Point(p),
        format!("pose FK(target-q) = position ({:.6}, {:.6}, {:.6}) m", p.x, p.y, p.z),
    ))
}

/// Runs the command.
pub fn run(args: &IkArgs) -> Result<(), CliError> {
    let robot = load_robot(&args.robot)?;
    let (target, mark, target_text) = target_of(args, &robot)?;
    let q0 = joint_vector_or_zero("q0", args.q0.as_deref(), &robot)?;
    let q_des = args.q_des.as_deref().map(|t| joint_vector("q-des", t, &robot)).transpose()?;
    let secondary = q_des.is_some() && !args.no_secondary;
    let opts = options(args.preset, secondary);
    let mut solver = IkSolver::new(&robot, opts).map_err(|e| CliError::algorithm("inverse kinematics", e))?;
    let r = match &q_des {
        Some(qd) => solver.solve_with_secondary(&robot, &target, &q0, qd),
        None => solver.solve(&robot, &target, &q0),
    }
    .map_err(|e| CliError::algorithm("inverse kinematics", e))?;
    let rows = r.trajectory.as_ref().map(|t| t.to_rows()).unwrap_or_else(|| vec![q0.clone(), r.q.clone()]);

    if let Some(path) = &args.trajectory {
        write_file(path, ik_trajectory_csv(&robot, &rows, &target)?.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let sub = format!("{}; {}", ik_status_text(&r), error_text(&r.error, &opts.tolerance));
        let fig = ik_figure(&robot, &rows, &r.q, mark, format!("{}: inverse kinematics", robot.name()), sub)?;
        write_figure(path, plot::arm(&fig, 900, 760, Format::for_path(path)))?;
    }
    let t = end_effector_pose(&robot, &r.q).map_err(|e| CliError::algorithm("forward kinematics", e))?;
    let dist = q_des.as_ref().map(|qd| r.q.iter().zip(qd).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt());

    let text = if args.json {
        let mut v = json!({
            "robot": robot.name(),
            "status": status_key(&r.status),
            "converged": r.converged(),
            "iterations": r.iterations,
            "restarts": r.restarts,
            "q0": q0,
            "q": r.q,
            "error": { "norm": r.error.norm, "position": r.error.position, "orientation": r.error.orientation },
            "T": transform_rows(&t),
            "secondary_goal": secondary,
        });
        if let (Some(qd), Some(d)) = (&q_des, dist) {
            v["q_des"] = json!(qd);
            v["distance_to_q_des"] = json!(d);
        }
        json_text(&v)
    } else {
        let mut s = String::new();
        let _ = writeln!(s, "{}", robot_line(&robot));
        let _ = writeln!(s, "target: {target_text}");
        let _ = writeln!(s, "solver: {}", describe_options(&opts));
        let _ = writeln!(s, "secondary goal: {}", if secondary { "on (q_des)" } else { "off" });
        let _ = writeln!(s, "status: {}", ik_status_text(&r));
        let _ = writeln!(
            s,
            "error: ‖e‖ = {:.6e} (position {:.6e} m, orientation {:.6e} rad)",
            r.error.norm, r.error.position, r.error.orientation
        );
        let _ = writeln!(s, "q:{}", vector_text(&r.q));
        if let Some(d) = dist {
            let _ = writeln!(s, "‖q − q_des‖ = {d:.6}");
        }
        let _ = writeln!(s, "T (end-effector pose at q, m):");
        s.push_str(&matrix_text(&transform_rows(&t), None, 2));
        s
    };
    emit(&text)?;
    if r.converged() {
        Ok(())
    } else {
        Err(CliError::Unreachable(format!(
            "{} (target {target_text}); the result above is the best iterate",
            ik_status_text(&r)
        )))
    }
}
