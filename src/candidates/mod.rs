//! Candidate faces, exactly: the scaffold of plane intersections, the
//! per-plane arrangements or the adaptive convex partition that cut the
//! planes into faces (one switch between them: [`build_candidates`]), and
//! the coverage of each face by the input, all from the exact input
//! [`crate::planes::input`] makes (planes, adjacency, zones).

pub mod scaffold;
pub mod arrangement;
pub mod partition;
pub mod build;
pub mod coverage;

/// Zones are the planes' (`crate::planes::zone`); named here too, where
/// they were.
pub use crate::planes::zone;
pub use build::{Built, Step, build_candidates, build_candidates_within};
