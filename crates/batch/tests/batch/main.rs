//! The batch kernels against the scalar kernels, bad input, streaming and IK.

mod derivatives;
mod errors;
mod ik;
mod lanes;
mod quantity;
mod scalar;
mod stream;
mod support;
