//! Importance: the least area of an important region, per face, from the
//! area of the building the face belongs to (thesis §3.2.3).

use crate::mesh::{FaceId, Topology, TriangleMesh};

/// How far a component's box is enlarged (a share of its diagonal) when
/// components are grouped into buildings ([`importance_areas`]).
const BUILDING_MARGIN: f64 = 0.05;

/// The least area of an important region for each face: `importance`
/// times the surface area of the face's building, where a building is a
/// group of mesh components (faces joined through edges) whose bounding
/// boxes, each enlarged by 5 % of its diagonal, overlap in plan (the parts
/// of a CAD model, a roof apart from its walls, are one building; houses
/// apart are not). A building under `importance` of the largest one's area
/// is clutter and counts against the largest instead.
pub fn importance_areas(mesh: &TriangleMesh, topology: &Topology, importance: f64) -> Vec<f64> {
    let faces = mesh.face_count();
    let mut sets = petgraph::unionfind::UnionFind::<usize>::new(faces);
    for e in 0..topology.edge_count() as u32 {
        let around = topology.edge_faces(crate::mesh::EdgeId(e));
        for pair in around.windows(2) {
            sets.union(pair[0].index(), pair[1].index());
        }
    }
    let mut component = vec![usize::MAX; faces];
    let mut boxes: Vec<[[f64; 3]; 2]> = Vec::new();
    let mut areas: Vec<f64> = Vec::new();
    for f in 0..faces {
        let root = sets.find(f);
        if component[root] == usize::MAX {
            component[root] = boxes.len();
            boxes.push([[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]]);
            areas.push(0.0);
        }
        let c = component[root];
        component[f] = c;
        areas[c] += mesh.face_area(FaceId(f as u32));
        for p in mesh.corners(FaceId(f as u32)) {
            for a in 0..3 {
                boxes[c][0][a] = boxes[c][0][a].min(p[a]);
                boxes[c][1][a] = boxes[c][1][a].max(p[a]);
            }
        }
    }
    let whole = [[f64::NEG_INFINITY; 3], [f64::INFINITY; 3]];
    let mut building = vec![0; boxes.len()];
    let mut area = Vec::new();
    for (b, (members, _)) in crate::geometry::boxes::group(&boxes, whole, BUILDING_MARGIN)
        .into_iter()
        .enumerate()
    {
        members.iter().for_each(|&c| building[c] = b);
        area.push(members.iter().map(|&c| areas[c]).sum::<f64>());
    }
    let largest = area.iter().copied().fold(0.0, f64::max);
    (0..faces)
        .map(|f| {
            let own = area[building[component[f]]];
            importance
                * if own < importance * largest {
                    largest
                } else {
                    own
                }
        })
        .collect()
}
