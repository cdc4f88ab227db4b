//! `serialink dynamics ROBOT --q Q --qd QD --qdd QDD [--tau TAU] [--derivatives] [--json]`:
//! inverse dynamics, mass matrix, gravity and Coriolis torques, forward dynamics and, with
//! `--derivatives`, their analytic derivatives, each with exactly the meaning of the reference
//! data's key of the same name (`tests/data/reference/README.md` and `derivatives/README.md`).

use std::fmt::Write as _;

use dh_model::Robot;
use linalg::LinalgError;
use rnea_dynamics::{
    DerivativesWorkspace, DynamicsError, DynamicsWorkspace, FdMethod, FdWorkspace, Motors, RneaOptions,
    coriolis_torques, crba, forward_dynamics, forward_dynamics_derivatives, gravity_torques, kinetic_energy,
    potential_energy, rnea, rnea_derivatives,
};
use serde_json::json;

use crate::args::{joint_vector, require_dense_size};
use crate::cli::DynamicsArgs;
use crate::error::CliError;
use crate::output::{
    JsonItem, Matrix, check_finite, diag, emit_with, fixed, robot_line, section, write_json_object, write_section,
};

/// What overflows when a dynamics quantity is not finite.
const INPUTS: &str = "q, qd, qdd, tau or the robot's parameters";

/// Every quantity of one state, named as in the reference data.
#[derive(Debug, Clone)]
pub struct DynamicsReport {
    /// `M(q)·q̈ + C(q,q̇)·q̇ + g(q) + friction(q̇)`, links and rotors.
    pub tau: Vec<f64>,
    /// RNEA of the rigid links alone (no rotors, no friction).
    pub tau_rigid: Vec<f64>,
    /// Joint-space inertia matrix of links and rotors.
    pub m: Matrix,
    /// Joint-space inertia matrix of the rigid links.
    pub m_rigid: Matrix,
    /// g(q) = τ(q, 0, 0) without friction, link and rotor masses.
    pub gravity_torque: Vec<f64>,
    /// C(q,q̇)·q̇ without gravity and friction, links and rotors.
    pub coriolis_torque: Vec<f64>,
    /// ½·q̇ᵀ·M·q̇ (J).
    pub kinetic_energy: f64,
    /// Potential energy of link and rotor masses (J).
    pub potential_energy: f64,
    /// With τ_in: M⁻¹·(τ_in − C·q̇ − g − friction(q̇)).
    pub qdd_fd: Option<Vec<f64>>,
    /// With τ_in: M_rigid⁻¹·(τ_in − C_rigid·q̇ − g_rigid).
    pub qdd_fd_rigid: Option<Vec<f64>>,
}

fn dyn_err(e: impl std::fmt::Display) -> CliError {
    CliError::algorithm("dynamics", e)
}

/// The derivatives of one state, each n × n (row i = output i, column j = input j), named as
/// in the derivative reference data (`tests/data/reference/derivatives/README.md`).
#[derive(Debug, Clone)]
pub struct DerivativesReport {
    /// `(key, rows)`: `dtau_dq`, `dtau_dqd` and, with τ_in, `dqdd_dq`, `dqdd_dqd`,
    /// `dqdd_dtau` of the full model (rotors, friction), then the same keys with `_rigid`
    /// (links only).
    pub matrices: Vec<(String, Matrix)>,
    /// The joints (0-based) at a Coulomb kink: q̇_i = 0 with Coulomb friction, where τ_i jumps
    /// and column i of `dtau_dqd` and `dqdd_dqd` holds the one-sided derivative.
    pub coulomb_kinks: Vec<usize>,
}

impl DerivativesReport {
    /// The matrix of `key`, if computed.
    #[must_use]
    pub fn get(&self, key: &str) -> Option<&Matrix> {
        self.matrices.iter().find(|(k, _)| k == key).map(|(_, m)| m)
    }
}

/// The derivative keys of the full model, in output order (one line each in the text output).
const DERIVATIVE_TITLES: [(&str, &str); 5] = [
    ("dtau_dq", "∂τ/∂q"),
    ("dtau_dqd", "∂τ/∂qd"),
    ("dqdd_dq", "∂qdd/∂q"),
    ("dqdd_dqd", "∂qdd/∂qd"),
    ("dqdd_dtau", "∂qdd/∂tau = M⁻¹"),
];

/// A singular mass matrix in the forward-dynamics derivatives, in the words of [`forward`].
fn fd_derivatives_err(e: DynamicsError) -> CliError {
    let message = match e {
        DynamicsError::Linalg(LinalgError::NotPositiveDefinite { index, pivot }) => format!(
            "the mass matrix is singular at joint {} (Cholesky pivot {pivot:e}): does every joint move some mass \
             or rotor inertia?",
            index + 1
        ),
        e => e.to_string(),
    };
    CliError::Algorithm { what: "forward dynamics derivatives", message }
}

/// The analytic derivatives at (q, q̇, q̈) and, with `tau_in`, of the forward dynamics at
/// (q, q̇, τ_in): `rnea_dynamics::rnea_derivatives` and
/// `rnea_dynamics::forward_dynamics_derivatives`, full model then rigid links. Every matrix is
/// checked as it is computed: the first one that overflows is named. Each matrix is kept once,
/// in one allocation made fallibly.
///
/// # Errors
/// [`CliError::Overflow`] for a non-finite entry, [`CliError::Algorithm`] for a singular mass
/// matrix or an algorithm's error, [`CliError::OutOfMemory`] for a matrix whose memory cannot
/// be had.
pub fn derivatives(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau_in: Option<&[f64]>,
) -> Result<DerivativesReport, CliError> {
    require_dense_size("dynamics", robot)?;
    let mut ws = DerivativesWorkspace::new(robot);
    let mut matrices = Vec::new();
    let mut coulomb_kinks = Vec::new();
    let mut push = |key: String, m: linalg::MatRef<'_>| {
        let m = Matrix::of(&key, m, INPUTS)?;
        matrices.try_reserve(1).map_err(|_| CliError::OutOfMemory { what: "the derivatives".into(), bytes: 64 })?;
        matrices.push((key, m));
        Ok::<(), CliError>(())
    };
    for (suffix, opts) in [("", RneaOptions::FULL), ("_rigid", RneaOptions::RIGID)] {
        let d = rnea_derivatives(robot, &mut ws, q, qd, qdd, opts).map_err(dyn_err)?;
        if suffix.is_empty() {
            coulomb_kinks = d.coulomb_kink.iter().enumerate().filter(|(_, k)| **k).map(|(i, _)| i).collect();
        }
        push(format!("dtau_dq{suffix}"), d.dtau_dq)?;
        push(format!("dtau_dqd{suffix}"), d.dtau_dqd)?;
        if let Some(t) = tau_in {
            let f = forward_dynamics_derivatives(robot, &mut ws, q, qd, t, opts).map_err(fd_derivatives_err)?;
            push(format!("dqdd_dq{suffix}"), f.dqdd_dq)?;
            push(format!("dqdd_dqd{suffix}"), f.dqdd_dqd)?;
            push(format!("dqdd_dtau{suffix}"), f.dqdd_dtau)?;
        }
    }
    Ok(DerivativesReport { matrices, coulomb_kinks })
}

/// The stderr note on the joints at a Coulomb kink, if any.
fn coulomb_note(kinks: &[usize], with_fd: bool) -> Option<String> {
    if kinks.is_empty() {
        return None;
    }
    let joints: Vec<String> = kinks.iter().map(|i| (i + 1).to_string()).collect();
    let (s, cols) = if kinks.len() == 1 { ("", "column") } else { ("s", "columns") };
    Some(format!(
        "note: joint{s} {j}: qd = 0 with Coulomb friction, where the friction torque jumps and has no derivative; \
         {cols} {j} of dtau_dqd{fd} hold the one-sided derivative (Coulomb part 0, viscous part only)",
        j = joints.join(", "),
        fd = if with_fd { " and dqdd_dqd" } else { "" },
    ))
}

/// Said where the forward-dynamics derivatives are not computed.
const NO_TAU: &str = "dqdd_dq, dqdd_dqd, dqdd_dtau (and _rigid): not computed without --tau (the forward dynamics \
                      needs the applied torques)";

/// Forward dynamics by rnea-dynamics (CRBA + Cholesky, which covers every rotor model): the q̈ that
/// solves `τ_in = M·q̈ + C·q̇ + g (+ friction)` with the terms of `opts`. A robot whose mass
/// matrix is singular (a joint that moves no mass) is reported with the joint (1-based), not
/// inverted.
fn forward(robot: &Robot, q: &[f64], qd: &[f64], tau_in: &[f64], opts: RneaOptions) -> Result<Vec<f64>, CliError> {
    let mut ws = FdWorkspace::new(robot);
    forward_dynamics(robot, &mut ws, FdMethod::Crba, q, qd, tau_in, opts).map(<[f64]>::to_vec).map_err(|e| {
        let message = match e {
            DynamicsError::Linalg(LinalgError::NotPositiveDefinite { index, pivot }) => format!(
                "the mass matrix is singular at joint {} (Cholesky pivot {pivot:e}): does every joint move some \
                 mass or rotor inertia?",
                index + 1
            ),
            e => format!("{e} (does every joint move some mass or rotor inertia?)"),
        };
        CliError::Algorithm { what: "forward dynamics", message }
    })
}

/// Computes every quantity at (q, q̇, q̈) and, with `tau_in`, the forward dynamics.
pub fn compute(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau_in: Option<&[f64]>,
) -> Result<DynamicsReport, CliError> {
    require_dense_size("dynamics", robot)?;
    let mut ws = DynamicsWorkspace::new(robot);
    // every quantity is checked as it is computed: the first one that overflows is named (M
    // before the forward dynamics that would factor it)
    let vector = |name: &str, v: &[f64]| check_finite(name, v, INPUTS).map(|()| v.to_vec());
    let tau = vector("tau", rnea(robot, &mut ws, q, qd, qdd, RneaOptions::FULL).map_err(dyn_err)?)?;
    let tau_rigid = vector("tau_rigid", rnea(robot, &mut ws, q, qd, qdd, RneaOptions::RIGID).map_err(dyn_err)?)?;
    let m = Matrix::of("M", crba(robot, &mut ws, q, Motors::Model).map_err(dyn_err)?, INPUTS)?;
    let m_rigid = Matrix::of("M_rigid", crba(robot, &mut ws, q, Motors::None).map_err(dyn_err)?, INPUTS)?;
    let gravity_torque = vector("gravity_torque", gravity_torques(robot, &mut ws, q, Motors::Model).map_err(dyn_err)?)?;
    let coriolis_torque =
        vector("coriolis_torque", coriolis_torques(robot, &mut ws, q, qd, Motors::Model).map_err(dyn_err)?)?;
    let kinetic = kinetic_energy(robot, &mut ws, q, qd, Motors::Model).map_err(dyn_err)?;
    check_finite("kinetic_energy", &[kinetic], INPUTS)?;
    let potential = potential_energy(robot, &mut ws, q, Motors::Model).map_err(dyn_err)?;
    check_finite("potential_energy", &[potential], INPUTS)?;
    let (qdd_fd, qdd_fd_rigid) = match tau_in {
        Some(t) => (
            Some(vector("qdd_fd", &forward(robot, q, qd, t, RneaOptions::FULL)?)?),
            Some(vector("qdd_fd_rigid", &forward(robot, q, qd, t, RneaOptions::RIGID)?)?),
        ),
        None => (None, None),
    };
    Ok(DynamicsReport {
        tau,
        tau_rigid,
        m,
        m_rigid,
        gravity_torque,
        coriolis_torque,
        kinetic_energy: kinetic,
        potential_energy: potential,
        qdd_fd,
        qdd_fd_rigid,
    })
}

/// The n × n matrices' worth of memory `dynamics` asks for up front, without and with
/// `--derivatives`: about what its workspaces (rnea-dynamics' and fdyn-sim's, which allocate
/// infallibly) and the results kept take at their peak (planar1000 with `--derivatives`
/// runs in a data limit of 250 MB, without it in 40 MB).
const MATRICES_NEEDED: [usize; 2] = [4, 24];

/// Asks for the memory of `matrices` n × n matrices of f64 and gives it back: where the
/// process's memory is limited (`ulimit -v`, `ulimit -d`), a robot clearly too large for it
/// is an error here rather than an abort in a workspace's allocation. The results themselves
/// are allocated fallibly ([`Matrix::of`]); a limit just above this probe can still be
/// reached inside a workspace.
///
/// # Errors
/// [`CliError::OutOfMemory`].
fn reserve_up_front(n: usize, matrices: usize) -> Result<(), CliError> {
    let values = n.saturating_mul(n).saturating_mul(matrices);
    let mut probe: Vec<f64> = Vec::new();
    probe.try_reserve_exact(values).map_err(|_| CliError::OutOfMemory {
        what: format!("the {matrices} matrices of {n}×{n} values that `dynamics` needs"),
        bytes: values as u128 * 8,
    })
}

/// Runs the command.
pub fn run(args: &DynamicsArgs) -> Result<(), CliError> {
    let robot = args.robot.load()?;
    let q = joint_vector("q", &args.q, &robot)?;
    let qd = joint_vector("qd", &args.qd, &robot)?;
    let qdd = joint_vector("qdd", &args.qdd, &robot)?;
    let tau_in = args.tau.as_deref().map(|t| joint_vector("tau", t, &robot)).transpose()?;
    require_dense_size("dynamics", &robot)?;
    reserve_up_front(robot.dof(), MATRICES_NEEDED[usize::from(args.derivatives)])?;
    let r = compute(&robot, &q, &qd, &qdd, tau_in.as_deref())?;
    let d = if args.derivatives { Some(derivatives(&robot, &q, &qd, &qdd, tau_in.as_deref())?) } else { None };
    if let Some(note) = d.as_ref().and_then(|d| coulomb_note(&d.coulomb_kinks, tau_in.is_some())) {
        diag(&note);
    }

    if args.json {
        let mut small: Vec<(&str, serde_json::Value)> = vec![
            ("robot", json!(robot.name())),
            ("q", json!(q)),
            ("qd", json!(qd)),
            ("qdd", json!(qdd)),
            ("tau", json!(r.tau)),
            ("tau_rigid", json!(r.tau_rigid)),
            ("gravity_torque", json!(r.gravity_torque)),
            ("coriolis_torque", json!(r.coriolis_torque)),
            ("kinetic_energy", json!(r.kinetic_energy)),
            ("potential_energy", json!(r.potential_energy)),
        ];
        if let (Some(t), Some(a), Some(b)) = (&tau_in, &r.qdd_fd, &r.qdd_fd_rigid) {
            small.extend([("tau_in", json!(t)), ("qdd_fd", json!(a)), ("qdd_fd_rigid", json!(b))]);
        }
        let mut entries: Vec<(&str, JsonItem<'_>)> = small.iter().map(|(k, v)| (*k, JsonItem::Value(v))).collect();
        entries.extend([("M", JsonItem::Matrix(&r.m)), ("M_rigid", JsonItem::Matrix(&r.m_rigid))]);
        if let Some(d) = &d {
            entries.extend(d.matrices.iter().map(|(k, m)| (k.as_str(), JsonItem::Matrix(m))));
            if tau_in.is_none() {
                diag(&format!("note: {NO_TAU}"));
            }
        }
        // the keys in order, as a JSON object of them prints
        entries.sort_by(|a, b| a.0.cmp(b.0));
        return emit_with(|w| write_json_object(w, &entries));
    }

    // the text up to the matrices is small; the matrices stream row by row
    let mut s = String::new();
    let _ = writeln!(s, "{}; torques in N·m (N for prismatic joints)", robot_line(&robot));
    let row = |v: &[f64]| vec![v.to_vec()];
    section(&mut s, "tau = M·qdd + C·qd + g + friction (links and rotors)", &row(&r.tau), None);
    section(&mut s, "tau_rigid (rigid links only: no rotors, no friction)", &row(&r.tau_rigid), None);
    section(&mut s, "gravity_torque g(q)", &row(&r.gravity_torque), None);
    section(&mut s, "coriolis_torque C(q,qd)·qd", &row(&r.coriolis_torque), None);
    let mut tail = String::new();
    let _ = writeln!(
        tail,
        "kinetic_energy: {} J\npotential_energy: {} J",
        fixed(r.kinetic_energy, 9),
        fixed(r.potential_energy, 9)
    );
    if let (Some(a), Some(b)) = (&r.qdd_fd, &r.qdd_fd_rigid) {
        section(&mut tail, "qdd_fd = M⁻¹·(tau − C·qd − g − friction)", &row(a), None);
        section(&mut tail, "qdd_fd_rigid = M_rigid⁻¹·(tau − C_rigid·qd − g_rigid)", &row(b), None);
    }
    emit_with(|w| {
        w.write_all(s.as_bytes())?;
        write_section(w, "M (joint-space inertia, links and rotors)", r.m.rows())?;
        write_section(w, "M_rigid (rigid links only)", r.m_rigid.rows())?;
        w.write_all(tail.as_bytes())?;
        if let Some(d) = &d {
            writeln!(w, "derivatives: row i = output i, column j = input j")?;
            for (suffix, what) in [("", "links and rotors, friction"), ("_rigid", "rigid links only")] {
                for (key, symbol) in DERIVATIVE_TITLES {
                    let key = format!("{key}{suffix}");
                    if let Some(m) = d.get(&key) {
                        write_section(w, &format!("{key} = {symbol} ({what})"), m.rows())?;
                    }
                }
            }
            if tau_in.is_none() {
                writeln!(w, "{NO_TAU}")?;
            }
        }
        Ok(())
    })
}
