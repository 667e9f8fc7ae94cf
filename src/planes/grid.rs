//! The grid that regularised normals are put on, and exact planes through
//! f64 points: what corner merging ([`super::corners`]) and normal
//! regularity ([`super::regularity`]) both build with.

use crate::exact::{ExactPlane, Number};

/// The grid of regularised unit normals' components: 2^-24.
const NORMAL_GRID: f64 = 16_777_216.0;

/// `x` rounded to the grid of regularised normals' components.
pub(crate) fn grid(x: f64) -> f64 {
    (x * NORMAL_GRID).round() / NORMAL_GRID
}

/// Whether `plane`, put in place of plane `i`, would be another of
/// `planes` or its exact reverse.
pub(crate) fn coincides<N: Number>(
    planes: &[ExactPlane<N>],
    i: usize,
    plane: &ExactPlane<N>,
) -> bool {
    let flipped = plane.flipped();
    planes
        .iter()
        .enumerate()
        .any(|(j, q)| j != i && (q == plane || *q == flipped))
}

/// The plane of normal `normal` through the f64 point `p`, exactly.
pub(crate) fn through<N: Number>(normal: [f64; 3], p: [f64; 3]) -> Option<ExactPlane<N>> {
    let n = normal.map(N::from_f64);
    let q = p.map(N::from_f64);
    let [Some(a), Some(b), Some(c)] = n else {
        return None;
    };
    let [Some(x), Some(y), Some(z)] = q else {
        return None;
    };
    let d = a.mul(&x).add(&b.mul(&y)).add(&c.mul(&z)).neg();
    ExactPlane::from_coefficients([a, b, c, d])
}
