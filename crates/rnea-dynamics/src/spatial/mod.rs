//! The spatial layer of every dynamics algorithm, in local DH link frames: link bodies with
//! their rotors (computed once per robot), the DH step applied to vectors, symmetric inertias
//! and wrenches, and the poses of the frames. `generic` is written over the number type
//! ([`linalg::Real`]) for the algorithms that run on one state and on SIMD packs of states;
//! `scalar` is its `f64` form for the algorithms not yet moved to it.

pub(crate) mod generic;
mod scalar;

pub(crate) use scalar::*;
