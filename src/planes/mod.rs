//! The supporting planes made exact and regular: near-concurrent corners
//! made exactly concurrent, and parallel, orthogonal and symmetric normals
//! made exact, before the scaffold is built on them.

mod grid;
pub mod regularity;
pub mod corners;

use serde::Serialize;

/// Index of a supporting plane in the scaffold's input: region planes
/// first (the ground plane last among them), then the six box planes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct PlaneId(pub u32);

id_index!(PlaneId);
