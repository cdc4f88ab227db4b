//! Batch evaluation of serial-robot kinematics and dynamics: many configurations per call,
//! all cores.
//!
//! Users who generate data (learned dynamics models, reachability maps, IK over large target
//! sets, Monte-Carlo identification) evaluate one robot at millions of states. The functions
//! here take flat row-major buffers, one configuration per row (numpy's C order):
//! q, q̇, q̈, τ are N × n, poses N × 16 (4 × 4 row-major), Jacobians N × 6n (6 × n row-major,
//! world frame, rows `vx vy vz ωx ωy ωz`), mass matrices N × n²; N = `q.len() / n`.
//!
//! | function | computes | reference key |
//! | --- | --- | --- |
//! | [`fk`] | end-effector pose | `T` |
//! | [`fk_jacobian`] | pose and geometric Jacobian | `T`, `J` |
//! | [`rnea`] | τ, full model (gravity, friction, rotors) | `tau` |
//! | [`rnea_rigid`] | τ, rigid links with gravity | `tau_rigid` |
//! | [`gravity`] | g(q) with rotor masses | `gravity_torque` |
//! | [`bias`] | C(q, q̇)·q̇ + g(q) + friction, full model | |
//! | [`mass_matrix`] / [`mass_matrix_rigid`] | M(q) by the CRBA | `M` / `M_rigid` |
//! | [`forward_dynamics`] / [`forward_dynamics_rigid`] | q̈(q, q̇, τ): ABA, or CRBA + Cholesky for the full rotor model | `qdd_fd` / `qdd_fd_rigid` |
//! | [`ik`] | one independent IK solve per row | |
//! | [`rnea_derivatives`] | τ, ∂τ/∂q, ∂τ/∂q̇ | `derivatives/`: `dtau_dq`, `dtau_dqd` |
//! | [`forward_dynamics_derivatives`] | q̈, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ | `derivatives/`: `dqdd_dq`, `dqdd_dqd`, `dqdd_dtau` |
//!
//! [`compute`] is the one entry point every interface uses: it evaluates any [`Quantity`] (the
//! one vocabulary of the quantities: name as the command line spells it, shape per state,
//! inputs read, reference keys) at N states, as the functions above do (a batch of one
//! included, whose rows agree bit for bit with a larger batch's). [`compute_one`] is its form
//! for one state given as such: the scalar kernels of `kinematics` and `rnea_dynamics` on the
//! calling thread with the workspaces the model keeps (no allocation once they are built).
//! Both check every result they write for finiteness: a caller does not check again.
//!
//! [`for_each_chunk`] is the streaming form: the caller fills chunks of states and receives
//! the results chunk by chunk, in memory independent of the stream's length.
//!
//! Model/Data: a [`BatchModel`] is built once from a robot; each call cuts its rows into
//! chunks and, with the default feature `parallel`, runs them on rayon's global thread pool
//! (its size is the caller's: `rayon::ThreadPoolBuilder::build_global`, or `install` in a
//! local pool; a task gets at least about 2 µs of work, so that a call of a few dozen states
//! stays on one thread), one workspace per task, none per configuration; the model keeps the
//! workspaces between calls, so a repeated call allocates nothing (from a thread outside any
//! pool: only the list of its threads' workspaces and the job rayon boxes for each pool thread
//! that helps). Every error about a row
//! names it ([`BatchError`]); so does a result that is not finite although its inputs are
//! (they overflow: [`BatchError::NonFinite`]), checked while the chunk is in cache.
//!
//! A call from a thread outside any pool (a program's `main`, Python) works on that thread,
//! and on threads of rayon's global pool beside it when it has at least 8 µs of estimated work
//! for each: rayon alone would hand the call to the pool and put the caller to sleep until it
//! is done. A loop of calls still runs fastest inside a pool (`pool.install(|| for … { fk(…) })`).
//! Measurements: `benches/RESULTS.md`.
//!
//! # SIMD across configurations
//! [`fk`], [`fk_jacobian`], [`rnea`], [`rnea_rigid`], [`gravity`], [`bias`],
//! [`mass_matrix`], [`mass_matrix_rigid`] (CRBA), [`forward_dynamics`] and
//! [`forward_dynamics_rigid`] (ABA, or CRBA + Cholesky for Siciliano's full rotor model with
//! coupled rotors) run the algorithms of `kinematics` and `rnea_dynamics`, written once over
//! `linalg::Real`, on `linalg::Pack` lanes: structure-of-arrays buffers, one configuration
//! per SIMD lane, the width chosen at run time (AVX-512: 8 lanes; AVX2 + FMA: 4; SSE 4.2,
//! NEON: 2; otherwise 1), the joint angles' sines and cosines by linalg's fdlibm kernels
//! vectorised at that width. The RNEA family covers every robot and option (both rotor
//! models). Not covered, and run one state at a time (`rnea_dynamics`, `ik_solver`) row by
//! row, still on all cores: the mass matrix of chains of more than 32
//! joints, the full rotor model's forward dynamics of chains of
//! `rnea_dynamics::BASE_FRAME_FROM` joints or more, [`ik`], and the derivatives
//! ([`rnea_derivatives`], [`forward_dynamics_derivatives`]: microseconds a row, in tasks of 4
//! rows).
//! Results agree with the one-state results to 1e-14 relative to a row's largest entry (floor
//! 1; the lanes use fused multiply-adds where the CPU has them, so the last bits may differ);
//! a torque whose rigid-link part and rotor and friction terms cancel agrees to 1e-14 of the
//! larger part. [`BatchModel::with_lanes`] picks a narrower width than the CPU's widest
//! ([`Lanes::Avx2`], [`Lanes::Sse42`]), the one-lane path or one state at a time instead, for
//! comparisons; [`Lanes::width`] says how many configurations a choice evaluates side by side
//! on this CPU.
//!
//! # Example
//! ```
//! use batch::{BatchModel, fk, rnea};
//!
//! let m = BatchModel::builtin("puma560")?;
//! let n = m.dof();
//! let rows = 3;
//! let q: Vec<f64> = (0..rows * n).map(|i| 0.1 * i as f64).collect();
//! let qd = vec![0.5; rows * n];
//! let qdd = vec![0.0; rows * n];
//! let mut tau = vec![0.0; rows * n];
//! rnea(&m, &q, &qd, &qdd, &mut tau)?;
//! let mut poses = vec![0.0; rows * 16];
//! fk(&m, &q, &mut poses)?;
//! assert_eq!(&poses[12..16], &[0.0, 0.0, 0.0, 1.0]);
//!
//! // bad input names the row and the column
//! let mut bad = q.clone();
//! bad[n + 2] = f64::NAN;
//! let err = rnea(&m, &bad, &qd, &qdd, &mut tau).unwrap_err();
//! assert!(err.to_string().starts_with("row 1: `q[2]`"), "{err}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod crba;
mod derivatives;
mod drive;
mod error;
mod fk;
mod forward;
mod ik;
mod lanes;
mod model;
mod quantity;
mod rnea;
mod stream;
mod workspaces;

/// The most threads a caller of the batch kernels should start for them (the command line's
/// `--threads` and `RAYON_NUM_THREADS`, Python's `set_num_threads`): more than any machine's
/// cores, so that a typo such as 10⁶ is refused instead of starting a million threads.
pub const MAX_THREADS: usize = 4096;

pub use crba::{mass_matrix, mass_matrix_rigid};
pub use derivatives::{
    ForwardDynamicsDerivativesOut, RneaDerivativesOut, forward_dynamics_derivatives, rnea_derivatives,
};
pub use error::{AlgorithmError, BatchError};
pub use fk::{POSE_WIDTH, fk, fk_jacobian};
pub use forward::{forward_dynamics, forward_dynamics_rigid};
pub use ik::{IkRowStatus, ik};
pub use lanes::Lanes;
pub use model::BatchModel;
pub use quantity::{Input, Quantity, Shape, States, Terms, compute, compute_one, quantity_named};
pub use rnea::{bias, gravity, rnea, rnea_rigid, rnea_with};
pub use stream::{ChunkResults, Quantities, StateChunk, StateRowMut, for_each_chunk};

pub use ik_solver::{IkOptions, Target};
pub use rnea_dynamics::RneaOptions;
