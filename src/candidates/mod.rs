//! Candidate faces, exactly: the scaffold of plane intersections, the
//! per-plane arrangements or the adaptive convex partition that cut the
//! planes into faces, and the coverage of each face by the input.

pub mod scaffold;
pub mod arrangement;
pub mod partition;
pub mod coverage;
