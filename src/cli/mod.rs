//! Subcommands of the `structura` binary that need more than a few lines.

pub mod bench;
pub mod segment;
pub mod simplify;
pub mod synth;
