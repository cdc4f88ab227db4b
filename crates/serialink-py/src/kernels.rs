//! The calls behind the array methods, one state at a time on the scalar kernels: the
//! single-state path, and the per-row path of the quantities the batch kernels do not have.
//! No algorithm lives here: each arm is one library call and a copy into the output row.

use dh_model::Robot;
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::{affine_to_rows, mat_to_rows};
use rnea_dynamics::{
    DynamicsWorkspace, FdMethod, FdWorkspace, Motors, RneaOptions, bias_torques, crba, forward_dynamics,
    gravity_torques, rnea,
};

/// A quantity computed per state, with the model options it stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Quantity {
    /// End-effector pose, 4 × 4 row-major (input q).
    Fk,
    /// Geometric Jacobian, 6 × n, rows vx vy vz ωx ωy ωz (input q).
    Jacobian,
    /// Inverse dynamics τ(q, q̇, q̈) (inputs q, qd, qdd).
    Rnea(RneaOptions),
    /// Gravity torques g(q) with rotor masses (input q).
    Gravity,
    /// Bias torques τ(q, q̇, 0) (inputs q, qd).
    Bias(RneaOptions),
    /// Joint-space inertia matrix, n × n (input q).
    MassMatrix(Motors),
    /// Forward dynamics q̈(q, q̇, τ) (inputs q, qd, tau).
    ForwardDynamics(RneaOptions),
}

/// The model options of `rigid`: the links alone, or everything the robot file models
/// (gravity, friction, rotors).
pub(crate) fn options(rigid: bool) -> RneaOptions {
    if rigid { RneaOptions::RIGID } else { RneaOptions::FULL }
}

impl Quantity {
    /// The shape of one state's result.
    pub fn trailing(self, n: usize) -> Vec<usize> {
        match self {
            Quantity::Fk => vec![4, 4],
            Quantity::Jacobian => vec![6, n],
            Quantity::MassMatrix(_) => vec![n, n],
            _ => vec![n],
        }
    }

    /// Values per state of the result.
    pub fn width(self, n: usize) -> usize {
        self.trailing(n).iter().product()
    }
}

/// The workspaces of the scalar kernels for one robot.
pub(crate) struct Workspaces {
    kin: KinematicsWorkspace,
    dynamics: DynamicsWorkspace,
    fd: FdWorkspace,
}

impl Workspaces {
    pub fn new(robot: &Robot) -> Self {
        Self {
            kin: KinematicsWorkspace::new(robot),
            dynamics: DynamicsWorkspace::new(robot),
            fd: FdWorkspace::new(robot),
        }
    }

    /// `quantity` at one state (`inputs` in the order of [`Quantity`]'s docs) into `out`
    /// (length `quantity.width(n)`).
    pub fn eval(
        &mut self,
        robot: &Robot,
        quantity: Quantity,
        inputs: &[&[f64]],
        out: &mut [f64],
    ) -> Result<(), String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        match quantity {
            Quantity::Fk => {
                let t = forward_kinematics(robot, &mut self.kin, inputs[0]).map_err(|x| e(&x))?;
                for (dst, row) in out.chunks_exact_mut(4).zip(affine_to_rows(t)) {
                    dst.copy_from_slice(&row);
                }
            }
            Quantity::Jacobian => mat_to_rows(jacobian(robot, &mut self.kin, inputs[0]).map_err(|x| e(&x))?, out),
            Quantity::Rnea(opts) => out.copy_from_slice(
                rnea(robot, &mut self.dynamics, inputs[0], inputs[1], inputs[2], opts).map_err(|x| e(&x))?,
            ),
            Quantity::Gravity => out.copy_from_slice(
                gravity_torques(robot, &mut self.dynamics, inputs[0], Motors::Model).map_err(|x| e(&x))?,
            ),
            Quantity::Bias(opts) => out.copy_from_slice(
                bias_torques(robot, &mut self.dynamics, inputs[0], inputs[1], opts).map_err(|x| e(&x))?,
            ),
            Quantity::MassMatrix(motors) => {
                mat_to_rows(crba(robot, &mut self.dynamics, inputs[0], motors).map_err(|x| e(&x))?, out);
            }
            Quantity::ForwardDynamics(opts) => out.copy_from_slice(
                forward_dynamics(robot, &mut self.fd, FdMethod::Auto, inputs[0], inputs[1], inputs[2], opts)
                    .map_err(|x| e(&x))?,
            ),
        }
        Ok(())
    }
}

/// The message for a state whose result is not finite (`row`: its index in a batch).
pub(crate) fn check_finite(out: &[f64], row: Option<usize>) -> Result<(), String> {
    match out.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(format!(
            "{}the result is not finite (entry {k} is {}): the inputs overflow",
            row.map(|r| format!("row {r}: ")).unwrap_or_default(),
            out[k]
        )),
    }
}

/// `quantity` for `rows` states, one per row of the flat `inputs` (`n` values each), into
/// `out` (`rows` × width), on the scalar kernels, one row after the other. Errors name the row
/// when `first_row` (the row of the first state in the whole call) is given.
pub(crate) fn eval_rows(
    robot: &Robot,
    ws: &mut Workspaces,
    quantity: Quantity,
    inputs: &[&[f64]],
    rows: usize,
    first_row: Option<usize>,
    out: &mut [f64],
) -> Result<(), String> {
    let n = robot.dof();
    let width = quantity.width(n);
    let mut row_inputs: Vec<&[f64]> = Vec::with_capacity(inputs.len());
    for r in 0..rows {
        row_inputs.clear();
        row_inputs.extend(inputs.iter().map(|x| &x[r * n..(r + 1) * n]));
        let o = &mut out[r * width..(r + 1) * width];
        let at = first_row.map(|f| f + r);
        ws.eval(robot, quantity, &row_inputs, o).map_err(|m| match at {
            Some(row) => format!("row {row}: {m}"),
            None => m,
        })?;
        check_finite(o, at)?;
    }
    Ok(())
}
