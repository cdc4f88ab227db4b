//! The shared linear-algebra layer of serialink.
//!
//! Every algorithm crate of the workspace sits on this crate and on nothing else for its
//! mathematics:
//!
//! * 3-D work uses [glam]'s `f64` types, re-exported here: [`DVec3`] (vectors), [`DMat3`]
//!   (rotations, inertia tensors) and [`DAffine3`] (rigid transforms). glam matrices are
//!   column-major: `m.x_axis` is the first column.
//! * Dense n-dimensional matrices are [faer] matrices, re-exported as [`Mat`], [`MatRef`] and
//!   [`MatMut`] (column-major, `m[(row, col)]`).
//! * The dense operations the algorithms need (Cholesky factorisation of a symmetric positive
//!   definite matrix into preallocated storage and solves with that factor) are named by one
//!   trait, [`DenseBackend`], with two implementations: [`FaerBackend`] (faer's blocked
//!   kernels, best for large n) and [`NativeBackend`] (plain loops over one flat buffer, best
//!   for the small n of robot arms).
//!   [`AutoBackend`] picks between them by size (forward dynamics uses it; inverse
//!   kinematics, whose damped systems are at most 6 × 6, uses [`NativeBackend`]).
//! * A few rotation helpers that several crates share: [`so3_log`] (axis–angle vector of a
//!   rotation), [`so3_exp`], and glam↔faer conversions.
//! * [`SplitMix64`]: a seeded generator of uniform numbers, reproducible without a dependency
//!   (ik-solver's random restarts; the test kit's random robots).
//! * [`fast_sin_cos`]: sine and cosine of a joint angle with one shared range reduction,
//!   within 2 ulp of `f64::sin_cos` (the bound its tests check), faster than it and faster
//!   still over a slice ([`fast_sin_cos_slice`]); forward kinematics spends a large share of
//!   its time there.
//!
//! * [`Real`]: the number type every rigid-body algorithm is written over, `f64` for one
//!   state and [`Pack`] (pulp's SIMD vectors, one state per lane) for many, with the small
//!   vectors and matrices over it ([`V3`], [`M3`]) and a DH twist's `Rx(α)` ([`Twist`]).
//!
//! * [`InputError`], the one error type for bad input to any algorithm of the workspace (a
//!   vector of the wrong length or with NaN/∞, a workspace built for another robot size), and
//!   the checks that produce it: [`check_len`], [`check_finite`], [`check_vector`],
//!   [`check_workspace`].
//!
//! Nothing in this crate allocates after construction of a backend with its capacity.
//!
//! # Example
//! ```
//! use linalg::{AutoBackend, DenseBackend, Mat};
//! let a = Mat::from_fn(3, 3, |i, j| if i == j { 4.0 } else { 1.0 });
//! let mut backend = AutoBackend::with_capacity(3);
//! backend.cholesky(a.as_ref())?;
//! let mut b = [6.0, 6.0, 6.0];
//! backend.cholesky_solve_in_place(&mut b)?;
//! assert!((b[0] - 1.0).abs() < 1e-15);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod backend;
mod cholesky;
mod convert;
mod error;
mod faer_backend;
mod input;
mod native;
mod real;
mod rng;
mod so3;
mod trig;
mod vec3;

pub use backend::{AUTO_FAER_THRESHOLD, AutoBackend, DenseBackend};
pub use cholesky::{cholesky_scale, cholesky_solve, cholesky_update};
pub use convert::{
    affine_to_mat4, affine_to_rows, mat_to_rows, mat3_from_rows, mat3_to_rows, rows_to_affine, write_mat3,
};
pub use error::LinalgError;
pub use faer_backend::FaerBackend;
pub use glam::{DAffine3, DMat3, DMat4, DQuat, DVec3};
pub use input::{InputError, check_finite, check_len, check_vector, check_workspace};
pub use native::NativeBackend;
pub use real::{Pack, Real, soa_index};
pub use rng::SplitMix64;
pub use so3::{so3_exp, so3_log};
pub use trig::{FAST_SIN_COS_LIMIT, fast_sin_cos, fast_sin_cos_slice, fast_sin_cos_slice_fused};
pub use vec3::{K, KV3, M3, Twist, V3, cross_add, dot, m_mul_skew, m_sub, m_sub_outer, m_t, skew, sub_mul};

/// Owned dense matrix (faer, column-major).
pub type Mat = faer::Mat<f64>;
/// Borrowed dense matrix view (faer).
pub type MatRef<'a> = faer::MatRef<'a, f64>;
/// Mutable dense matrix view (faer).
pub type MatMut<'a> = faer::MatMut<'a, f64>;
