//! The command-line grammar (clap derive). Vectors are taken as text and parsed by
//! [`crate::args`] so that errors can name the flag, the entry and the robot.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

const ROBOT_HELP: &str = "Built-in robot name (puma560, stanford, panda, planar3, planar20, planar<N>, pendulum1, \
                          pendulum3) or path to a .toml/.json robot file (reference-data files too)";

/// Kinematics and dynamics of serial robot arms from DH tables.
///
/// Units are SI (m, rad, kg, s, N, N·m). Vectors are comma-separated numbers; `pi` may be
/// used in them (`pi/2`, `-3*pi/4`). A vector that starts with a minus sign can be written
/// as `--q=-0.5,1` or simply `--q -0.5,1`.
#[derive(Debug, Parser)]
#[command(name = "serialink", version, max_term_width = 100)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the DH table, inertial and drive parameters and warnings of a robot.
    Info(InfoArgs),
    /// End-effector pose T (4×4) and geometric Jacobian J (6×n) at a configuration.
    Fk(FkArgs),
    /// Inverse dynamics, mass matrix, gravity and Coriolis torques (and forward dynamics with --tau).
    Dynamics(DynamicsArgs),
    /// Inverse kinematics by damped least squares with an optional null-space secondary goal.
    Ik(IkArgs),
    /// Simulate the arm under gravity and an actuation law; write its trajectory.
    Simulate(SimulateArgs),
    /// Reproduce every experiment of the seed report with figures, CSV data and report.md.
    Demo(DemoArgs),
}

/// `serialink info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    #[arg(value_name = "ROBOT", help = ROBOT_HELP)]
    pub robot: String,
}

/// `serialink fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    #[arg(value_name = "ROBOT", help = ROBOT_HELP)]
    pub robot: String,
    /// Joint coordinates (rad for revolute, m for prismatic joints), one per joint.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
    /// Also print every link frame {0} (base) … {n}.
    #[arg(long)]
    pub frames: bool,
    /// Print JSON with the reference-data key names (T, J, frames).
    #[arg(long)]
    pub json: bool,
}

/// `serialink dynamics`.
#[derive(Debug, Args)]
pub struct DynamicsArgs {
    #[arg(value_name = "ROBOT", help = ROBOT_HELP)]
    pub robot: String,
    /// Joint coordinates q (rad or m).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
    /// Joint velocities q̇ (rad/s or m/s).
    #[arg(long, value_name = "QD", allow_hyphen_values = true)]
    pub qd: String,
    /// Joint accelerations q̈ (rad/s² or m/s²).
    #[arg(long, value_name = "QDD", allow_hyphen_values = true)]
    pub qdd: String,
    /// Applied joint torques/forces for forward dynamics (N·m or N): adds qdd_fd and qdd_fd_rigid.
    #[arg(long, value_name = "TAU", allow_hyphen_values = true)]
    pub tau: Option<String>,
    /// Print JSON with the reference-data key names.
    #[arg(long)]
    pub json: bool,
}

/// IK parameter presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// The seed's values: k = 0.3, K = I, Δt = 0.05, stop when ‖e‖ < 0.5.
    Seed,
    /// Tight tolerance (1e-9) with adaptive damping.
    Precise,
}

/// `serialink ik`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("target").required(true).args(["position", "planar", "target_q"])))]
pub struct IkArgs {
    #[arg(value_name = "ROBOT", help = ROBOT_HELP)]
    pub robot: String,
    /// Target position x,y,z of the end effector (m), world frame.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub position: Option<String>,
    /// With --position: target orientation as roll,pitch,yaw (rad, R = Rz(yaw)·Ry(pitch)·Rx(roll)); 6-D task.
    #[arg(long, value_name = "R,P,Y", allow_hyphen_values = true, requires = "position")]
    pub rpy: Option<String>,
    /// Planar target x,y,phi (m, m, rad): position in the x–y plane and rotation about z.
    #[arg(long, value_name = "X,Y,PHI", allow_hyphen_values = true)]
    pub planar: Option<String>,
    /// Target = the full pose FK(Q) of this configuration.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub target_q: Option<String>,
    /// Start configuration (default: zeros).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q0: Option<String>,
    /// Secondary goal q_des pursued in the null space of the task (default: the start configuration).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q_des: Option<String>,
    /// Switch the secondary goal off (the seed's Mq = 0).
    #[arg(long)]
    pub no_secondary: bool,
    /// Parameter preset.
    #[arg(long, value_enum, default_value_t = Preset::Seed)]
    pub preset: Preset,
    /// Write every iterate (one row per iteration: it, q1..qn, error) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub trajectory: Option<PathBuf>,
    /// Draw the final posture with the end-effector trail of the iterates to this file: PNG
    /// (1600 px wide) if its name ends in .png, SVG otherwise.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Print JSON (status, iterations, q, error, T).
    #[arg(long)]
    pub json: bool,
}

/// Integration schemes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Explicit Euler.
    Euler,
    /// Semi-implicit (symplectic) Euler: the seed's loop.
    SemiImplicit,
    /// Classic fourth-order Runge–Kutta.
    Rk4,
    /// Adaptive Dormand–Prince 5(4); --dt is the output interval.
    Dopri5,
}

/// `serialink simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[arg(value_name = "ROBOT", help = ROBOT_HELP)]
    pub robot: String,
    /// Initial joint coordinates (default: zeros).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q0: Option<String>,
    /// Initial joint velocities (default: zeros).
    #[arg(long, value_name = "QD", allow_hyphen_values = true)]
    pub qd0: Option<String>,
    /// Simulated time (s).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub duration: f64,
    /// Time step (s); the output interval of dopri5.
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub dt: f64,
    /// Integration scheme.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rk4)]
    pub integrator: IntegratorArg,
    /// Actuation: `zero`, `constant=TAU` (one torque per joint), `pd=Q` (PD control to the
    /// setpoint Q with --kp, --kd) or `computed-torque=Q` (inverse-dynamics control to Q).
    #[arg(long, value_name = "LAW", default_value = "zero", allow_hyphen_values = true)]
    pub torque: String,
    /// Proportional gain(s) of `pd` (N·m/rad) and `computed-torque` (1/s²): one value for every
    /// joint or one per joint.
    #[arg(long, value_name = "KP", default_value = "100", allow_hyphen_values = true)]
    pub kp: String,
    /// Derivative gain(s) of `pd` (N·m·s/rad) and `computed-torque` (1/s).
    #[arg(long, value_name = "KD", default_value = "20", allow_hyphen_values = true)]
    pub kd: String,
    /// Record every K-th step (the first and last state are always recorded).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub record_every: usize,
    /// Write the trajectory (t, q, qd, qdd, tau, kinetic, potential, dissipated) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Draw joint angles and energies over time to this file: PNG (1600 px wide) if its name
    /// ends in .png, SVG otherwise.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Print a JSON summary (final state, energies, steps).
    #[arg(long)]
    pub json: bool,
}

/// `serialink demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output folder (created if needed).
    #[arg(long, value_name = "DIR", default_value = "out/demo")]
    pub out: PathBuf,
    /// Figure files: png (1600 px wide, animations as GIF), svg (animations as self-playing
    /// SVG) or both.
    #[arg(long, value_enum, default_value_t = FigureFormats::Both)]
    pub format: FigureFormats,
    /// Short simulations (a few seconds instead of until rest): every file, for tests.
    #[arg(long, hide = true)]
    pub quick: bool,
}

/// Which files the demo draws its figures to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FigureFormats {
    /// PNG figures and GIF animations.
    Png,
    /// SVG figures and self-playing SVG animations.
    Svg,
    /// Both.
    Both,
}
