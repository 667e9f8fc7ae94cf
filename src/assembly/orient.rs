//! Consistent, outward orientation of the output polygons.

use std::collections::{HashMap, VecDeque};

use super::OutputPolygon;
use crate::candidates::scaffold::{PointId, Scaffold};
use crate::exact::Number;

/// Flips polygons so that every edge shared by two polygons is traversed
/// in opposite directions, then flips each connected component whose exact
/// volume is negative. Returns whether the orientation is consistent.
pub(super) fn orient<N: Number>(scaffold: &Scaffold<N>, polygons: &mut [OutputPolygon]) -> bool {
    let mut edges: HashMap<(PointId, PointId), Vec<(usize, bool)>> = HashMap::new();
    for (i, p) in polygons.iter().enumerate() {
        for ring in std::iter::once(&p.outer).chain(&p.holes) {
            for k in 0..ring.len() {
                let (u, v) = (ring[k], ring[(k + 1) % ring.len()]);
                edges
                    .entry((u.min(v), u.max(v)))
                    .or_default()
                    .push((i, u < v));
            }
        }
    }
    let mut neighbours: Vec<Vec<(usize, bool)>> = vec![Vec::new(); polygons.len()];
    for uses in edges.values() {
        if let [(a, fa), (b, fb)] = uses[..] {
            // Same direction means one of the two must flip.
            neighbours[a].push((b, fa == fb));
            neighbours[b].push((a, fa == fb));
        }
    }
    let mut flip: Vec<Option<bool>> = vec![None; polygons.len()];
    let mut consistent = true;
    let mut components = Vec::new();
    for start in 0..polygons.len() {
        if flip[start].is_some() {
            continue;
        }
        flip[start] = Some(false);
        let mut component = vec![start];
        let mut queue = VecDeque::from([start]);
        while let Some(a) = queue.pop_front() {
            for &(b, differ) in &neighbours[a] {
                let wanted = flip[a].unwrap() ^ differ;
                match flip[b] {
                    None => {
                        flip[b] = Some(wanted);
                        component.push(b);
                        queue.push_back(b);
                    }
                    Some(f) => consistent &= f == wanted,
                }
            }
        }
        components.push(component);
    }
    for (i, f) in flip.iter().enumerate() {
        if f == &Some(true) {
            reverse(&mut polygons[i]);
        }
    }
    for component in components {
        let volume = component.iter().fold(N::zero(), |acc, &i| {
            acc.add(&six_volume(scaffold, &polygons[i]))
        });
        if volume.sign() == crate::exact::Sign::Negative {
            for &i in &component {
                reverse(&mut polygons[i]);
            }
        }
    }
    consistent
}

fn reverse(p: &mut OutputPolygon) {
    p.outer.reverse();
    p.holes.iter_mut().for_each(|h| h.reverse());
}

/// Six times the signed volume a polygon's rings contribute (divergence theorem, exact).
fn six_volume<N: Number>(scaffold: &Scaffold<N>, p: &OutputPolygon) -> N {
    let at = |v: &PointId| &scaffold.vertices[v.index()].point.coords;
    let mut total = N::zero();
    for ring in std::iter::once(&p.outer).chain(&p.holes) {
        let o = at(&ring[0]);
        for k in 1..ring.len().saturating_sub(1) {
            let (a, b) = (at(&ring[k]), at(&ring[k + 1]));
            let cross = [
                a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
                a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
                a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
            ];
            total = total.add(
                &o[0]
                    .mul(&cross[0])
                    .add(&o[1].mul(&cross[1]))
                    .add(&o[2].mul(&cross[2])),
            );
        }
    }
    total
}
