//! Axis-aligned boxes with exact bounds.

use super::number::Number;
use super::plane::ExactPlane;
use super::point::ExactPoint;

/// Where a point lies with respect to a box.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BoxSide {
    /// Strictly inside.
    Inside,
    /// On a face, edge or corner.
    Boundary,
    /// Outside.
    Outside,
}

/// An axis-aligned box `[min, max]` with exact bounds.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ExactBox<N> {
    /// Smallest corner.
    pub min: [N; 3],
    /// Largest corner.
    pub max: [N; 3],
}

impl<N: Number> ExactBox<N> {
    /// The box with these f64 corners, converted exactly; None when a bound
    /// is not finite or `min > max` on some axis.
    pub fn from_f64(min: [f64; 3], max: [f64; 3]) -> Option<Self> {
        let min = ExactPoint::<N>::from_f64(min)?.coords;
        let max = ExactPoint::<N>::from_f64(max)?.coords;
        (0..3)
            .all(|i| min[i] <= max[i])
            .then_some(ExactBox { min, max })
    }

    /// Whether `p` is inside, on the boundary of, or outside the box (exact).
    pub fn classify(&self, p: &ExactPoint<N>) -> BoxSide {
        let mut on_face = false;
        for i in 0..3 {
            let c = &p.coords[i];
            if c < &self.min[i] || c > &self.max[i] {
                return BoxSide::Outside;
            }
            on_face |= c == &self.min[i] || c == &self.max[i];
        }
        if on_face {
            BoxSide::Boundary
        } else {
            BoxSide::Inside
        }
    }

    /// The six face planes with outward normals (the box is their negative
    /// side): `x = min.x`, `x = max.x`, then y, then z.
    pub fn planes(&self) -> [ExactPlane<N>; 6] {
        let face = |axis: usize, value: &N, outward: i64| {
            let mut c = [
                N::zero(),
                N::zero(),
                N::zero(),
                value.mul(&N::from_i64(-outward)),
            ];
            c[axis] = N::from_i64(outward);
            ExactPlane::from_coefficients(c).expect("non-zero normal")
        };
        [
            face(0, &self.min[0], -1),
            face(0, &self.max[0], 1),
            face(1, &self.min[1], -1),
            face(1, &self.max[1], 1),
            face(2, &self.min[2], -1),
            face(2, &self.max[2], 1),
        ]
    }
}
