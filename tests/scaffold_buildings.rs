//! The scaffold of true building models (from the generator, without
//! noise): exact planes through the model's corners reproduce the model.

use std::collections::{BTreeSet, HashMap, HashSet};

use structura::arrangement::arrange;
use structura::coverage::coverage;
use structura::exact::{ExactPlane, ExactPoint, Number};
use structura::scaffold::{Extent, PlaneId, ScaffoldInput, ScaffoldParams, build_scaffold};
use structura::synth::{Dimensions, Kind, PolygonalModel, SynthParams, generate};

/// Exact planes through each model plane's corners, and the plane pairs
/// that share a model vertex (the structure graph's rule: regions sharing a vertex are adjacent).
fn exact_input<N: Number>(model: &PolygonalModel) -> ScaffoldInput<N> {
    let exact = |p: [f64; 3]| ExactPoint::<N>::from_f64(p).unwrap();
    let planes = (0..model.planes.len())
        .map(|i| {
            let face = model.faces.iter().find(|f| f.plane.index() == i).unwrap();
            let ring: Vec<ExactPoint<N>> = face
                .outer
                .iter()
                .map(|v| exact(model.vertices[v.index()]))
                .collect();
            plane_through(&ring)
        })
        .collect();
    let mut vertex_planes: HashMap<u32, BTreeSet<u32>> = HashMap::new();
    for f in &model.faces {
        for v in f.rings().flatten() {
            vertex_planes.entry(v.0).or_default().insert(f.plane.0);
        }
    }
    let adjacency: BTreeSet<[u32; 2]> = vertex_planes
        .values()
        .flat_map(|ps| {
            let ps: Vec<u32> = ps.iter().copied().collect();
            (0..ps.len()).flat_map(move |i| {
                (i + 1..ps.len()).map({
                    let ps = ps.clone();
                    move |j| [ps[i], ps[j]]
                })
            })
        })
        .collect();
    let (min, max) = model.bounds();
    ScaffoldInput {
        planes,
        adjacency: adjacency.into_iter().map(|p| p.map(PlaneId)).collect(),
        bounding_box: [min, max],
    }
}

/// The exact plane of a planar ring, oriented like the ring (exact Newell normal).
fn plane_through<N: Number>(ring: &[ExactPoint<N>]) -> ExactPlane<N> {
    // Newell's normal, exact: the sum of cross products of consecutive corners.
    let mut n = [N::zero(), N::zero(), N::zero()];
    for k in 0..ring.len() {
        let (p, q) = (&ring[k].coords, &ring[(k + 1) % ring.len()].coords);
        n[0] = n[0].add(&p[1].sub(&q[1]).mul(&p[2].add(&q[2])));
        n[1] = n[1].add(&p[2].sub(&q[2]).mul(&p[0].add(&q[0])));
        n[2] = n[2].add(&p[0].sub(&q[0]).mul(&p[1].add(&q[1])));
    }
    let a = &ring[0].coords;
    let d = n[0]
        .mul(&a[0])
        .add(&n[1].mul(&a[1]))
        .add(&n[2].mul(&a[2]))
        .neg();
    ExactPlane::from_coefficients([n[0].clone(), n[1].clone(), n[2].clone(), d]).unwrap()
}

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
    let input = exact_input::<structura::exact::Rational>(model);
    let scaffold = build_scaffold(
        &input,
        &ScaffoldParams {
            extent: Extent::Vertices,
            ..ScaffoldParams::default()
        },
    )
    .unwrap();
    scaffold.sanity_check();
    let candidates = arrange(&scaffold);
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
    let mut triangles = vec![Vec::new(); model.planes.len()];
    for (t, plane) in house.mesh.triangles.iter().zip(&house.triangle_planes) {
        triangles[plane.index()].push(t.map(|v| house.mesh.positions[v.index()]));
    }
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
