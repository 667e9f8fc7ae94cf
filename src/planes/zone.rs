//! Zones: where on its plane a supporting plane may cut the partition.
//!
//! A zone is a modelling decision (which cells a plane splits), not
//! geometry: it is computed and tested in f64, and any answer leaves a
//! valid partition. Only the splitting itself is exact.

use crate::geometry::vector::{cross, dot};
use serde::Serialize;

/// Where a plane cuts the partition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Zone {
    /// Every cell the plane crosses.
    Everywhere,
    /// Every cell the plane crosses, and the model lies on its negative
    /// side (the ground plane, whose normal points down): the cells beyond
    /// it are cut by no later plane, so no candidate lies beyond it but
    /// its own facets.
    Bound,
    /// The cells whose cross-section with the plane meets one of these
    /// convex polygons.
    Polygons(Vec<ZonePolygon>),
}

/// A convex polygon on (or near) a plane, in an orthonormal 2D basis of it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ZonePolygon {
    /// The basis: a point of the plane and two orthonormal directions in it.
    pub basis: Basis,
    /// The corners, counter-clockwise in the basis.
    pub corners: Vec<[f64; 2]>,
    /// The 3D bounding box of the corners, `[min, max]`.
    pub bounds: [[f64; 3]; 2],
}

/// An orthonormal 2D basis of a plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Basis {
    /// A point of the plane.
    pub origin: [f64; 3],
    /// First direction (unit).
    pub u: [f64; 3],
    /// Second direction (unit, orthogonal to `u`).
    pub v: [f64; 3],
}

impl Basis {
    /// A basis of the plane `normal · x + offset = 0` (unit `normal`), with
    /// its origin the projection of `near` onto the plane.
    pub fn of(normal: [f64; 3], offset: f64, near: [f64; 3]) -> Basis {
        let h = dot(normal, near) + offset;
        let origin = [0, 1, 2].map(|i| near[i] - h * normal[i]);
        let axis = (0..3)
            .min_by(|&a, &b| normal[a].abs().total_cmp(&normal[b].abs()))
            .expect("three axes");
        let mut e = [0.0; 3];
        e[axis] = 1.0;
        let u = unit(cross(normal, e));
        let v = cross(normal, u);
        Basis { origin, u, v }
    }

    /// The 2D coordinates of a point (projected orthogonally onto the plane).
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let d = [0, 1, 2].map(|i| p[i] - self.origin[i]);
        [dot(d, self.u), dot(d, self.v)]
    }

    /// The 3D point of 2D coordinates.
    pub fn lift(&self, q: [f64; 2]) -> [f64; 3] {
        [0, 1, 2].map(|i| self.origin[i] + q[0] * self.u[i] + q[1] * self.v[i])
    }
}

impl ZonePolygon {
    /// The convex hull of `points` (3D, projected onto the basis' plane),
    /// dilated by `margin` (the Minkowski sum with a regular octagon of
    /// circumradius `margin`); None for fewer than one point.
    pub fn dilated_hull(basis: Basis, points: &[[f64; 3]], margin: f64) -> Option<ZonePolygon> {
        let projected: Vec<[f64; 2]> = points.iter().map(|&p| basis.project(p)).collect();
        let hull = convex_hull(projected);
        if hull.is_empty() {
            return None;
        }
        let octagon = (0..8).map(|k| {
            let a = std::f64::consts::FRAC_PI_4 * k as f64;
            [margin * a.cos(), margin * a.sin()]
        });
        let octagon: Vec<[f64; 2]> = octagon.collect();
        let spread: Vec<[f64; 2]> = hull
            .iter()
            .flat_map(|p| octagon.iter().map(move |o| [p[0] + o[0], p[1] + o[1]]))
            .collect();
        let corners = convex_hull(spread);
        let mut bounds = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
        for &c in &corners {
            let p = basis.lift(c);
            for i in 0..3 {
                bounds[0][i] = bounds[0][i].min(p[i]);
                bounds[1][i] = bounds[1][i].max(p[i]);
            }
        }
        Some(ZonePolygon {
            basis,
            corners,
            bounds,
        })
    }

    /// Its area.
    pub fn area(&self) -> f64 {
        twice_area(&self.corners) / 2.0
    }

    /// Whether the convex hull of `points` (3D, projected onto the basis'
    /// plane) overlaps the polygon with a positive area, by separating axes.
    pub fn meets(&self, points: &[[f64; 3]]) -> bool {
        let other = convex_hull(points.iter().map(|&p| self.basis.project(p)).collect());
        if other.len() < 3 {
            return false;
        }
        !separated(&self.corners, &other) && !separated(&other, &self.corners)
    }
}

/// Whether an edge of `a` (counter-clockwise) has all of `b` on or beyond its outer side.
fn separated(a: &[[f64; 2]], b: &[[f64; 2]]) -> bool {
    (0..a.len()).any(|k| {
        let (p, q) = (a[k], a[(k + 1) % a.len()]);
        b.iter().all(|r| cross2(p, q, *r) <= 0.0)
    })
}

/// The convex hull, counter-clockwise, without collinear points (Andrew's
/// monotone chain); a single point or segment for degenerate input.
pub(super) fn convex_hull(mut points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    points.retain(|p| p[0].is_finite() && p[1].is_finite());
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in ordered {
            while hull.len() >= start + 2
                && cross2(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

fn cross2(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> f64 {
    (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
}

fn twice_area(ring: &[[f64; 2]]) -> f64 {
    (0..ring.len())
        .map(|k| {
            let (p, q) = (ring[k], ring[(k + 1) % ring.len()]);
            p[0] * q[1] - p[1] * q[0]
        })
        .sum()
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    a.map(|c| c / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_drops_inner_and_collinear_points() {
        let hull = convex_hull(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 2.0],
            [1.0, 1.0],
            [0.0, 2.0],
        ]);
        assert_eq!(hull, vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
        assert!(twice_area(&hull) > 0.0);
    }

    #[test]
    fn dilated_square_meets_what_is_within_its_margin() {
        let basis = Basis::of([0.0, 0.0, 1.0], -1.0, [0.0, 0.0, 0.0]);
        assert_eq!(basis.origin, [0.0, 0.0, 1.0]);
        let square = [
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        let zone = ZonePolygon::dilated_hull(basis, &square, 0.5).unwrap();
        assert_eq!(
            zone.corners.len(),
            12,
            "the octagon's eight sides and the square's four"
        );
        assert!(zone.area() > 2.0 && zone.area() < 4.0);
        let patch = |x: f64| [[x, 0.0, 0.0], [x + 1.0, 0.0, 0.0], [x + 1.0, 1.0, 0.0]];
        assert!(zone.meets(&patch(1.4)), "within the margin");
        assert!(!zone.meets(&patch(1.6)), "beyond the margin");
        assert!(!zone.meets(&[[0.5, 0.5, 0.0], [0.6, 0.5, 0.0]]), "no area");
    }
}
