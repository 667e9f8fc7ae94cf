//! Exact points and the point of three planes.

use super::number::Number;
use super::plane::ExactPlane;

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

/// The 3 × 3 determinant of rows `r`.
pub(crate) fn det3<N: Number>(r: [[&N; 3]; 3]) -> N {
    let minor = |i: usize, j: usize| r[1][i].mul(r[2][j]).sub(&r[1][j].mul(r[2][i]));
    r[0][0]
        .mul(&minor(1, 2))
        .sub(&r[0][1].mul(&minor(0, 2)))
        .add(&r[0][2].mul(&minor(0, 1)))
}

/// Cramer's rule for the 3 × 3 system of `rows` (see [`Number::solve3`]).
pub(crate) fn cramer<N: Number>(rows: [&[N; 4]; 3]) -> Option<[N; 3]> {
    let m = |i: usize| [&rows[i][0], &rows[i][1], &rows[i][2]];
    let det = det3([m(0), m(1), m(2)]);
    if det.is_zero() {
        return None;
    }
    let minus_d = rows.map(|row| row[3].neg());
    let coordinate = |column: usize| {
        let replaced = |i: usize| {
            let mut row = m(i);
            row[column] = &minus_d[i];
            row
        };
        det3([replaced(0), replaced(1), replaced(2)]).div(&det)
    };
    Some([coordinate(0), coordinate(1), coordinate(2)])
}

/// The common point of three planes, or None when their normals are
/// linearly dependent (two parallel planes, or three through one line).
///
/// The result does not depend on the order of the planes: it is the unique
/// solution of the system, computed exactly by Cramer's rule.
pub fn triple_point<N: Number>(
    p: &ExactPlane<N>,
    q: &ExactPlane<N>,
    r: &ExactPlane<N>,
) -> Option<ExactPoint<N>> {
    let coords = N::solve3([p, q, r].map(ExactPlane::coefficients))?;
    super::filter::note_construction();
    Some(ExactPoint { coords })
}
