//! `serialink ik ROBOT (--position X,Y,Z [--rpy R,P,Y] | --planar X,Y,PHI | --target-q Q) …`:
//! damped least-squares inverse kinematics (the seed's preset, or the precise solver).

use std::fmt::Write as _;

use dh_model::Robot;
use ik_solver::{IkOptions, IkResult, IkSolver, IkStatus, Method, Target, Tolerance, wrap_angle};
use kinematics::end_effector_pose;
use linalg::{DAffine3, DMat3, DVec3, so3_log};
use serde_json::json;

use crate::args::{joint_vector, joint_vector_or_zero, load_robot, task_vector};
use crate::cli::{IkArgs, Preset};
use crate::error::CliError;
use crate::figures::{TargetMark, ik_figure, sweep};
use crate::output::{emit, json_text, matrix_text, robot_line, transform_rows, vector_text, write_file};
use crate::plot::arm_svg;

/// The options of a preset, with the secondary goal on or off and the trajectory recorded.
pub fn options(preset: Preset, secondary: bool) -> IkOptions {
    let base = match preset {
        Preset::Seed => IkOptions::seed(),
        Preset::Precise => IkOptions::precise(),
    };
    base.with_secondary_goal(secondary).with_trajectory(true)
}

/// One line describing a preset's parameters.
pub fn describe_options(o: &IkOptions) -> String {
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

/// A status in words.
pub fn status_text(r: &IkResult) -> String {
    match r.status {
        IkStatus::Converged { iterations } => format!("converged after {iterations} iterations"),
        IkStatus::IterationLimit { error } => {
            format!("iteration limit reached after {} iterations, best ‖e‖ = {error:.6}", r.iterations)
        }
        IkStatus::Stalled { error } => format!("stalled after {} iterations, best ‖e‖ = {error:.6}", r.iterations),
        IkStatus::NonFinite { iterations } => format!("iterate became non-finite after {iterations} iterations"),
        _ => format!("ended after {} iterations without converging", r.iterations),
    }
}

/// A short machine-readable status name.
pub fn status_key(s: &IkStatus) -> &'static str {
    match s {
        IkStatus::Converged { .. } => "converged",
        IkStatus::IterationLimit { .. } => "iteration_limit",
        IkStatus::Stalled { .. } => "stalled",
        IkStatus::NonFinite { .. } => "non_finite",
        _ => "not_converged",
    }
}

/// ‖e‖ of the task at a pose, as the solver measures it (planar angle wrapped; orientation as
/// the axis–angle vector of `R_des·R_eᵀ`).
pub fn task_error(target: &Target, t: &DAffine3) -> f64 {
    match *target {
        Target::Planar { x, y, phi } => {
            let e_phi = wrap_angle(phi - t.matrix3.x_axis.y.atan2(t.matrix3.x_axis.x));
            ((x - t.translation.x).powi(2) + (y - t.translation.y).powi(2) + e_phi * e_phi).sqrt()
        }
        Target::Position(p) => (p - t.translation).length(),
        Target::Pose(d) | Target::Masked { pose: d, .. } => {
            let ep = d.translation - t.translation;
            let eo = so3_log(&(d.matrix3 * t.matrix3.transpose()));
            let mask = target.mask();
            let e = [ep.x, ep.y, ep.z, eo.x, eo.y, eo.z];
            (0..6).filter(|&i| mask.contains(i)).map(|i| e[i] * e[i]).sum::<f64>().sqrt()
        }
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

/// Writes the iterates as CSV: `iteration,q1..qn,x,y,z,error` (end-effector position in m,
/// task error ‖e‖).
pub fn trajectory_csv(robot: &Robot, rows: &[Vec<f64>], target: &Target) -> Result<String, CliError> {
    let sw = sweep(robot, rows)?;
    let n = robot.dof();
    let mut s = String::from("iteration");
    for i in 1..=n {
        let _ = write!(s, ",q{i}");
    }
    s.push_str(",x,y,z,error\n");
    for (k, (q, t)) in rows.iter().zip(&sw.poses).enumerate() {
        let _ = write!(s, "{k}");
        for v in q {
            let _ = write!(s, ",{v}");
        }
        let p = t.translation;
        let _ = writeln!(s, ",{},{},{},{}", p.x, p.y, p.z, task_error(target, t));
    }
    Ok(s)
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
        write_file(path, trajectory_csv(&robot, &rows, &target)?.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let sub = format!("{}; ‖e‖ = {:.3e}", status_text(&r), r.error.norm);
        let fig = ik_figure(&robot, &rows, &r.q, mark, format!("{}: inverse kinematics", robot.name()), sub)?;
        let svg =
            arm_svg(&fig, 900, 760).map_err(|m| CliError::Plot { path: path.display().to_string(), message: m })?;
        write_file(path, svg.as_bytes())?;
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
        let _ = writeln!(s, "status: {}", status_text(&r));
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
            status_text(&r)
        )))
    }
}
