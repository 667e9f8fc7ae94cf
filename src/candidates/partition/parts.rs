//! Parts: groups of zones that lie apart from each other, each partitioned
//! in its own box, so buildings far apart never cut each other's cells.

use crate::geometry::boxes::group;
use crate::planes::zone::Zone;

/// One part: its box, its planes in insertion order, and its zone polygons.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Part {
    /// The box, `[min, max]`: the part's zones enlarged like the mesh's
    /// box, over the mesh's whole height, within the mesh's enlarged box.
    pub bounds: [[f64; 3]; 2],
    /// Region planes, in the order they cut: the planes whose zone is
    /// everywhere first, then by decreasing zone area in the part.
    pub planes: Vec<usize>,
    /// `(plane, polygon)` pairs of the zone polygons in the part.
    polygons: Vec<(usize, usize)>,
}

impl Part {
    /// The indices of plane `p`'s zone polygons in this part.
    pub fn polygons_of(&self, p: usize) -> impl Iterator<Item = usize> + '_ {
        self.polygons
            .iter()
            .filter(move |(q, _)| *q == p)
            .map(|(_, k)| *k)
    }
}

/// The parts of `regions` planes with these zones: zone polygons whose
/// enlarged boxes overlap (in plan, x and y) are in one part, merged until
/// no two parts' boxes overlap. Planes whose zone is everywhere (or a
/// bound) are in every part, first; with no zone polygon at all, one part spans the whole box.
pub(super) fn parts<'z>(
    regions: usize,
    zone: &impl Fn(usize) -> &'z Zone,
    whole: [[f64; 3]; 2],
    margin: f64,
) -> Vec<Part> {
    let everywhere: Vec<usize> = (0..regions)
        .filter(|&p| matches!(zone(p), Zone::Everywhere | Zone::Bound))
        .collect();
    let units: Vec<(usize, usize, [[f64; 3]; 2], f64)> = (0..regions)
        .flat_map(|p| match zone(p) {
            Zone::Everywhere | Zone::Bound => Vec::new(),
            Zone::Polygons(all) => all
                .iter()
                .enumerate()
                .map(|(k, z)| (p, k, z.bounds, z.area()))
                .collect(),
        })
        .collect();
    if units.is_empty() {
        return vec![Part {
            bounds: whole,
            planes: everywhere,
            polygons: Vec::new(),
        }];
    }
    let groups = group(
        &units.iter().map(|u| u.2).collect::<Vec<_>>(),
        whole,
        margin,
    );
    groups
        .into_iter()
        .map(|(members, bounds)| {
            let mut area: Vec<(usize, f64)> = Vec::new();
            for &i in &members {
                let (p, _, _, a) = units[i];
                match area.iter_mut().find(|(q, _)| *q == p) {
                    Some(entry) => entry.1 += a,
                    None => area.push((p, a)),
                }
            }
            area.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            let mut planes = everywhere.clone();
            planes.extend(area.iter().map(|(p, _)| *p));
            Part {
                bounds,
                planes,
                polygons: members.iter().map(|&i| (units[i].0, units[i].1)).collect(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planes::zone::{Basis, ZonePolygon};

    fn square(x: f64, side: f64) -> ZonePolygon {
        let basis = Basis::of([0.0, 0.0, 1.0], -1.0, [0.0; 3]);
        let corners = [
            [x, 0.0, 1.0],
            [x + side, 0.0, 1.0],
            [x + side, side, 1.0],
            [x, side, 1.0],
        ];
        ZonePolygon::dilated_hull(basis, &corners, 0.1).unwrap()
    }

    #[test]
    fn zones_apart_make_parts_and_near_ones_one() {
        let zones = [
            Zone::Everywhere,
            Zone::Polygons(vec![square(0.0, 1.0), square(50.0, 1.0)]),
            Zone::Polygons(vec![square(1.2, 0.5)]),
        ];
        let whole = [[-10.0, -10.0, -10.0], [100.0, 10.0, 10.0]];
        let parts = parts(3, &|p| &zones[p], whole, 0.05);
        assert_eq!(parts.len(), 2);
        assert_eq!(parts[0].planes, vec![0, 1, 2], "ground first, then by area");
        assert_eq!(parts[0].polygons_of(1).collect::<Vec<_>>(), vec![0]);
        assert_eq!(parts[1].planes, vec![0, 1]);
        assert_eq!(parts[1].polygons_of(1).collect::<Vec<_>>(), vec![1]);
        assert!(parts[0].bounds[1][0] < parts[1].bounds[0][0], "boxes apart");
        assert_eq!(parts[1].bounds[0][2], -10.0, "the whole height");
    }
}
