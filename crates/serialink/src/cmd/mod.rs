//! One module per subcommand; none uses another (what they share lives in `crate::args`,
//! `crate::output` and `crate::figures`).

pub mod batch;
pub mod convert;
pub mod demo;
pub mod dynamics;
pub mod fk;
pub mod ik;
pub mod info;
pub mod sample;
pub mod simulate;
