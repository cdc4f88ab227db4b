//! One module per subcommand; none uses another (what they share lives in `crate::args`,
//! `crate::output`, `crate::figures` and `crate::plot`).

pub mod batch;
pub mod demo;
pub mod dynamics;
pub mod fk;
pub mod ik;
pub mod info;
pub mod sample;
pub mod simulate;
