//! Exact points.

use super::number::Number;

/// A point with exact rational coordinates.
///
/// Rationals are kept reduced, so equal points compare and hash equal
/// whichever planes they were constructed from: this is how corners where
/// four or more planes meet become one vertex.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExactPoint<N> {
    /// `[x, y, z]`.
    pub coords: [N; 3],
}

impl<N: Number> ExactPoint<N> {
    /// The exact value of an f64 point; None when a coordinate is not finite.
    pub fn from_f64(p: [f64; 3]) -> Option<Self> {
        let [x, y, z] = p.map(N::from_f64);
        Some(ExactPoint {
            coords: [x?, y?, z?],
        })
    }

    /// The coordinates, each rounded to the nearest f64 (ties to even).
    pub fn to_f64(&self) -> [f64; 3] {
        self.coords.clone().map(|c| c.to_f64())
    }
}
