//! Principal component analysis of point sets: the plane fits of
//! planarity and segmentation (thesis §3.2.1).
//!
//! Points are accumulated as moments (count, sum, sum of outer products)
//! relative to a caller-chosen origin near the points, so that large map
//! coordinates do not cancel in the covariance.

use nalgebra::{Matrix3, SymmetricEigen};

use crate::mesh::Point3;

/// Running moments of a point set, relative to an origin the caller keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Moments {
    count: f64,
    sum: [f64; 3],
    /// xx, xy, xz, yy, yz, zz.
    outer: [f64; 6],
}

/// The principal axes of a point set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Axes {
    /// Eigenvalues of the covariance, ascending: λ0 ≤ λ1 ≤ λ2.
    pub values: [f64; 3],
    /// Unit eigenvector of λ0: the normal of the best-fitting plane.
    pub normal: Point3,
    /// Mean of the points.
    pub centroid: Point3,
}

impl Moments {
    /// Adds point `p` (relative to the origin).
    pub fn add(&mut self, p: Point3) {
        self.add_weighted(p, 1.0);
    }

    /// The moments of both point sets together.
    pub fn merged(&self, other: &Moments) -> Moments {
        let mut m = *self;
        m.count += other.count;
        (0..3).for_each(|i| m.sum[i] += other.sum[i]);
        (0..6).for_each(|i| m.outer[i] += other.outer[i]);
        m
    }

    /// Mean squared distance of the points from the plane `normal · x + offset = 0`
    /// (0 for no points).
    pub fn mean_square_distance(&self, normal: Point3, offset: f64) -> f64 {
        if self.count == 0.0 {
            return 0.0;
        }
        let [a, b, c] = normal;
        let o = &self.outer;
        let quadratic = a * a * o[0]
            + b * b * o[3]
            + c * c * o[5]
            + 2.0 * (a * b * o[1] + a * c * o[2] + b * c * o[4]);
        let linear = a * self.sum[0] + b * self.sum[1] + c * self.sum[2];
        ((quadratic + 2.0 * offset * linear) / self.count + offset * offset).max(0.0)
    }

    /// Mean of the points; `None` for no points.
    pub fn centroid(&self) -> Option<Point3> {
        (self.count > 0.0).then(|| self.sum.map(|s| s / self.count))
    }

    /// Adds point `p` with weight `w` ≥ 0 (a weighted fit; [`Moments::count`]
    /// is then the total weight, and [`Moments::axes`] needs it at least 3).
    pub fn add_weighted(&mut self, p: Point3, w: f64) {
        self.count += w;
        for (s, c) in self.sum.iter_mut().zip(p) {
            *s += w * c;
        }
        let [x, y, z] = p;
        for (o, v) in self
            .outer
            .iter_mut()
            .zip([x * x, x * y, x * z, y * y, y * z, z * z])
        {
            *o += w * v;
        }
    }

    /// Number of points added.
    pub fn count(&self) -> usize {
        self.count as usize
    }

    /// Principal axes; `None` for fewer than three points.
    pub fn axes(&self) -> Option<Axes> {
        if self.count < 3.0 {
            return None;
        }
        let n = self.count;
        let c = self.sum.map(|s| s / n);
        let o = self.outer.map(|v| v / n);
        let cov = Matrix3::new(
            o[0] - c[0] * c[0],
            o[1] - c[0] * c[1],
            o[2] - c[0] * c[2],
            o[1] - c[0] * c[1],
            o[3] - c[1] * c[1],
            o[4] - c[1] * c[2],
            o[2] - c[0] * c[2],
            o[4] - c[1] * c[2],
            o[5] - c[2] * c[2],
        );
        let eigen = SymmetricEigen::new(cov);
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        let v = eigen.eigenvectors.column(order[0]);
        Some(Axes {
            values: order.map(|i| eigen.eigenvalues[i].max(0.0)),
            normal: [v[0], v[1], v[2]],
            centroid: c,
        })
    }
}

impl Axes {
    /// Planarity `1 − λ0 / λ1` (thesis eq. 3.1): 1 on a plane, lower on
    /// corners and edges; 0 when the points are collinear or coincide.
    pub fn planarity(&self) -> f64 {
        let [l0, l1, _] = self.values;
        if l1 > 0.0 { 1.0 - l0 / l1 } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(points: &[Point3]) -> Axes {
        let mut m = Moments::default();
        points.iter().for_each(|p| m.add(*p));
        m.axes().unwrap()
    }

    #[test]
    fn points_on_a_plane_give_its_normal_and_planarity_one() {
        let pts: Vec<Point3> = (0..25)
            .map(|i| {
                let (x, y) = ((i % 5) as f64, (i / 5) as f64);
                [1000.0 + x, 2000.0 + y, 3.0 + 0.5 * x]
            })
            .collect();
        let origin = pts[0];
        let local: Vec<Point3> = pts
            .iter()
            .map(|p| [0, 1, 2].map(|i| p[i] - origin[i]))
            .collect();
        let a = fit(&local);
        let expected = [-0.5, 0.0, 1.0].map(|c: f64| c / 1.25f64.sqrt());
        let dot: f64 = (0..3).map(|i| a.normal[i] * expected[i]).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-12, "{a:?}");
        assert!((a.planarity() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_corner_is_less_planar_and_degenerate_sets_are_zero() {
        let mut pts = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                pts.push([i as f64, j as f64, 0.0]);
                pts.push([i as f64, 0.0, j as f64]);
            }
        }
        assert!(fit(&pts).planarity() < 0.9);
        assert_eq!(
            fit(&[[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]).planarity(),
            0.0
        );
        let mut two = Moments::default();
        two.add([0.0; 3]);
        two.add([1.0; 3]);
        assert!(two.axes().is_none());
    }
}
