//! Candidate faces, exactly: the scaffold of plane intersections, the
//! per-plane arrangements or the adaptive convex partition that cut the
//! planes into faces (one switch between them: [`build_candidates`]), and
//! the coverage of each face by the input. Zones, where on its plane a
//! plane may cut, are part of the scaffold's input.

pub mod zone;
pub mod scaffold;
pub mod arrangement;
pub mod partition;
pub mod build;
pub mod coverage;

pub use build::{Built, Step, build_candidates, build_candidates_within};
