//! `serialink ik ROBOT (--position X,Y,Z [--rpy R,P,Y] | --planar X,Y,PHI | --target-q Q) …`:
//! damped least-squares inverse kinematics (the seed's preset, or the precise solver).

use std::fmt::Write as _;

use dh_model::Robot;
use ik_solver::{IkOptions, IkSolver, IkStatus, Method, Target, Tolerance};
use kinematics::end_effector_pose;
use linalg::{DAffine3, DMat3, DVec3};
use serde_json::json;

use crate::args::{joint_vector, joint_vector_or_zero, task_vector};
use crate::cli::{IkArgs, Preset};
use crate::error::CliError;
use crate::figures::{self, Format, TargetMark, error_text, ik_figure, ik_trajectory_csv, write_figure};
use crate::outfile::{check_data_and_plot, write_atomic};
use crate::output::{
    check_finite, check_finite_rows, diag, emit, g, ik_status_text, json_text, matrix_text, robot_line, transform_rows,
    vector_text,
};

/// What overflows when an IK result is not finite.
const INPUTS: &str = "the target, --q0, --q-des or the robot's lengths";

/// The options of a preset, with the secondary goal on or off and the iterates recorded when a
/// file needs them.
fn options(preset: Preset, secondary: bool, record: bool) -> IkOptions {
    let base = match preset {
        Preset::Seed => IkOptions::seed(),
        Preset::Precise => IkOptions::precise(),
    };
    base.with_secondary_goal(secondary).with_trajectory(record)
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
    if args.rpy.is_some() && args.position.is_none() {
        let with =
            if args.planar.is_some() { "--planar (whose phi is its orientation)" } else { "--target-q (a full pose)" };
        return Err(CliError::Usage(format!(
            "`--rpy` sets the orientation of a `--position` target and cannot be used with {with}"
        )));
    }
    if let Some(text) = &args.planar {
        let [x, y, phi] = task_vector::<3>("planar", text, "x, y in m and phi in rad")?;
        return Ok((
            Target::planar(x, y, phi),
            TargetMark::Planar(x, y, phi),
            format!("planar (x, y, φ) = ({}, {}, {})", g(x), g(y), fixed6(phi)),
        ));
    }
    if let Some(text) = &args.position {
        let [x, y, z] = task_vector::<3>("position", text, "x, y, z in m")?;
        let p = DVec3::new(x, y, z);
        let pos = format!("({}, {}, {}) m", g(x), g(y), g(z));
        return Ok(match &args.rpy {
            Some(r) => {
                let [r, pi, ya] = task_vector::<3>("rpy", r, "roll, pitch, yaw in rad")?;
                let t = DAffine3::from_mat3_translation(rpy(r, pi, ya), p);
                (
                    Target::pose(t),
                    TargetMark::Point(p),
                    format!("pose: position {pos}, rpy ({}, {}, {}) rad", g(r), g(pi), g(ya)),
                )
            }
            None => (Target::position(p), TargetMark::Point(p), format!("position {pos}")),
        });
    }
    let text = args.target_q.as_deref().unwrap_or_default();
    let qt = joint_vector("target-q", text, robot)?;
    if args.preset == Preset::Precise && !robot.within_limits(&qt) {
        diag("note: --target-q lies outside the joint limits; the precise preset keeps its solution inside them");
    }
    let t = end_effector_pose(robot, &qt).map_err(|e| CliError::algorithm("forward kinematics", e))?;
    check_finite_rows("FK(target-q)", &transform_rows(&t), INPUTS)?;
    let p = t.translation;
    Ok((
        Target::pose(t),
        TargetMark::Point(p),
        format!("pose FK(target-q) = position ({}, {}, {}) m", fixed6(p.x), fixed6(p.y), fixed6(p.z)),
    ))
}

/// Six decimals, in exponent form for huge values.
fn fixed6(x: f64) -> String {
    crate::output::fixed(x, 6)
}

/// The 1-based joints whose coordinate in `q` lies outside its limits.
fn outside_limits(robot: &Robot, q: &[f64]) -> Vec<usize> {
    robot
        .joints()
        .iter()
        .zip(q)
        .enumerate()
        .filter(|(_, (j, x))| j.qlim().is_some_and(|[lo, hi]| **x < lo || **x > hi))
        .map(|(i, _)| i + 1)
        .collect()
}

/// Runs the command.
pub fn run(args: &IkArgs) -> Result<(), CliError> {
    let robot = args.robot.load()?;
    check_data_and_plot(args.robot.file(), ("trajectory", args.trajectory.as_deref()), args.plot.as_deref())?;
    let (target, mark, target_text) = target_of(args, &robot)?;
    let q0 = joint_vector_or_zero("q0", args.q0.as_deref(), &robot)?;
    let q_des = args.q_des.as_deref().map(|t| joint_vector("q-des", t, &robot)).transpose()?;
    let secondary = q_des.is_some() && !args.no_secondary;
    let opts = options(args.preset, secondary, args.trajectory.is_some() || args.plot.is_some());
    let mut solver = IkSolver::new(&robot, opts).map_err(|e| CliError::algorithm("inverse kinematics", e))?;
    let r = match &q_des {
        Some(qd) => solver.solve_with_secondary(&robot, &target, &q0, qd),
        None => solver.solve(&robot, &target, &q0),
    }
    .map_err(|e| CliError::algorithm("inverse kinematics", e))?;
    if let IkStatus::NonFinite { iterations } = r.status {
        return Err(CliError::Overflow {
            quantity: format!("the inverse-kinematics iterate after {iterations} iterations"),
            value: f64::NAN,
            inputs: INPUTS,
        });
    }
    check_finite("q", &r.q, INPUTS)?;
    check_finite("‖e‖", &[r.error.norm], INPUTS)?;
    check_finite("the position error", &[r.error.position], INPUTS)?;
    check_finite("the orientation error", &[r.error.orientation], INPUTS)?;
    let t = end_effector_pose(&robot, &r.q).map_err(|e| CliError::algorithm("forward kinematics", e))?;
    check_finite_rows("T", &transform_rows(&t), INPUTS)?;
    let dist = q_des.as_ref().map(|qd| r.q.iter().zip(qd).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt());
    if let Some(d) = dist {
        check_finite("‖q − q_des‖", &[d], INPUTS)?;
    }
    let rows = r.trajectory.as_ref().map(|t| t.to_rows()).unwrap_or_else(|| vec![q0.clone(), r.q.clone()]);
    for (k, row) in rows.iter().enumerate() {
        check_finite(&format!("iterate {k}"), row, INPUTS)?;
    }
    let outside = outside_limits(&robot, &r.q);

    if let Some(path) = &args.trajectory {
        let csv = ik_trajectory_csv(&robot, &rows, &target)?;
        write_atomic(path, csv.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let sub = format!("{}; {}", ik_status_text(&r), error_text(&r.error, &opts.tolerance));
        let fig = ik_figure(&robot, &rows, &r.q, mark, format!("{}: inverse kinematics", robot.name()), sub)?;
        write_figure(path, figures::arm(&fig, 900, 760, Format::for_path(path)))?;
    }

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
            "within_limits": outside.is_empty(),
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
        if !outside.is_empty() {
            let joints: Vec<String> = outside.iter().map(usize::to_string).collect();
            let _ = writeln!(
                s,
                "limits: q is outside the joint limits at joint{} {}{}",
                if outside.len() == 1 { "" } else { "s" },
                joints.join(", "),
                match args.preset {
                    Preset::Seed => " (the seed preset does not enforce limits; --preset precise does)",
                    Preset::Precise => "",
                }
            );
        }
        if let Some(d) = dist {
            let _ = writeln!(s, "‖q − q_des‖ = {}", fixed6(d));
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
