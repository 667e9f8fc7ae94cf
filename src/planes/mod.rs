//! The supporting planes made exact and regular, and the rest of what the
//! candidates are cut from ([`input`]): the ground plane and the terrain,
//! each plane's zone ([`zone`]), near-concurrent corners made exactly
//! concurrent ([`corners`]), and parallel, orthogonal and symmetric
//! normals made exact ([`regularity`]).

mod grid;
pub mod zone;
pub mod regularity;
pub mod corners;
pub mod input;

use serde::Serialize;

/// Index of a supporting plane in the scaffold's input: region planes
/// first (the ground plane last among them), then the six box planes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct PlaneId(pub u32);

id_index!(PlaneId);
