//! TEMPORARY stand-in for rnea-dynamics' option types until that crate lands.
#![allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motors {
    None,
    Model,
}
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RneaOptions {
    pub gravity: bool,
    pub friction: bool,
    pub motors: Motors,
}
impl RneaOptions {
    pub const FULL: Self = Self { gravity: true, friction: true, motors: Motors::Model };
    pub const RIGID: Self = Self { gravity: true, friction: false, motors: Motors::None };
}
