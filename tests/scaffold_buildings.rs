//! The scaffold of true building models (from the generator, without
//! noise): exact planes through the model's corners reproduce the model.

use crate::common;

use std::collections::HashSet;

use common::{Planes, scaffold_input, triangles_by_plane};

use structura::candidates::coverage::coverage;
use structura::exact::ExactPoint;
use structura::synth::{Dimensions, Kind, PolygonalModel, SynthParams, generate};

fn model_edges(model: &PolygonalModel) -> usize {
    let mut edges = HashSet::new();
    for f in &model.faces {
        for ring in f.rings() {
            for k in 0..ring.len() {
                let (a, b) = (ring[k].0, ring[(k + 1) % ring.len()].0);
                edges.insert([a.min(b), a.max(b)]);
            }
        }
    }
    edges.len()
}

/// Builds the scaffold of a kind's exact true planes, and checks that it
/// holds every model corner and tiles every model face with candidates.
/// Returns (scaffold vertices, edges, candidates) and the model's (vertices, edges, faces).
fn check_kind(kind: Kind) -> ((usize, usize, usize), (usize, usize, usize)) {
    let d = Dimensions {
        length: 12.0,
        width: 8.0,
        eave: 3.0,
        ridge: 6.0,
    };
    let params = SynthParams {
        kind,
        dimensions: Some(d),
        edge_length: 1.0,
        ..SynthParams::default()
    };
    let house = generate(&params).unwrap();
    let model = &house.model;
    let input = scaffold_input::<structura::exact::Rational>(model, Planes::ThroughCorners);
    let (scaffold, candidates) = common::vertices_mode(&input);
    assert!(
        candidates.arrangements.iter().all(|a| a.euler_holds()),
        "{kind}"
    );
    // Every corner of the model is a scaffold vertex, exactly.
    let found: HashSet<_> = scaffold.vertices.iter().map(|v| v.point.clone()).collect();
    for p in &model.vertices {
        assert!(
            found.contains(&ExactPoint::from_f64(*p).unwrap()),
            "{kind}: corner {p:?} missing"
        );
    }
    // Covered by the dense mesh of the model, every candidate is covered
    // fully or not at all, and the covered ones tile the model's faces.
    let triangles = triangles_by_plane(&house);
    let cover = coverage(&scaffold, &candidates, &triangles).unwrap();
    let mut covered = vec![0.0; model.planes.len()];
    for (face, c) in candidates.faces.iter().zip(&cover) {
        let ratio = c.covered_area / face.area;
        assert!(
            ratio < 1e-9 || (ratio - 1.0).abs() < 1e-9,
            "{kind}: a candidate is {ratio} covered"
        );
        covered[face.plane.index()] += c.covered_area;
    }
    for (p, plane) in model.planes.iter().enumerate() {
        assert!(
            (covered[p] - plane.area).abs() < 1e-9 * plane.area,
            "{kind}: plane {p} covered {} of {}",
            covered[p],
            plane.area
        );
    }
    let ours = (
        scaffold.vertices.len(),
        scaffold.edges.len(),
        candidates.faces.len(),
    );
    (
        ours,
        (model.vertices.len(), model_edges(model), model.faces.len()),
    )
}

#[test]
fn box_gable_and_shed_give_back_exactly_their_models() {
    for kind in [Kind::Box, Kind::Gable, Kind::Shed] {
        let (ours, model) = check_kind(kind);
        assert_eq!(ours, model, "{kind}");
    }
}

#[test]
fn hip_and_l_hip_houses_merge_four_plane_corners_and_tile_their_faces() {
    // Hip and valley corners are where four planes meet: one vertex each.
    // Their structure graphs join planes that share only a corner, so the
    // scaffold has more candidates than the model has faces; the model's
    // faces are exactly unions of candidates (checked in check_kind). The
    // counts are regression values of this exact construction, whose
    // correctness the corner and tiling checks establish.
    assert_eq!(check_kind(Kind::Hip).0, (12, 23, 15));
    assert_eq!(check_kind(Kind::LHip).0, (22, 42, 26));
    assert_eq!(check_kind(Kind::THip).0, (23, 43, 26));
    assert_eq!(check_kind(Kind::LGable).0, (19, 30, 14));
}
