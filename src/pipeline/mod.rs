//! The whole pipeline and its parameters: [`simplify`] runs the stages in
//! order under one time budget ([`budget`]); [`params`] holds every tunable.

pub mod params;
pub mod budget;
pub mod simplify;
