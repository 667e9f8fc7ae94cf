//! The exact scaffold and the per-plane arrangements on buildings whose
//! answer is known, and their invariants on random plane sets.

use crate::common;

use std::collections::HashSet;

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use structura::candidates::arrangement::Candidates;
use structura::candidates::build_candidates;
use structura::candidates::scaffold::{
    Extent, LineSet, PlaneId, Scaffold, ScaffoldInput, ScaffoldParams, build_scaffold,
};
use structura::exact::{ExactPoint, Frame, Number, Sign, cmp_angle, triple_point};

type Plane64 = ([f64; 3], f64);

fn input<N: Number>(
    planes: &[Plane64],
    adjacency: &[[u32; 2]],
    bounding_box: [[f64; 3]; 2],
) -> ScaffoldInput<N> {
    common::exact_input(planes, adjacency, bounding_box)
}

fn vertices_mode() -> ScaffoldParams {
    ScaffoldParams {
        extent: Extent::Vertices,
        ..ScaffoldParams::default()
    }
}

fn build<N: Number>(input: &ScaffoldInput<N>, params: ScaffoldParams) -> (Scaffold<N>, Candidates) {
    let built = build_candidates(input, &params).unwrap();
    built.scaffold.sanity_check();
    (built.scaffold, built.candidates)
}

/// The unit cube: planes x = 0, x = 1, y = 0, y = 1, z = 0, z = 1 (outward), each adjacent to the four it meets.
fn cube() -> (Vec<Plane64>, Vec<[u32; 2]>) {
    let planes = vec![
        ([-1.0, 0.0, 0.0], 0.0),
        ([1.0, 0.0, 0.0], -1.0),
        ([0.0, -1.0, 0.0], 0.0),
        ([0.0, 1.0, 0.0], -1.0),
        ([0.0, 0.0, -1.0], 0.0),
        ([0.0, 0.0, 1.0], -1.0),
    ];
    let adjacency = (0..6u32)
        .flat_map(|a| {
            (a + 1..6)
                .filter(move |b| a / 2 != b / 2)
                .map(move |b| [a, b])
        })
        .collect();
    (planes, adjacency)
}

fn check_cube<N: Number>() {
    let (planes, adjacency) = cube();
    let (s, c) = build(
        &input::<N>(&planes, &adjacency, [[0.0; 3], [1.0; 3]]),
        vertices_mode(),
    );
    assert_eq!((s.vertices.len(), s.edges.len(), c.faces.len()), (8, 12, 6));
    assert!(c.fans.iter().all(|f| f.len() == 2));
    assert!(
        c.faces
            .iter()
            .all(|f| f.outer.len() == 4 && f.holes.is_empty() && f.area == 1.0)
    );
    assert!(s.vertices.iter().all(|v| v.planes.len() == 3));
}

fn check_gable<N: Number>() {
    let (planes, adjacency) = common::gable_house_planes();
    let (s, c) = build(
        &input::<N>(&planes, &adjacency, [[0.0; 3], [10.0, 6.0, 5.0]]),
        vertices_mode(),
    );
    assert_eq!(
        (s.vertices.len(), s.edges.len(), c.faces.len()),
        (10, 15, 7)
    );
    assert!(c.fans.iter().all(|f| f.len() == 2), "{:?}", c.fans);
    let mut areas: Vec<f64> = c.faces.iter().map(|f| f.area).collect();
    areas.sort_by(f64::total_cmp);
    let roof = 10.0 * 13f64.sqrt();
    let expected = [24.0, 24.0, 30.0, 30.0, roof, roof, 60.0];
    assert!(
        areas
            .iter()
            .zip(expected)
            .all(|(a, e)| (a - e).abs() < 1e-12),
        "{areas:?}"
    );
    // The gables are pentagons with their apex on three planes: gable, and both slopes.
    let apex = ExactPoint::<N>::from_f64([0.0, 3.0, 5.0]).unwrap();
    let v = s.vertices.iter().find(|v| v.point == apex).unwrap();
    assert_eq!(v.planes, [3, 5, 6].map(PlaneId));
    let gable_face = c.faces.iter().find(|f| f.plane == PlaneId(3)).unwrap();
    assert_eq!(gable_face.outer.len(), 5);
}

fn check_hip_corner<N: Number>() {
    // A hip roof corner: walls x = 0, y = 0 and slopes z = 3 + x, z = 3 + y
    // meet in one point; every triple of them gives that one vertex.
    let planes = vec![
        ([-1.0, 0.0, 0.0], 0.0),
        ([0.0, -1.0, 0.0], 0.0),
        ([-1.0, 0.0, 1.0], -3.0),
        ([0.0, -1.0, 1.0], -3.0),
    ];
    let adjacency = vec![[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]];
    let s = build_scaffold(
        &input::<N>(&planes, &adjacency, [[-1.0, -1.0, 0.0], [1.0, 1.0, 4.0]]),
        &vertices_mode(),
    )
    .unwrap();
    s.sanity_check();
    let corner = ExactPoint::<N>::from_f64([0.0, 0.0, 3.0]).unwrap();
    let at_corner: Vec<_> = s.vertices.iter().filter(|v| v.point == corner).collect();
    assert_eq!(at_corner.len(), 1);
    assert_eq!(at_corner[0].planes, [0, 1, 2, 3].map(PlaneId));
}

fn check_box_mode_closes_every_plane<N: Number>() {
    // The cube in box mode: every cube plane is cut by its four neighbours and
    // by the box into a 3 × 3 grid.
    let (planes, adjacency) = cube();
    let (s, c) = build(
        &input::<N>(&planes, &adjacency, [[0.0; 3], [1.0; 3]]),
        ScaffoldParams {
            extent: Extent::Box,
            ..ScaffoldParams::default()
        },
    );
    assert_eq!(c.faces.len(), 6 * 9);
    assert!(
        c.arrangements
            .iter()
            .all(|a| a.euler_holds() && a.components == 1)
    );
    // The unit squares are still there, each bounded by four edges with two faces each.
    let squares: Vec<_> = c.faces.iter().filter(|f| f.area == 1.0).collect();
    assert_eq!(squares.len(), 6);
    let _ = s;
}

fn check_island_becomes_a_hole<N: Number>() {
    // A flat roof z = 3 over x ∈ [0, 10], y ∈ [0, 6] with a chimney over
    // [4, 5] × [2, 3]: in vertices mode the chimney's trace is an island of
    // the roof plane, so the roof is a rectangle with a square hole.
    let (planes, adjacency) = common::roof_with_chimney();
    let (s, c) = build(
        &input::<N>(&planes, &adjacency, [[0.0; 3], [10.0, 6.0, 4.0]]),
        vertices_mode(),
    );
    let roof: Vec<_> = c.faces.iter().filter(|f| f.plane == PlaneId(0)).collect();
    assert_eq!(roof.len(), 2);
    let holed = roof.iter().find(|f| !f.holes.is_empty()).unwrap();
    assert_eq!(
        (holed.outer.len(), holed.holes.len(), holed.holes[0].len()),
        (4, 1, 4)
    );
    assert_eq!(holed.area, 59.0);
    assert!(roof.iter().any(|f| f.holes.is_empty() && f.area == 1.0));
    // Each edge of the hole bounds both roof faces and the chimney wall above it.
    let roof_ids: Vec<_> = c
        .faces
        .iter()
        .enumerate()
        .filter(|(_, f)| f.plane == PlaneId(0))
        .map(|(i, _)| i as u32)
        .collect();
    let hole_edges: Vec<_> = c
        .fans
        .iter()
        .filter(|fan| roof_ids.iter().all(|r| fan.iter().any(|f| f.0 == *r)))
        .collect();
    assert_eq!(hole_edges.len(), 4);
    for fan in hole_edges {
        assert_eq!(fan.len(), 3);
        assert!(
            fan.iter()
                .any(|f| (5..=8).contains(&c.faces[f.index()].plane.0))
        );
    }
    assert!(c.arrangements.iter().all(|a| a.euler_holds()));
    let _ = s;
}

macro_rules! on_every_backend {
    ($($test:ident: $check:ident),* $(,)?) => {$(
        #[test]
        fn $test() {
            #[cfg(feature = "rug")]
            $check::<structura::exact::RugRational>();
            #[cfg(feature = "num-rational")]
            $check::<structura::exact::BigRational>();
        }
    )*};
}

on_every_backend!(
    cube_gives_eight_corners_twelve_edges_six_squares: check_cube,
    gable_house_gives_its_ten_corners_and_seven_faces: check_gable,
    four_planes_through_one_point_give_one_vertex: check_hip_corner,
    box_mode_closes_every_plane: check_box_mode_closes_every_plane,
    a_chimney_trace_is_a_hole_of_the_roof: check_island_becomes_a_hole,
);

/// Twice the exact 2D area of a ring of scaffold vertices in a plane's frame.
fn twice_area<N: Number>(
    s: &Scaffold<N>,
    frame: &Frame,
    ring: &[structura::candidates::scaffold::PointId],
) -> N {
    let p: Vec<[N; 2]> = ring
        .iter()
        .map(|v| frame.project_point(&s.vertices[v.index()].point))
        .collect();
    (0..p.len()).fold(N::zero(), |acc, i| {
        let (a, b) = (&p[i], &p[(i + 1) % p.len()]);
        acc.add(&a[0].mul(&b[1]).sub(&a[1].mul(&b[0])))
    })
}

/// Twice the exact area of plane ∩ box, computed independently: the plane's
/// crossings with the box's edges, sorted around their centroid.
fn twice_clipped_area<N: Number>(s: &Scaffold<N>, plane: usize) -> N {
    let a = &s.planes[plane];
    let faces = &s.planes[s.region_count()..];
    let mut corners: HashSet<ExactPoint<N>> = HashSet::new();
    for (i, f) in faces.iter().enumerate() {
        for g in &faces[i + 1..] {
            if let Some(p) = triple_point(a, f, g)
                && faces.iter().all(|h| h.side(&p) != Sign::Positive)
            {
                corners.insert(p);
            }
        }
    }
    let frame = Frame::of(a);
    let points: Vec<[N; 2]> = corners.iter().map(|p| frame.project_point(p)).collect();
    if points.len() < 3 {
        return N::zero();
    }
    let n = N::from_i64(points.len() as i64);
    let centre = [0, 1].map(|k| {
        points
            .iter()
            .fold(N::zero(), |acc, p| acc.add(&p[k]))
            .div(&n)
    });
    let mut sorted = points.clone();
    sorted.sort_by(|p, q| {
        cmp_angle(
            &[p[0].sub(&centre[0]), p[1].sub(&centre[1])],
            &[q[0].sub(&centre[0]), q[1].sub(&centre[1])],
        )
    });
    (0..sorted.len()).fold(N::zero(), |acc, i| {
        let (p, q) = (&sorted[i], &sorted[(i + 1) % sorted.len()]);
        acc.add(&p[0].mul(&q[1]).sub(&p[1].mul(&q[0])))
    })
}

fn random_planes_tile_their_clipped_regions<N: Number>(
    planes: &[Plane64],
) -> Result<(), TestCaseError> {
    let input = input::<N>(planes, &[], [[-10.0; 3], [10.0; 3]]);
    let params = ScaffoldParams {
        extent: Extent::Box,
        lines: LineSet::All,
        ..ScaffoldParams::default()
    };
    let (s, c) = build(&input, params);
    for arrangement in &c.arrangements {
        prop_assert!(arrangement.euler_holds(), "{:?}", arrangement);
    }
    for p in 0..s.region_count() {
        let frame = Frame::of(&s.planes[p]);
        let total = c
            .faces
            .iter()
            .filter(|f| f.plane.index() == p)
            .fold(N::zero(), |acc, f| {
                let holes = f
                    .holes
                    .iter()
                    .fold(N::zero(), |h, ring| h.add(&twice_area(&s, &frame, ring)));
                acc.add(&twice_area(&s, &frame, &f.outer)).add(&holes)
            });
        prop_assert_eq!(total, twice_clipped_area(&s, p), "plane {}", p);
    }
    // Every edge of a region plane's arrangement bounds one or two of its faces.
    for (e, fan) in c.fans.iter().enumerate() {
        let line = &s.lines[s.edges[e].line.index()];
        let region_planes = line
            .planes
            .iter()
            .filter(|p| p.index() < s.region_count())
            .count();
        prop_assert!(fan.len() <= 2 * region_planes);
    }
    Ok(())
}

fn plane() -> impl Strategy<Value = Plane64> {
    ([-4..=4i32, -4..=4i32, -4..=4i32], -8..=8i32)
        .prop_filter("non-zero normal", |(n, _)| n.iter().any(|&c| c != 0))
        .prop_map(|(n, d)| (n.map(f64::from), f64::from(d)))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/scaffold.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn arrangements_satisfy_euler_and_tile_the_clipped_planes(planes in prop::collection::vec(plane(), 1..7)) {
        #[cfg(feature = "rug")]
        random_planes_tile_their_clipped_regions::<structura::exact::RugRational>(&planes)?;
        #[cfg(feature = "num-rational")]
        random_planes_tile_their_clipped_regions::<structura::exact::BigRational>(&planes)?;
    }
}

/// Everything the scaffold and the arrangements computed, as text.
#[cfg(feature = "rug")]
fn transcript<N: Number>(planes: &[Plane64], params: ScaffoldParams) -> Vec<String> {
    let adjacency: Vec<[u32; 2]> = (0..planes.len() as u32)
        .flat_map(|a| (a + 1..planes.len() as u32).map(move |b| [a, b]))
        .collect();
    let (s, c) = build(
        &input::<N>(planes, &adjacency, [[-10.0; 3], [10.0; 3]]),
        params,
    );
    let mut out: Vec<String> = s
        .vertices
        .iter()
        .map(|v| {
            format!(
                "{:?} {:?}",
                v.point
                    .coords
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>(),
                v.planes
            )
        })
        .collect();
    out.extend(s.edges.iter().map(|e| format!("{e:?}")));
    out.extend(c.faces.iter().map(|f| format!("{f:?}")));
    out.extend(c.fans.iter().map(|f| format!("{f:?}")));
    out
}

#[cfg(feature = "rug")]
proptest! {
    #![proptest_config(ProptestConfig {
        cases: 16,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/scaffold.txt"))),
        ..ProptestConfig::default()
    })]

    /// The scaffold and the arrangements are built in parallel; their
    /// vertices, edges, candidates and fans (ids included) must not
    /// depend on how many threads run them.
    #[test]
    fn scaffolds_do_not_depend_on_the_thread_count(planes in prop::collection::vec(plane(), 1..8), vertices in any::<bool>()) {
        let extent = if vertices { Extent::Vertices } else { Extent::Box };
        let params = ScaffoldParams { extent, ..ScaffoldParams::default() };
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool")
                .install(|| transcript::<structura::exact::RugRational>(&planes, params))
        };
        prop_assert_eq!(run(1), run(3));
    }
}

#[cfg(all(feature = "rug", feature = "num-rational"))]
proptest! {
    #![proptest_config(ProptestConfig {
        cases: 32,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/scaffold.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn both_backends_build_identical_scaffolds(planes in prop::collection::vec(plane(), 1..6), vertices in any::<bool>()) {
        use structura::exact::{BigRational, RugRational};
        let extent = if vertices { Extent::Vertices } else { Extent::Box };
        let params = ScaffoldParams { extent, lines: LineSet::Graph, ..ScaffoldParams::default() };
        prop_assert_eq!(transcript::<RugRational>(&planes, params), transcript::<BigRational>(&planes, params));
    }
}

#[test]
fn debug_files_show_the_scaffold_and_the_candidates() {
    use structura::tools::debug::scaffold::write_debug_files;
    let (planes, adjacency) = common::gable_house_planes();
    let (s, c) = build(
        &input::<structura::exact::Rational>(&planes, &adjacency, [[0.0; 3], [10.0, 6.0, 5.0]]),
        ScaffoldParams::default(),
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("debug");
    let summary = write_debug_files(&out, &s, &c, None).unwrap();
    assert_eq!(
        (summary.vertices, summary.edges, summary.candidates),
        (s.vertices.len(), s.edges.len(), c.faces.len())
    );
    let obj = std::fs::read_to_string(out.join("scaffold.obj")).unwrap();
    assert_eq!(
        obj.lines().filter(|l| l.starts_with("v ")).count(),
        s.vertices.len()
    );
    assert_eq!(
        obj.lines().filter(|l| l.starts_with("l ")).count(),
        s.edges.len()
    );
    let (_, ply) = structura::mesh::read_mesh(&out.join("candidates.ply")).unwrap();
    // Every candidate (without holes here) of n corners gives n − 2 triangles.
    let expected: usize = c.faces.iter().map(|f| f.outer.len() - 2).sum();
    assert_eq!(ply.face_count(), expected);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("scaffold.json")).unwrap()).unwrap();
    assert_eq!(json["candidates"], c.faces.len());
    assert_eq!(json["region_planes"], 7);
    let fan_total: u64 = json["fan_sizes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(fan_total as usize, s.edges.len());
}
