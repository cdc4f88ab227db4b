//! The command-line grammar (clap derive). Vectors are taken as text and parsed by
//! [`crate::args`] so that errors can name the flag, the entry and the robot.

use std::path::PathBuf;

use batch::MAX_THREADS;
use clap::{Args, Parser, Subcommand, ValueEnum};

const ROBOT_HELP: &str = "Robot file or built-in name. An argument with a path separator or a .toml, .json or .urdf \
                          extension is a file (reference-data files too; write ./NAME for a file without one); \
                          anything else is a built-in: puma560, stanford, panda, planar<N> (1 ≤ N ≤ 10000, e.g. \
                          planar3, planar20), pendulum1, pendulum3";

const EXIT_CODES: &str = "\
Exit codes:
  0  success
  1  the computation ran but did not succeed (inverse kinematics did not converge, the
     simulation diverged): the result is still printed on stdout and the files are written
  2  bad input or an I/O error: one message on stderr, nothing on stdout, no file written

Output files are written atomically (a temporary file renamed at the end), never through a
symbolic link, never over the robot file read, and never two on one path.";

/// Kinematics and dynamics of serial robot arms from DH tables.
///
/// Units are SI (m, rad, kg, s, N, N·m). Vectors are comma-separated numbers; `pi` (also `PI`,
/// `π`) may be used in them, alone or in products and quotients (`pi/2`, `-3*π/4`). A vector
/// that starts with a minus sign can be written as `--q=-0.5,1` or simply `--q -0.5,1`.
#[derive(Debug, Parser)]
#[command(name = "serialink", version, max_term_width = 100, after_help = EXIT_CODES)]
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
    /// Convert a robot: a URDF to a DH robot file (TOML or JSON), a DH robot file or built-in to a URDF.
    Convert(ConvertArgs),
    /// Evaluate many states from a table (.csv with a header, or .npy) on all cores: tau, M, T, J, qdd.
    Batch(BatchArgs),
    /// Write a dataset of random states (q inside the joint limits) and what --compute asks for.
    Sample(SampleArgs),
}

const COMPUTE_HELP: &str = "Comma-separated quantities: tau (inverse dynamics, full model), M (mass matrix), T \
                            (end-effector pose), J (geometric Jacobian, world frame), qdd (forward dynamics, full \
                            model), dtau (dtau/dq, dtau/dqd), dqdd (dqdd/dq, dqdd/dqd, dqdd/dtau; full model). \
                            Output columns: the state columns, then tau1..taun, M1_1..Mn_n, T1_1..T4_4, \
                            J1_1..J6_n, qdd_fd1..qdd_fdn, dtau_dq1_1.., dtau_dqd1_1.., dqdd_dq1_1.., \
                            dqdd_dqd1_1.., dqdd_dtau1_1.. (n x n each, row-major)";

/// `serialink batch`.
#[derive(Debug, Args)]
#[command(after_help = EXIT_CODES)]
pub struct BatchArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The states: a .csv with a header naming the columns q1..qn and, as needed, qd1..qdn,
    /// qdd1..qddn, tau_in1..tau_inn; or a .npy 2-D array (float64, float32 or integers, C or
    /// Fortran order, either byte order) whose columns are q, then optionally qd, qdd, tau_in
    /// (n, 2n or 3n columns; from 4n on the first 4n are q, qd, qdd, tau_in and the rest is
    /// ignored, as in every table `sample` writes and a `batch` table of an input with all four
    /// blocks; a .npy names no columns, so a `batch` table of fewer blocks does not read back).
    #[arg(long, value_name = "FILE")]
    pub input: String,
    #[arg(long, value_name = "KEYS", help = COMPUTE_HELP)]
    pub compute: String,
    /// Output table, .csv (with a header) or .npy (the same columns).
    #[arg(long, value_name = "FILE")]
    pub output: String,
    /// Threads the batch kernels run on (default: one per core, or RAYON_NUM_THREADS).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u16).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u16>,
}

/// `serialink sample`.
#[derive(Debug, Args)]
#[command(after_help = EXIT_CODES)]
pub struct SampleArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Number of states (refused when the table cannot fit on the output's file system).
    #[arg(long, value_name = "N")]
    pub n: u64,
    /// Seed of the random states (SplitMix64): q uniform inside the joint limits (revolute
    /// without limits in [−π, π], prismatic in [0, 1] m), qd, qdd, tau_in uniform in [−1, 1];
    /// the table holds all four blocks, then the computed columns.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    #[arg(long, value_name = "KEYS", help = COMPUTE_HELP)]
    pub compute: String,
    /// Output table, .csv (with a header) or .npy (the same columns).
    #[arg(long, value_name = "FILE")]
    pub output: String,
    /// Threads the batch kernels run on (default: one per core, or RAYON_NUM_THREADS).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u16).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u16>,
}

/// ROBOT, and for a `.urdf` ROBOT which chain to read and in which DH convention: flattened
/// into every command that takes ROBOT.
#[derive(Debug, Clone, Args)]
pub struct RobotArgs {
    #[arg(value_name = "ROBOT", help = ROBOT_HELP)]
    pub robot: String,
    #[command(flatten)]
    pub urdf: UrdfArgs,
}

/// The DH conventions a URDF is extracted in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ConventionArg {
    /// Standard DH: A_i = Rz(θ)·Tz(d)·Tx(a)·Rx(α), frame {i} on joint i+1's axis.
    Standard,
    /// Modified DH (Craig): A_i = Tx(a)·Rx(α)·Rz(θ)·Tz(d), frame {i} on joint i's own axis.
    Modified,
}

/// The help heading of the URDF flags.
const URDF_HEADING: &str = "URDF options (a .urdf ROBOT only)";

/// How a URDF file is read (a usage error with any other robot).
#[derive(Debug, Clone, Default, Args)]
pub struct UrdfArgs {
    /// Tip link of the chain: its frame is the end effector (default: the single leaf link of
    /// the tree; with several leaves the error lists them).
    #[arg(long, value_name = "LINK", help_heading = URDF_HEADING)]
    pub tip: Option<String>,
    /// Root link of the chain: the world frame of T and of gravity (default: the tree's root).
    #[arg(long, value_name = "LINK", help_heading = URDF_HEADING)]
    pub root: Option<String>,
    /// DH convention of the extracted table [default: modified, which keeps each joint's frame
    /// on its own axis].
    #[arg(long, value_enum, value_name = "CONVENTION", help_heading = URDF_HEADING)]
    pub convention: Option<ConventionArg>,
}

/// `serialink info`.
#[derive(Debug, Args)]
#[command(after_help = EXIT_CODES)]
pub struct InfoArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
}

/// The frame a Jacobian is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FrameArg {
    /// The world (base) frame.
    World,
    /// The end-effector (tool) frame.
    Ee,
}

/// `serialink fk`.
#[derive(Debug, Args)]
#[command(after_help = EXIT_CODES)]
pub struct FkArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint coordinates (rad for revolute, m for prismatic joints), one per joint.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
    /// Frame of the Jacobian's rows: `world` (the base frame) or `ee` (the end-effector frame).
    #[arg(long, value_enum, default_value_t = FrameArg::World)]
    pub frame: FrameArg,
    /// Also print every link frame, from frame 0 (the base) to the last joint's frame.
    #[arg(long)]
    pub frames: bool,
    /// Print JSON with the reference-data key names (T, J, frames).
    #[arg(long)]
    pub json: bool,
}

/// `serialink dynamics`.
#[derive(Debug, Args)]
#[command(after_help = EXIT_CODES)]
pub struct DynamicsArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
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
    /// Also print the analytic derivatives dtau_dq, dtau_dqd and, with --tau, dqdd_dq, dqdd_dqd,
    /// dqdd_dtau (links and rotors, friction) and the same with _rigid (links only); row i =
    /// output i, column j = input j.
    #[arg(long)]
    pub derivatives: bool,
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
#[command(
    group(clap::ArgGroup::new("target").required(true).args(["position", "planar", "target_q"])),
    after_help = EXIT_CODES
)]
pub struct IkArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Target position x,y,z of the end effector (m), world frame.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub position: Option<String>,
    /// With --position only: target orientation as roll,pitch,yaw (rad, R = Rz(yaw)·Ry(pitch)·Rx(roll)); 6-D task.
    #[arg(long, value_name = "R,P,Y", allow_hyphen_values = true)]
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
    /// Secondary goal q_des pursued in the null space of the task (default: none, the secondary goal is off).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q_des: Option<String>,
    /// Switch the secondary goal off even with --q-des (the seed's Mq = 0; --q-des then only
    /// reports ‖q − q_des‖).
    #[arg(long)]
    pub no_secondary: bool,
    /// Parameter preset.
    #[arg(long, value_enum, default_value_t = Preset::Seed)]
    pub preset: Preset,
    /// Write every iterate (one row per iteration: it, q1..qn, error) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub trajectory: Option<PathBuf>,
    /// Draw the final posture with the end-effector trail of the iterates to this file: PNG
    /// (1600 px wide) if its name ends in .png, SVG if in .svg (any other name is refused).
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
#[command(after_help = EXIT_CODES)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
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
    /// Record every K-th step (the first and last state are always recorded); the recorded
    /// samples are streamed to --csv as they are produced.
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub record_every: usize,
    /// Write the trajectory (t, q, qd, qdd, tau, kinetic, potential, dissipated) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Draw joint angles and energies over time to this file: PNG (1600 px wide) if its name
    /// ends in .png, SVG if in .svg (any other name is refused).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Print a JSON summary (final state, energies, steps).
    #[arg(long)]
    pub json: bool,
}

/// `serialink convert`.
#[derive(Debug, Args)]
#[command(after_help = CONVERT_HELP)]
pub struct ConvertArgs {
    /// The robot to convert: a URDF file, a DH robot file (.toml, .json) or a built-in name
    /// (the ROBOT rule of the other commands).
    #[arg(value_name = "IN")]
    pub input: String,
    /// The file to write; its extension picks the format: .urdf, .toml or .json.
    #[arg(value_name = "OUT")]
    pub output: PathBuf,
    #[command(flatten)]
    pub urdf: UrdfArgs,
    /// Replace OUT if it exists (never the IN file itself).
    #[arg(long)]
    pub force: bool,
}

const CONVERT_HELP: &str = "\
A URDF is read as its chain root → tip with an exact DH extraction (fixed joints merged,
joints off the chain locked at 0); the DH file reproduces its poses, Jacobians and dynamics.
A URDF written from a DH robot has one link per DH frame; rotor inertias and masses, gear
ratios and motor-side friction go into <serialink:drive> elements that other URDF loaders
ignore (they read the rigid model and <dynamics>): the command says so on stderr.

Exit codes:
  0  success
  2  bad input or an I/O error: one message on stderr, nothing written

OUT is written atomically (a temporary file renamed at the end), never through a symbolic
link, never over IN, and never over an existing file without --force.";

/// `serialink demo`.
#[derive(Debug, Args)]
#[command(after_help = EXIT_CODES)]
pub struct DemoArgs {
    /// Output folder: created if it does not exist; an existing one must be empty or hold an
    /// earlier demo's output (its report.md), see --force.
    #[arg(long, value_name = "DIR", default_value = "out/demo")]
    pub out: PathBuf,
    /// Write into a non-empty --out folder, replacing the files the demo writes (other files are
    /// left alone; a folder holding a symbolic link is still refused).
    #[arg(long)]
    pub force: bool,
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
