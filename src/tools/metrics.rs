//! Distances between two meshes, following MeshLab's sampled Hausdorff
//! convention: each mesh is sampled (all its vertices, plus area-weighted
//! random points on its faces up to the sample count, from a fixed seed),
//! and each sample's distance to the closest point of the other mesh is
//! measured exactly in f64 (point–triangle distance) through an R-tree of
//! the other mesh's triangles.
//!
//! Reported per direction: maximum (the one-sided Hausdorff distance), mean
//! and root mean square; and symmetric: the larger maximum, and mean and RMS
//! over both directions' samples together. The sample count per direction
//! is at least the larger mesh's vertex count (MeshLab's default) and at
//! least one sample per (diagonal / 100)² of the larger surface area
//! ([`default_samples`]), so that two coarse models (LoD2 models have a
//! few dozen vertices) are still sampled densely.

use rayon::prelude::*;
use rstar::{AABB, PointDistance, RTree, RTreeObject};
use serde::Serialize;

use crate::geometry::vector::{dot, sub};
use crate::mesh::{Point3, TriangleMesh};
use crate::synth::rng::{Purpose, Stream};

/// Distances in one direction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OneSided {
    /// Largest sample distance (one-sided Hausdorff).
    pub max: f64,
    /// Mean sample distance.
    pub mean: f64,
    /// Root mean square of the sample distances.
    pub rms: f64,
    /// Samples taken.
    pub samples: usize,
    /// The sample farthest from the other mesh (the first of the farthest;
    /// the origin when there are no samples).
    pub farthest: Point3,
}

/// Distances between meshes `a` and `b`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Distances {
    /// From samples of `a` to `b`.
    pub a_to_b: OneSided,
    /// From samples of `b` to `a`.
    pub b_to_a: OneSided,
    /// Symmetric Hausdorff distance: the larger maximum.
    pub hausdorff: f64,
    /// Mean over both directions' samples.
    pub mean: f64,
    /// RMS over both directions' samples.
    pub rms: f64,
    /// Diagonal of the two meshes' common bounding box, to express distances relatively.
    pub diagonal: f64,
}

/// The most samples per direction a caller may ask for: 20,000,000
/// (ten times the most [`default_samples`] gives; about 0.5 GB of points
/// and minutes of queries). `structura compare --samples` refuses more
/// (exit 2); it used to abort trying to allocate 24 GB for 1e9 (issue 34).
pub const MAX_SAMPLES: usize = 20_000_000;

/// The sampled distances between two meshes (see the module documentation).
/// `samples` sets the per-direction sample count (at most [`MAX_SAMPLES`],
/// and at least the larger vertex count, as every vertex is a sample;
/// default [`default_samples`]); the seed fixes the face samples.
pub fn distances(
    a: &TriangleMesh,
    b: &TriangleMesh,
    samples: Option<usize>,
    seed: u64,
) -> Distances {
    let count = match samples {
        Some(n) => n
            .min(MAX_SAMPLES)
            .max(a.positions.len())
            .max(b.positions.len()),
        None => default_samples(a, b),
    };
    let a_to_b = one_sided(&sample(a, count, seed), b);
    let b_to_a = one_sided(&sample(b, count, seed.wrapping_add(1)), a);
    let n = (a_to_b.samples + b_to_a.samples) as f64;
    let mean = (a_to_b.mean * a_to_b.samples as f64 + b_to_a.mean * b_to_a.samples as f64) / n;
    let squares =
        a_to_b.rms.powi(2) * a_to_b.samples as f64 + b_to_a.rms.powi(2) * b_to_a.samples as f64;
    Distances {
        a_to_b,
        b_to_a,
        hausdorff: a_to_b.max.max(b_to_a.max),
        mean,
        rms: (squares / n).sqrt(),
        diagonal: diagonal(a, b),
    }
}

/// The default sample count per direction: the larger vertex count, or
/// one sample per (diagonal / 100)² of the larger surface area (at most
/// 2,000,000), whichever is more.
pub fn default_samples(a: &TriangleMesh, b: &TriangleMesh) -> usize {
    let surface = |m: &TriangleMesh| {
        (0..m.triangles.len())
            .map(|f| area(&m.corners(crate::mesh::FaceId(f as u32))))
            .sum::<f64>()
    };
    let cell = (diagonal(a, b) / 100.0).powi(2);
    let by_area = if cell > 0.0 {
        (surface(a).max(surface(b)) / cell).ceil().min(2e6) as usize
    } else {
        0
    };
    by_area.max(a.positions.len()).max(b.positions.len())
}

fn diagonal(a: &TriangleMesh, b: &TriangleMesh) -> f64 {
    let points = a.positions.iter().chain(&b.positions);
    let lo = points
        .clone()
        .fold([f64::INFINITY; 3], |m, p| [0, 1, 2].map(|i| m[i].min(p[i])));
    let hi = points.fold([f64::NEG_INFINITY; 3], |m, p| {
        [0, 1, 2].map(|i| m[i].max(p[i]))
    });
    (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt()
}

/// All vertices of the mesh, then area-weighted random face points up to `count`.
fn sample(mesh: &TriangleMesh, count: usize, seed: u64) -> Vec<Point3> {
    let mut points = mesh.positions.clone();
    let areas: Vec<f64> = (0..mesh.triangles.len())
        .map(|f| area(&mesh.corners(crate::mesh::FaceId(f as u32))))
        .collect();
    let mut cumulative = Vec::with_capacity(areas.len());
    let mut total = 0.0;
    for a in &areas {
        total += a;
        cumulative.push(total);
    }
    if total <= 0.0 {
        return points;
    }
    let mut rng = Stream::new(seed, Purpose::Sampling);
    while points.len() < count {
        let target = rng.uniform(0.0, total);
        let f = cumulative
            .partition_point(|&c| c <= target)
            .min(areas.len() - 1);
        let [p, q, r] = mesh.corners(crate::mesh::FaceId(f as u32));
        let (s, t) = (rng.unit().sqrt(), rng.unit());
        let (u, v, w) = (1.0 - s, s * (1.0 - t), s * t);
        points.push([0, 1, 2].map(|i| u * p[i] + v * q[i] + w * r[i]));
    }
    points
}

fn one_sided(samples: &[Point3], target: &TriangleMesh) -> OneSided {
    let triangles: Vec<Triangle> = (0..target.triangles.len())
        .map(|f| Triangle(target.corners(crate::mesh::FaceId(f as u32))))
        .collect();
    let tree = RTree::bulk_load(triangles);
    let distances: Vec<f64> = samples
        .par_iter()
        .map(|p| {
            tree.nearest_neighbor(p)
                .map_or(f64::INFINITY, |t| t.distance_2(p).sqrt())
        })
        .collect();
    let n = distances.len().max(1) as f64;
    let (max, farthest) = distances.iter().zip(samples).fold(
        (0.0, [0.0; 3]),
        |(m, at), (&d, p)| if d > m { (d, *p) } else { (m, at) },
    );
    let mean = distances.iter().sum::<f64>() / n;
    let rms = (distances.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
    OneSided {
        max,
        mean,
        rms,
        samples: distances.len(),
        farthest,
    }
}

fn area([p, q, r]: &[Point3; 3]) -> f64 {
    let (u, v) = (sub(*q, *p), sub(*r, *p));
    let c = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    0.5 * dot(c, c).sqrt()
}

/// A triangle in the R-tree.
struct Triangle([Point3; 3]);

impl RTreeObject for Triangle {
    type Envelope = AABB<Point3>;

    fn envelope(&self) -> Self::Envelope {
        AABB::from_points(self.0.iter())
    }
}

impl PointDistance for Triangle {
    fn distance_2(&self, p: &Point3) -> f64 {
        let c = closest_point(&self.0, *p);
        let d = sub(*p, c);
        dot(d, d)
    }
}

/// The point of triangle `[a, b, c]` closest to `p`, by the Voronoi regions of its
/// corners, edges and face (Ericson, *Real-Time Collision Detection*, §5.1.5).
pub fn closest_point([a, b, c]: &[Point3; 3], p: Point3) -> Point3 {
    let (ab, ac, ap) = (sub(*b, *a), sub(*c, *a), sub(p, *a));
    let (d1, d2) = (dot(ab, ap), dot(ac, ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = sub(p, *b);
    let (d3, d4) = (dot(ab, bp), dot(ac, bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let along = |from: Point3, dir: Point3, t: f64| [0, 1, 2].map(|i| from[i] + t * dir[i]);
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return along(*a, ab, d1 / (d1 - d3));
    }
    let cp = sub(p, *c);
    let (d5, d6) = (dot(ab, cp), dot(ac, cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return along(*a, ac, d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return along(*b, sub(*c, *b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    [0, 1, 2].map(|i| a[i] + ab[i] * v + ac[i] * w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::VertexId;

    fn square(z: f64, size: f64) -> TriangleMesh {
        let positions = vec![
            [0.0, 0.0, z],
            [size, 0.0, z],
            [size, size, z],
            [0.0, size, z],
        ];
        TriangleMesh {
            positions,
            triangles: vec![[0, 1, 2].map(VertexId), [0, 2, 3].map(VertexId)],
        }
    }

    fn cube(lo: f64, hi: f64) -> TriangleMesh {
        let positions = (0..8)
            .map(|i| [0, 1, 2].map(|k| if i >> k & 1 == 1 { hi } else { lo }))
            .collect();
        let triangles = crate::mesh::CUBE_QUADS
            .iter()
            .flat_map(|[a, b, c, d]| [[*a, *b, *c], [*a, *c, *d]])
            .map(|t| t.map(|i| VertexId(i as u32)))
            .collect();
        TriangleMesh {
            positions,
            triangles,
        }
    }

    #[test]
    fn parallel_squares_are_their_gap_apart_everywhere() {
        let d = distances(&square(0.0, 1.0), &square(0.25, 1.0), Some(2000), 7);
        for side in [d.a_to_b, d.b_to_a] {
            assert!(
                (side.max - 0.25).abs() < 1e-12
                    && (side.mean - 0.25).abs() < 1e-12
                    && (side.rms - 0.25).abs() < 1e-12,
                "{side:?}"
            );
            assert_eq!(side.samples, 2000);
        }
        assert!((d.hausdorff - 0.25).abs() < 1e-12);
    }

    #[test]
    fn a_cube_and_its_double_around_the_same_centre() {
        // Inner [0, 1]³, outer [−0.5, 1.5]³: every inner point is 0.5 from the
        // outer surface; outer corners are 0.5·√3 from the inner cube.
        let d = distances(&cube(0.0, 1.0), &cube(-0.5, 1.5), Some(20_000), 3);
        assert!(
            (d.a_to_b.max - 0.5).abs() < 1e-12 && (d.a_to_b.mean - 0.5).abs() < 1e-12,
            "{:?}",
            d.a_to_b
        );
        assert!(
            (d.b_to_a.max - 0.5 * 3f64.sqrt()).abs() < 1e-12,
            "{:?}",
            d.b_to_a
        );
        // The farthest outer samples are its corners (vertices are samples).
        let corner = d.b_to_a.farthest;
        assert!(corner.iter().all(|&c| c == -0.5 || c == 1.5), "{corner:?}");
        // On the outer faces, most points lie over the inner faces (0.5 away); the mean is above 0.5.
        assert!(d.b_to_a.mean > 0.5 && d.b_to_a.mean < 0.6, "{:?}", d.b_to_a);
        assert!((d.hausdorff - 0.5 * 3f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn closest_points_fall_in_every_region() {
        let t = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]];
        assert_eq!(closest_point(&t, [-1.0, -1.0, 5.0]), [0.0, 0.0, 0.0]);
        assert_eq!(closest_point(&t, [3.0, -1.0, 0.0]), [2.0, 0.0, 0.0]);
        assert_eq!(closest_point(&t, [1.0, -3.0, 0.0]), [1.0, 0.0, 0.0]);
        assert_eq!(closest_point(&t, [2.0, 2.0, 1.0]), [1.0, 1.0, 0.0]);
        assert_eq!(closest_point(&t, [0.5, 0.5, -4.0]), [0.5, 0.5, 0.0]);
        assert_eq!(closest_point(&t, [-2.0, 1.0, 0.0]), [0.0, 1.0, 0.0]);
    }

    #[test]
    fn samples_are_deterministic() {
        let m = cube(0.0, 1.0);
        assert_eq!(sample(&m, 500, 9), sample(&m, 500, 9));
        assert_ne!(sample(&m, 500, 9), sample(&m, 500, 10));
    }

    #[test]
    fn coarse_meshes_are_sampled_by_their_area() {
        // Two cubes of 8 vertices each: the vertex count alone would give 8
        // samples; the area (6 m² over a diagonal of 2.6 m) gives about 8,900.
        let (a, b) = (cube(0.0, 1.0), cube(-0.5, 1.5));
        let n = default_samples(&a, &b);
        let expected = (24.0 / (diagonal(&a, &b) / 100.0).powi(2)).ceil() as usize;
        assert_eq!(n, expected);
        assert!(n > 1000, "{n}");
        assert_eq!(distances(&a, &b, None, 1).a_to_b.samples, n);
    }
}
