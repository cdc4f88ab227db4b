//! One module per subcommand.

pub mod demo;
pub mod dynamics;
pub mod fk;
pub mod ik;
pub mod info;
pub mod simulate;
