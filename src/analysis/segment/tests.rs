//! Unit tests of growing and refinement.

use super::grow::{face_normals, grow};
use super::refine::{MergeTest, refine};
use super::refit::refit;
use super::settle;
use super::split::split;
use super::state::{Frame, Partition, RegionState};
use super::*;
use crate::analysis::params::AnalysisParams;
use crate::analysis::planarity;
use crate::geometry::Distance;
use crate::mesh::{Topology, TriangleMesh, VertexId};
use crate::synth::{Kind, SynthParams, generate};

/// An n × n grid of unit squares in the plane z = 0, each cut in two, then
/// (when `fold`) the part with x > n/2 bent up by 90° about x = n/2.
fn sheet(n: u32, fold: bool) -> TriangleMesh {
    let half = (n / 2) as f64;
    let positions = (0..(n + 1) * (n + 1))
        .map(|i| {
            let (x, y) = ((i % (n + 1)) as f64, (i / (n + 1)) as f64);
            if fold && x > half {
                [half, y, x - half]
            } else {
                [x, y, 0.0]
            }
        })
        .collect();
    let mut triangles = Vec::new();
    for y in 0..n {
        for x in 0..n {
            let v = y * (n + 1) + x;
            triangles.push([v, v + 1, v + n + 2].map(VertexId));
            triangles.push([v, v + n + 2, v + n + 1].map(VertexId));
        }
    }
    TriangleMesh {
        positions,
        triangles,
    }
}

fn params() -> AnalysisParams {
    AnalysisParams {
        distance: Distance::Absolute(0.1),
        ..AnalysisParams::default()
    }
}

/// The regions of `mesh` grown with `params`, with its frame.
fn grown(mesh: &TriangleMesh, topology: &Topology, params: &AnalysisParams) -> Partition {
    let frame = Frame::new(mesh, topology, params.distance.resolve(1.0));
    let planarity = planarity::compute(mesh, topology, params);
    grow(
        &frame,
        &planarity,
        &face_normals(&frame, &planarity),
        params,
    )
}

/// A generated building, its topology and its planarity (default parameters).
fn building(kind: Kind, seed: u64, noise: f64) -> (TriangleMesh, Topology, planarity::Planarity) {
    let params = SynthParams {
        kind,
        seed,
        noise,
        ..SynthParams::default()
    };
    let mesh = generate(&params).unwrap().mesh;
    let topology = Topology::new(&mesh);
    let p = planarity::compute(&mesh, &topology, &AnalysisParams::default());
    (mesh, topology, p)
}

#[test]
fn every_face_is_in_exactly_one_region_and_seeds_stay_in_theirs() {
    let (mesh, topology, p) = building(Kind::Hip, 3, 0.1);
    let g = grown(&mesh, &topology, &AnalysisParams::default());
    let mut last = f64::INFINITY;
    for (r, region) in g.regions.iter().flatten().enumerate() {
        let seed = region.faces[0];
        assert_eq!(
            g.label[seed.index()],
            r as u32,
            "the seed of region {r} left it"
        );
        assert!(
            p.face[seed.index()] <= last,
            "seeds are not in decreasing planarity"
        );
        last = p.face[seed.index()];
        assert!(region.faces.iter().all(|f| g.label[f.index()] == r as u32));
    }
    let total: usize = g.regions.iter().flatten().map(|r| r.faces.len()).sum();
    assert_eq!(total, mesh.face_count());
    let seg = segment(&mesh, &topology, &p, &AnalysisParams::default()).unwrap();
    seg.sanity_check(&mesh).unwrap();
}

#[test]
fn a_flat_sheet_is_one_region_with_its_plane() {
    let mesh = sheet(8, false);
    let topology = Topology::new(&mesh);
    let p = planarity::compute(&mesh, &topology, &params());
    let seg = segment(&mesh, &topology, &p, &params()).unwrap();
    assert_eq!(seg.regions.len(), 1);
    assert_eq!(seg.regions[0].plane.normal, [0.0, 0.0, 1.0]);
    assert!(seg.regions[0].plane.offset.abs() < 1e-12);
    assert!((seg.regions[0].area - 64.0).abs() < 1e-9);
}

/// Splits the faces of `mesh` into two grown regions by `left`, with planes fitted to each.
fn two_regions(mesh: &TriangleMesh, frame: &Frame, left: impl Fn(usize) -> bool) -> Partition {
    let label: Vec<u32> = (0..mesh.face_count())
        .map(|f| u32::from(!left(f)))
        .collect();
    let regions = (0..2)
        .map(|r| {
            let faces: Vec<FaceId> = (0..mesh.face_count() as u32)
                .map(FaceId)
                .filter(|f| label[f.index()] == r)
                .collect();
            Some(region_of(frame, faces))
        })
        .collect();
    Partition {
        regions,
        core: vec![true; mesh.face_count()],
        label,
    }
}

fn region_of(frame: &Frame, faces: Vec<FaceId>) -> RegionState {
    let mut moments = crate::analysis::pca::Moments::default();
    let mut seen = std::collections::BTreeSet::new();
    let mut area_vector = [0.0; 3];
    for &f in &faces {
        area_vector = crate::geometry::vector::add(area_vector, frame.area_vector(f));
        for v in frame.mesh.triangles[f.index()] {
            if seen.insert(v) {
                moments.add(frame.local(v));
            }
        }
    }
    let plane = frame.fit(&moments, area_vector).unwrap();
    RegionState {
        faces,
        moments,
        area_vector,
        plane,
        support: 0,
    }
}

#[test]
fn refinement_merges_two_halves_of_a_plane() {
    let mesh = sheet(8, false);
    let topology = Topology::new(&mesh);
    let frame = Frame::new(&mesh, &topology, 0.1);
    let halves = two_regions(&mesh, &frame, |f| f % 16 < 8);
    let (regions, labels) = refine(&frame, halves, &params()).into_regions(&frame);
    assert_eq!(regions.len(), 1);
    assert!(labels.iter().all(|r| r.0 == 0));
    assert_eq!(regions[0].faces.len(), mesh.face_count());
}

#[test]
fn refinement_keeps_perpendicular_planes_apart() {
    let mesh = sheet(8, true);
    let topology = Topology::new(&mesh);
    let frame = Frame::new(&mesh, &topology, 0.1);
    let planes = two_regions(&mesh, &frame, |f| {
        mesh.corners(FaceId(f as u32)).iter().all(|p| p[2] == 0.0)
    });
    let (regions, _) = refine(&frame, planes, &params()).into_regions(&frame);
    assert_eq!(regions.len(), 2);
    let n: Vec<Point3> = regions.iter().map(|r| r.plane.normal).collect();
    assert!(
        crate::geometry::vector::dot(n[0], n[1]).abs() < 1e-12,
        "{n:?}"
    );
}

#[test]
fn after_refinement_no_touching_pair_passes_the_merge_test() {
    let (mesh, topology, p) = building(Kind::TGable, 2, 0.25);
    let params = AnalysisParams::default();
    let seg = segment(&mesh, &topology, &p, &params).unwrap();
    let frame = Frame::new(&mesh, &topology, seg.distance);
    let grown = grow(&frame, &p, &face_normals(&frame, &p), &params);
    let before = grown.len();
    assert!(
        refine(&frame, grown, &params).len() < before,
        "refinement merged nothing"
    );
    let states: Vec<RegionState> = seg
        .regions
        .iter()
        .map(|r| {
            let mut state = region_of(&frame, r.faces.clone());
            state.plane = state::LocalPlane {
                normal: r.plane.normal,
                offset: r.plane.offset + crate::geometry::vector::dot(r.plane.normal, frame.origin),
            };
            state
        })
        .collect();
    let test = MergeTest::new(&params);
    for e in 0..topology.edge_count() {
        let faces = topology.edge_faces(crate::mesh::EdgeId(e as u32));
        let (a, b) = (
            seg.face_region[faces[0].index()],
            seg.face_region[faces[faces.len() - 1].index()],
        );
        if a != b {
            assert!(
                test.check(&frame, &states[a.index()], &states[b.index()])
                    .is_none(),
                "regions {a:?} and {b:?} should have merged"
            );
        }
    }
}

#[test]
fn normals_point_out_of_a_closed_outward_mesh() {
    let s = generate(&SynthParams {
        kind: Kind::Gable,
        seed: 1,
        ..SynthParams::default()
    })
    .unwrap();
    let topology = Topology::new(&s.mesh);
    let p = planarity::compute(&s.mesh, &topology, &AnalysisParams::default());
    let seg = segment(&s.mesh, &topology, &p, &AnalysisParams::default()).unwrap();
    let (lo, hi) = s.model.bounds();
    let centre = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
    for r in &seg.regions {
        assert!(
            r.plane.distance(centre) < 0.0,
            "the centre is outside {:?}",
            r.plane
        );
    }
}

#[test]
fn bad_inputs_are_refused() {
    let mesh = sheet(2, false);
    let topology = Topology::new(&mesh);
    let p = planarity::compute(&mesh, &topology, &params());
    let bad = AnalysisParams {
        merge_fraction: 0.0,
        ..params()
    };
    assert!(matches!(
        segment(&mesh, &topology, &p, &bad),
        Err(SegmentError::Params(_))
    ));
    let other = planarity::compute(
        &sheet(3, false),
        &Topology::new(&sheet(3, false)),
        &params(),
    );
    assert!(matches!(
        segment(&mesh, &topology, &other, &params()),
        Err(SegmentError::PlanarityMismatch { .. })
    ));
    let empty = TriangleMesh::default();
    let t = Topology::new(&empty);
    let pe = planarity::compute(&empty, &t, &params());
    assert!(matches!(
        segment(&empty, &t, &pe, &params()),
        Err(SegmentError::EmptyMesh)
    ));
}

/// Whether face `f` of a folded `sheet` lies on its flat part.
fn on_flat_part(mesh: &TriangleMesh, f: usize) -> bool {
    mesh.corners(FaceId(f as u32)).iter().all(|p| p[2] == 0.0)
}

/// Whether face `f` of a folded `sheet` lies on its flat part or the first
/// row of its upright part.
fn on_flat_part_or_first_row(mesh: &TriangleMesh, f: usize) -> bool {
    mesh.corners(FaceId(f as u32)).iter().all(|p| p[2] <= 1.0)
}

#[test]
fn settling_gives_a_band_taken_across_an_edge_back() {
    let mesh = sheet(8, true);
    let topology = Topology::new(&mesh);
    let frame = Frame::new(&mesh, &topology, 1.5);
    let flat = |f: usize| on_flat_part(&mesh, f);
    // The flat region also holds the first row of the upright part.
    let band = |f: usize| on_flat_part_or_first_row(&mesh, f);
    let mut partition = two_regions(&mesh, &frame, band);
    assert!((0..mesh.face_count()).any(|f| band(f) && !flat(f)));
    settle::settle(&frame, &mut partition, 20f64.to_radians().cos());
    let (regions, labels) = partition.into_regions(&frame);
    assert_eq!(regions.len(), 2);
    for f in 0..mesh.face_count() {
        assert_eq!(labels[f] == labels[0], flat(f) == flat(0), "face {f}");
    }
    let normals: Vec<Point3> = regions.iter().map(|r| r.plane.normal).collect();
    assert!(
        normals.contains(&[0.0, 0.0, 1.0]) || normals.contains(&[0.0, 0.0, -1.0]),
        "{normals:?}"
    );
    assert!(normals.iter().any(|n| n[0].abs() == 1.0), "{normals:?}");
}

#[test]
fn regions_are_edge_connected_after_settling() {
    for (kind, seed) in [(Kind::Hip, 1), (Kind::ChimneyDormer, 2), (Kind::Twin, 0)] {
        let (mesh, topology, p) = building(kind, seed, 0.25);
        let seg = segment(&mesh, &topology, &p, &AnalysisParams::default()).unwrap();
        for (r, region) in seg.regions.iter().enumerate() {
            let mut reached = std::collections::BTreeSet::from([region.faces[0]]);
            let mut stack = vec![region.faces[0]];
            while let Some(f) = stack.pop() {
                for g in topology.face_neighbours(f) {
                    if seg.face_region[g.index()].index() == r && reached.insert(g) {
                        stack.push(g);
                    }
                }
            }
            assert_eq!(
                reached.len(),
                region.faces.len(),
                "{kind} {seed}: region {r} is not connected"
            );
        }
    }
}

#[test]
fn the_robust_refit_leaves_out_a_band_of_the_neighbouring_plane() {
    let mesh = sheet(8, true);
    let topology = Topology::new(&mesh);
    let frame = Frame::new(&mesh, &topology, 1.5);
    // The flat region also holds the first row of the upright part (a band
    // 1 high along its 8 long edge), and its plane, as if fitted to its
    // core faces, to the flat faces and the band's first two of eight
    // squares: tilted.
    let corners = |f: usize| mesh.corners(FaceId(f as u32));
    let band = |f: usize| on_flat_part_or_first_row(&mesh, f);
    let mut partition = two_regions(&mesh, &frame, band);
    let core: Vec<FaceId> = (0..mesh.face_count())
        .filter(|&f| band(f) && corners(f).iter().all(|p| p[2] == 0.0 || p[1] <= 2.0))
        .map(|f| FaceId(f as u32))
        .collect();
    partition.regions[0].as_mut().unwrap().plane = region_of(&frame, core).plane;
    let tilt = |p: &Partition| {
        let n = p.regions[0].as_ref().unwrap().plane.normal;
        n[2].abs().min(1.0).acos().to_degrees()
    };
    assert!(tilt(&partition) > 1.0, "{}", tilt(&partition));
    refit(&frame, &mut partition);
    assert!(tilt(&partition) < 1e-6, "{}", tilt(&partition));
    let flat = partition.regions[0].as_ref().unwrap().plane;
    assert!(frame.fitted(&flat).distance([1.0, 1.0, 0.0]).abs() < 1e-9);
    // The upright region, without a band, keeps its plane x = 4.
    let upright = frame.fitted(&partition.regions[1].as_ref().unwrap().plane);
    assert!(
        (upright.normal[0].abs() - 1.0).abs() < 1e-9
            && upright.distance([4.0, 0.0, 2.0]).abs() < 1e-9
    );
}

#[test]
fn a_plane_a_region_took_whole_is_split_off() {
    let mesh = sheet(8, true);
    let topology = Topology::new(&mesh);
    let frame = Frame::new(&mesh, &topology, 10.0);
    // One region holds the whole folded sheet with the flat part's plane;
    // only the flat faces count in its fit.
    let flat = |f: usize| on_flat_part(&mesh, f);
    let faces: Vec<FaceId> = (0..mesh.face_count() as u32).map(FaceId).collect();
    let mut region = region_of(&frame, faces.clone());
    region.plane = region_of(
        &frame,
        faces.into_iter().filter(|f| flat(f.index())).collect(),
    )
    .plane;
    let mut partition = Partition {
        regions: vec![Some(region)],
        label: vec![0; mesh.face_count()],
        core: (0..mesh.face_count()).map(flat).collect(),
    };
    // The upright part has 32 of area. The region is clean (the flat
    // faces, on its plane, hold half its area), so the part is split off
    // from a tenth of an important region's area, not below.
    let mut unchanged = partition.clone();
    assert!(!split(
        &frame,
        &mut unchanged,
        &vec![321.0; mesh.face_count()],
        10.0
    ));
    assert_eq!(unchanged.len(), 1);
    assert!(split(
        &frame,
        &mut partition,
        &vec![320.0; mesh.face_count()],
        10.0
    ));
    let (regions, labels) = partition.into_regions(&frame);
    assert_eq!(regions.len(), 2);
    for f in 0..mesh.face_count() {
        assert_eq!(labels[f] == labels[0], flat(f) == flat(0), "face {f}");
    }
    let upright = regions
        .iter()
        .find(|r| r.plane.normal[0].abs() > 0.5)
        .unwrap();
    assert!((upright.plane.normal[0].abs() - 1.0).abs() < 1e-12);
    assert!(upright.plane.distance([4.0, 3.0, 2.0]).abs() < 1e-9);
}

#[test]
fn a_region_whose_faces_lie_on_its_plane_is_trusted_though_few_count() {
    let mesh = sheet(8, true);
    let topology = Topology::new(&mesh);
    let frame = Frame::new(&mesh, &topology, 1.5);
    let flat = |f: usize| on_flat_part(&mesh, f);
    let band = |f: usize| on_flat_part_or_first_row(&mesh, f);
    let mut partition = two_regions(&mesh, &frame, band);
    // Only a quarter of the upright region's faces count in its fit (as
    // when the others' k-ring normals blend in the flat part's).
    let low = |f: usize| mesh.corners(FaceId(f as u32)).iter().all(|p| p[1] <= 2.0);
    for f in 0..mesh.face_count() {
        partition.core[f] = partition.label[f] == 0 || low(f);
    }
    let settled = |min_alignment: f64| {
        let mut p = partition.clone();
        settle::settle(&frame, &mut p, min_alignment);
        let (_, labels) = p.into_regions(&frame);
        (0..mesh.face_count()).all(|f| (labels[f] == labels[0]) == flat(f))
    };
    // Trusted by its faces' own normals, it takes the band back; with no
    // face aligned (a cosine above 1), it is not trusted and cannot.
    assert!(settled(20f64.to_radians().cos()));
    assert!(!settled(1.5));
}
