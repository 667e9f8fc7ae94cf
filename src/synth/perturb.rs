//! Perturbations of a dense mesh: open bottom, holes, bumps, noise.
//!
//! Each draws from its own random stream ([`Purpose`]), and visits
//! vertices and triangles in index order, so results depend on the seed only.

use super::rng::{Purpose, Stream};
use crate::geometry::vector::{add, cross, norm, scale, sub};
use crate::io::densify::Dense;
use crate::io::model::{PolygonalModel, Semantic};
use crate::mesh::{FaceId, Point3, Topology, VertexId};

/// Drops the triangles of ground faces.
pub(crate) fn open_bottom(dense: &mut Dense, model: &PolygonalModel) {
    let keep: Vec<bool> = dense
        .triangle_face
        .iter()
        .map(|&f| {
            let plane = model.faces[f as usize].plane;
            model.planes[plane.index()].semantic != Semantic::Ground
        })
        .collect();
    retain_triangles(dense, &keep);
}

fn triangle_area(dense: &Dense, t: usize) -> f64 {
    let [a, b, c] = dense.mesh.corners(FaceId(t as u32));
    norm(cross(sub(b, a), sub(c, a))) / 2.0
}

/// Picks a triangle with probability proportional to its area.
fn pick_by_area(cumulative: &[f64], rng: &mut Stream) -> usize {
    let total = cumulative.last().copied().unwrap_or(0.0);
    let x = rng.unit() * total;
    cumulative
        .partition_point(|&c| c <= x)
        .min(cumulative.len() - 1)
}

fn cumulative_areas(dense: &Dense) -> Vec<f64> {
    let mut sum = 0.0;
    (0..dense.mesh.triangles.len())
        .map(|t| {
            sum += triangle_area(dense, t);
            sum
        })
        .collect()
}

/// Removes connected patches of about `patch_area` each until `share` of
/// the area is gone.
pub(crate) fn holes(dense: &mut Dense, share: f64, patch_area: f64, seed: u64) {
    if share <= 0.0 || dense.mesh.triangles.is_empty() {
        return;
    }
    let mut rng = Stream::new(seed, Purpose::Holes);
    let topology = Topology::new(&dense.mesh);
    let cumulative = cumulative_areas(dense);
    let target = share * cumulative.last().copied().unwrap_or(0.0);
    let mut removed = vec![false; dense.mesh.triangles.len()];
    let mut gone = 0.0;
    while gone < target {
        let start = pick_by_area(&cumulative, &mut rng);
        if removed[start] {
            continue;
        }
        let mut patch = 0.0;
        let mut queue = std::collections::VecDeque::from([start]);
        removed[start] = true;
        while let Some(t) = queue.pop_front() {
            let a = triangle_area(dense, t);
            patch += a;
            gone += a;
            if patch >= patch_area || gone >= target {
                break;
            }
            for n in topology.face_neighbours(FaceId(t as u32)) {
                if !removed[n.index()] {
                    removed[n.index()] = true;
                    queue.push_back(n.index());
                }
            }
        }
        // Triangles queued but not reached stay in the mesh.
        for t in queue {
            removed[t] = false;
        }
    }
    let keep: Vec<bool> = removed.iter().map(|r| !r).collect();
    retain_triangles(dense, &keep);
}

/// Adds `count` smooth bumps of the given height (random sign) and radius,
/// each moving the interior vertices of one face along its normal.
pub(crate) fn bumps(
    dense: &mut Dense,
    model: &PolygonalModel,
    count: usize,
    height: f64,
    radius: f64,
    seed: u64,
) {
    if count == 0 || dense.mesh.triangles.is_empty() {
        return;
    }
    let mut rng = Stream::new(seed, Purpose::Bumps);
    let cumulative = cumulative_areas(dense);
    for _ in 0..count {
        let t = pick_by_area(&cumulative, &mut rng);
        let [a, b, c] = dense.mesh.corners(FaceId(t as u32));
        let centre = scale(add(add(a, b), c), 1.0 / 3.0);
        let face = dense.triangle_face[t];
        let normal = model.planes[model.faces[face as usize].plane.index()].normal;
        let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        for (p, home) in dense.mesh.positions.iter_mut().zip(&dense.vertex_face) {
            let r = norm(sub(*p, centre)) / radius;
            if *home == Some(face) && r < 1.0 {
                *p = add(*p, scale(normal, sign * height * (1.0 - r * r).powi(2)));
            }
        }
    }
}

/// Moves every vertex by an isotropic Gaussian of standard deviation `sigma`
/// per axis (so σ along the normal and along each tangent direction).
pub(crate) fn noise(dense: &mut Dense, sigma: f64, seed: u64) {
    if sigma <= 0.0 {
        return;
    }
    let mut rng = Stream::new(seed, Purpose::Noise);
    for p in &mut dense.mesh.positions {
        let [x, y] = rng.normal_pair();
        let [z, _] = rng.normal_pair();
        *p = add(*p, scale([x, y, z], sigma));
    }
}

fn retain_triangles(dense: &mut Dense, keep: &[bool]) {
    let mut k = keep.iter();
    dense.mesh.triangles.retain(|_| *k.next().unwrap_or(&true));
    let mut k = keep.iter();
    dense.triangle_face.retain(|_| *k.next().unwrap_or(&true));
}

/// Removes vertices no triangle uses, keeping the order of the others.
pub(crate) fn compact(dense: &mut Dense) {
    let mut used = vec![false; dense.mesh.positions.len()];
    for t in &dense.mesh.triangles {
        t.iter().for_each(|v| used[v.index()] = true);
    }
    let mut map = vec![u32::MAX; used.len()];
    let mut next = 0u32;
    for (m, &u) in map.iter_mut().zip(&used) {
        if u {
            *m = next;
            next += 1;
        }
    }
    let keep = |i: usize| used[i];
    dense.mesh.positions = take(&dense.mesh.positions, keep);
    dense.vertex_face = take(&dense.vertex_face, keep);
    for t in &mut dense.mesh.triangles {
        *t = t.map(|v| VertexId(map[v.index()]));
    }
}

fn take<T: Copy>(items: &[T], keep: impl Fn(usize) -> bool) -> Vec<T> {
    items
        .iter()
        .enumerate()
        .filter(|(i, _)| keep(*i))
        .map(|(_, x)| *x)
        .collect()
}

/// Rotation by `degrees` about the z axis through `centre`, scaling by `s`
/// about it, then translation by `t`: `R·s·(p − c) + c + t`.
pub(crate) fn similarity(
    centre: Point3,
    degrees: f64,
    s: f64,
    t: Point3,
) -> impl Fn(Point3) -> Point3 {
    let a = degrees.to_radians();
    let (sin, cos) = if degrees == 0.0 {
        (0.0, 1.0)
    } else {
        (libm::sin(a), libm::cos(a))
    };
    let rigid = degrees == 0.0 && s == 1.0;
    move |p: Point3| {
        if rigid {
            return add(p, t); // exact for a pure translation
        }
        let d = scale(sub(p, centre), s);
        let r = [cos * d[0] - sin * d[1], sin * d[0] + cos * d[1], d[2]];
        add(add(r, centre), t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_turn_about_the_centre() {
        let f = similarity([1.0, 1.0, 0.0], 90.0, 2.0, [10.0, 0.0, 0.0]);
        let q = f([2.0, 1.0, 3.0]);
        assert!(
            (q[0] - 11.0).abs() < 1e-15 && (q[1] - 3.0).abs() < 1e-15 && q[2] == 6.0,
            "{q:?}"
        );
        assert_eq!(
            similarity([5.0; 3], 0.0, 1.0, [0.0; 3])([1.0, 2.0, 3.0]),
            [1.0, 2.0, 3.0]
        );
    }
}
