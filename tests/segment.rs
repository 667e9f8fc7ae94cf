//! Segmentation and structure on generated buildings, against their ground
//! truth: every true planar patch of at least 1 % of the area (2 % above
//! σ = ¼ of the edge length) is found as exactly one important region
//! with the right plane (normal within max(3°, 1.5 × the best possible
//! fit's angle)), and every pair of truly adjacent patches is an edge of
//! the structure graph.

use crate::common;

use std::collections::{BTreeMap, BTreeSet};

use structura::analysis::structure::{Analysis, analyse};
use structura::mesh::{EdgeId, FaceId, Topology};
use structura::pipeline::params::Params;
use structura::synth::{Kind, SynthParams, Synthetic, generate};

/// The kinds of the acceptance test; box and gable first (they pass at
/// every noise level: see the tests below).
const KINDS: [Kind; 8] = [
    Kind::Box,
    Kind::Gable,
    Kind::Hip,
    Kind::LHip,
    Kind::TGable,
    Kind::ChimneyDormer,
    Kind::Twin,
    Kind::Pair,
];

const EDGE_LENGTH: f64 = 0.5;

fn building(kind: Kind, seed: u64, noise: f64) -> Synthetic {
    generate(&SynthParams {
        kind,
        seed,
        noise,
        edge_length: EDGE_LENGTH,
        ..SynthParams::default()
    })
    .unwrap_or_else(|e| panic!("{kind} {seed}: {e}"))
}

/// A true patch: an edge-connected set of triangles on one true plane.
struct Patches {
    /// Patch of each triangle.
    of_face: Vec<usize>,
    /// True plane, area and area-weighted centroid of each patch.
    plane: Vec<usize>,
    area: Vec<f64>,
    centroid: Vec<[f64; 3]>,
}

fn area(s: &Synthetic, f: FaceId) -> f64 {
    s.mesh.face_area(f)
}

fn patches(s: &Synthetic, topology: &Topology) -> Patches {
    let n = s.mesh.face_count();
    let mut p = Patches {
        of_face: vec![usize::MAX; n],
        plane: Vec::new(),
        area: Vec::new(),
        centroid: Vec::new(),
    };
    for start in 0..n {
        if p.of_face[start] != usize::MAX {
            continue;
        }
        let (id, plane) = (p.plane.len(), s.triangle_planes[start]);
        p.plane.push(plane.index());
        p.area.push(0.0);
        let mut moment = [0.0; 3];
        let mut stack = vec![FaceId(start as u32)];
        p.of_face[start] = id;
        while let Some(f) = stack.pop() {
            let a = area(s, f);
            p.area[id] += a;
            let corners = s.mesh.corners(f);
            for (i, m) in moment.iter_mut().enumerate() {
                *m += a * corners.iter().map(|c| c[i]).sum::<f64>() / 3.0;
            }
            for g in topology.face_neighbours(f) {
                if p.of_face[g.index()] == usize::MAX && s.triangle_planes[g.index()] == plane {
                    p.of_face[g.index()] = id;
                    stack.push(g);
                }
            }
        }
        p.centroid.push(moment.map(|m| m / p.area[id]));
    }
    p
}

/// Pairs of patches sharing a mesh edge.
fn adjacent_patches(p: &Patches, topology: &Topology) -> BTreeSet<(usize, usize)> {
    let mut pairs = BTreeSet::new();
    for e in 0..topology.edge_count() {
        let faces = topology.edge_faces(EdgeId(e as u32));
        for a in faces {
            for b in faces {
                let (x, y) = (p.of_face[a.index()], p.of_face[b.index()]);
                if x < y {
                    pairs.insert((x, y));
                }
            }
        }
    }
    pairs
}

/// The patch holding most of each important region's area, per graph node.
fn node_patches(s: &Synthetic, p: &Patches, a: &Analysis) -> Vec<usize> {
    a.structure
        .regions()
        .map(|r| {
            let mut by_patch = BTreeMap::new();
            for &f in &r.faces {
                *by_patch.entry(p.of_face[f.index()]).or_insert(0.0) += area(s, f);
            }
            by_patch
                .into_iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap()
                .0
        })
        .collect()
}

/// Checks one building (panicking with the reason); returns a one-line summary.
fn check(kind: Kind, seed: u64, noise: f64) -> String {
    let s = building(kind, seed, noise);
    let a = analyse(&s.mesh, &Params::default().analysis()).unwrap();
    a.segmentation.sanity_check(&s.mesh).unwrap();
    a.structure.sanity_check().unwrap();
    let p = patches(&s, &a.topology);
    let total: f64 = p.area.iter().sum();
    let nodes = node_patches(&s, &p, &a);
    let regions: Vec<_> = a.structure.regions().collect();
    // Without noise, 2σ = 0 cannot be met exactly: faces of a neighbouring
    // plane within the distance threshold of an edge join a region.
    let tolerance = (2.0 * noise).max(0.01 * EDGE_LENGTH);
    let (mut worst_angle, mut worst_offset) = (0.0f64, 0.0f64);
    // Issue 19, decision 2: planes under 2 % of the area are required only
    // at σ ≤ ¼ of the edge length.
    let least = if noise <= 0.25 * EDGE_LENGTH {
        0.01
    } else {
        0.02
    };
    let significant: Vec<usize> = (0..p.area.len())
        .filter(|&i| p.area[i] >= least * total)
        .collect();
    for &patch in &significant {
        // Regions given one supporting plane (coplanar regularisation) count once.
        let mut found: Vec<usize> = (0..nodes.len()).filter(|&n| nodes[n] == patch).collect();
        found.sort_by_key(|&n| regions[n].support);
        found.dedup_by_key(|&mut n| regions[n].support);
        let truth = &s.model.planes[p.plane[patch]];
        assert_eq!(
            found.len(),
            1,
            "{kind} seed {seed} noise {noise}: patch {patch} ({:.2} % of the area, {:?} {:.3?}) maps to {} regions",
            100.0 * p.area[patch] / total,
            truth.semantic,
            truth.normal,
            found.len()
        );
        let fitted = a.structure.planes[regions[found[0]].support];
        let cos: f64 = (0..3).map(|i| fitted.normal[i] * truth.normal[i]).sum();
        let angle = cos.clamp(-1.0, 1.0).acos().to_degrees();
        // The offset error is the fitted plane's distance from the patch's
        // centroid (which lies on the true plane): the offset at the
        // origin would grow with the distance of the building from it.
        let offset = fitted.distance(p.centroid[patch]).abs();
        worst_angle = worst_angle.max(angle);
        worst_offset = worst_offset.max(offset);
        // Issue 19, decision 1: within max(3°, 1.5 × the best possible fit's angle).
        let oracle = oracle_angle(&s, &p, patch);
        assert!(
            angle <= 3f64.max(1.5 * oracle),
            "{kind} seed {seed} noise {noise}: patch {patch} ({:.2} %): normal {angle:.3}° off; a fit to exactly its vertices {oracle:.3}° off",
            100.0 * p.area[patch] / total,
        );
        assert!(
            offset <= tolerance,
            "{kind} seed {seed} noise {noise}: patch {patch}: offset {offset:.4} off (tolerance {tolerance})"
        );
    }
    // Two patches' planes are adjacent when a node of one has an edge to a
    // node of the other (a patch's nodes share one supporting plane).
    let nodes = &nodes;
    let nodes_of = |patch: usize| {
        (0..nodes.len())
            .filter(move |&n| nodes[n] == patch)
            .map(petgraph::graph::NodeIndex::new)
    };
    let mut edges = 0;
    for (x, y) in adjacent_patches(&p, &a.topology) {
        let checked = significant.contains(&x) && significant.contains(&y);
        if !checked || nodes_of(x).next().is_none() || nodes_of(y).next().is_none() {
            continue;
        }
        assert!(
            nodes_of(x).any(|m| nodes_of(y).any(|n| a.structure.graph.contains_edge(m, n))),
            "{kind} seed {seed} noise {noise}: patches {x} and {y} touch but their regions have no edge"
        );
        edges += 1;
    }
    format!(
        "{kind:>14} seed {seed} noise {noise}: {} faces, {} grown, {} regions, {} important, {} significant patches, {} graph edges ({edges} true checked), worst normal {worst_angle:.3}°, worst offset {worst_offset:.4}",
        s.mesh.face_count(),
        a.segmentation.grown_count,
        a.segmentation.regions.len(),
        a.structure.graph.node_count(),
        significant.len(),
        a.structure.graph.edge_count(),
    )
}

/// Runs `check` on every case, printing a line each; returns the failures'
/// messages by case ("kind seed S noise N"). A failure is one of `check`'s
/// assertions, whose messages name the case; any other panic (a crash in
/// the library, an unwrap) fails the test at once, open case or not: it
/// used to count as "still failing" and could hide there (issue 34).
fn failures(kinds: &[Kind], seeds: &[u64], noises: &[f64]) -> BTreeMap<String, String> {
    let mut failures = BTreeMap::new();
    for &kind in kinds {
        for &seed in seeds {
            for &noise in noises {
                let case = format!("{kind} seed {seed} noise {noise}");
                match std::panic::catch_unwind(|| check(kind, seed, noise)) {
                    Ok(line) => println!("{line}"),
                    Err(e) => {
                        let message = e
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| e.downcast_ref::<&str>().map(|m| m.to_string()))
                            .unwrap_or_default();
                        assert!(
                            message.contains(&format!("{case}:")),
                            "{case} crashed, which no acceptance case may: {message}"
                        );
                        failures.insert(case, message);
                    }
                }
            }
        }
    }
    failures
}

/// Runs `check` on every case and fails listing the failures.
fn check_all(kinds: &[Kind], seeds: &[u64], noises: &[f64]) {
    let failures = failures(kinds, seeds, noises);
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.into_values().collect::<Vec<_>>().join("\n")
    );
}

const NOISES: [f64; 3] = [0.0, 0.25 * EDGE_LENGTH, 0.5 * EDGE_LENGTH];

/// Box and gable at both noise levels (without noise, every kind is checked below).
#[test]
fn box_and_gable_planes_and_adjacency_are_recovered_with_noise() {
    check_all(&KINDS[..2], &[0, 1, 2, 3], &NOISES[1..]);
}

/// Every kind without noise. (A dormer's top lies within the distance
/// threshold of its roof, which takes it whole as it grows, and two roofs
/// take an l-hip's hip end between them; splitting gives them back.)
#[test]
fn every_kind_without_noise_planes_and_adjacency_are_recovered() {
    check_all(&KINDS, &[0, 1, 2, 3], &[0.0]);
}

/// The cases of issue 19's acceptance that fail today, as (kind, seed, σ
/// as a share of the edge length), measured 2026-12-24; the causes are in
/// docs/segmentation-notebook.md. Issue 19 is open until this is empty.
const ISSUE_19_OPEN: [(Kind, u64, f64); 18] = [
    (Kind::Hip, 1, 0.5),
    (Kind::Hip, 2, 0.5),
    (Kind::LHip, 0, 0.25),
    (Kind::LHip, 0, 0.5),
    (Kind::LHip, 1, 0.25),
    (Kind::LHip, 2, 0.25),
    (Kind::LHip, 2, 0.5),
    (Kind::LHip, 3, 0.5),
    (Kind::TGable, 0, 0.5),
    (Kind::TGable, 1, 0.25),
    (Kind::TGable, 1, 0.5),
    (Kind::TGable, 2, 0.5),
    (Kind::ChimneyDormer, 1, 0.25),
    (Kind::ChimneyDormer, 2, 0.25),
    (Kind::ChimneyDormer, 3, 0.25),
    (Kind::Twin, 0, 0.25),
    (Kind::Twin, 2, 0.25),
    (Kind::Twin, 2, 0.5),
];

/// The rest of the issue's acceptance: the six other kinds at both noise
/// levels, seeds 0–3 (with the two tests above, all 96 cases). Every case
/// passes but those of [`ISSUE_19_OPEN`], and those still fail: a new
/// failure fails the test, and so does an open case that now passes (then
/// take it off the list).
#[test]
fn every_other_kind_with_noise_passes_but_issue_19s_open_cases() {
    let kinds = &KINDS[2..];
    let failures = failures(kinds, &[0, 1, 2, 3], &NOISES[1..]);
    let open: BTreeSet<String> = ISSUE_19_OPEN
        .iter()
        .map(|&(kind, seed, share)| format!("{kind} seed {seed} noise {}", share * EDGE_LENGTH))
        .collect();
    let new: Vec<&String> = failures
        .iter()
        .filter(|(case, _)| !open.contains(*case))
        .map(|(_, message)| message)
        .collect();
    assert!(
        new.is_empty(),
        "{} new failures:\n{}",
        new.len(),
        new.iter()
            .map(|m| m.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
    let mended: Vec<&String> = open.iter().filter(|c| !failures.contains_key(*c)).collect();
    assert!(
        mended.is_empty(),
        "open cases that now pass (take them off ISSUE_19_OPEN): {mended:?}"
    );
}

/// Planarity bits, face labels and graph edges (endpoints, length bits).
type Fingerprint = (Vec<u64>, Vec<u32>, Vec<(usize, usize, u64)>);

/// Everything the stages return, as comparable values.
fn fingerprint(a: &Analysis) -> Fingerprint {
    let planarity = a.planarity.vertex.iter().map(|p| p.to_bits()).collect();
    let labels = a.segmentation.face_region.iter().map(|r| r.0).collect();
    let g = &a.structure.graph;
    let edges = g
        .edge_indices()
        .map(|e| {
            let (x, y) = g.edge_endpoints(e).unwrap();
            (x.index(), y.index(), g[e].to_bits())
        })
        .collect();
    (planarity, labels, edges)
}

#[test]
fn results_are_identical_for_one_and_two_threads() {
    let s = building(Kind::LHip, 5, 0.2);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| analyse(&s.mesh, &Params::default().analysis()).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(fingerprint(&one), fingerprint(&two));
    let planes = |a: &Analysis| {
        a.structure
            .regions()
            .map(|r| (r.plane.normal.map(f64::to_bits), r.plane.offset.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(planes(&one), planes(&two));
}

#[test]
fn the_input_mesh_is_not_modified() {
    let s = building(Kind::Hip, 2, 0.1);
    let before = s.mesh.clone();
    analyse(&s.mesh, &Params::default().analysis()).unwrap();
    assert_eq!(s.mesh, before);
}

#[test]
fn easy3d_building_gives_a_plausible_structure() {
    let Some(path) = crate::common::shared_data("real/easy3d-building.off") else {
        return;
    };
    let mesh = structura::mesh::load(&path).unwrap().cleaned.mesh;
    let a = analyse(&mesh, &Params::default().analysis()).unwrap();
    a.segmentation.sanity_check(&mesh).unwrap();
    a.structure.sanity_check().unwrap();
    let important = a.structure.graph.node_count();
    println!(
        "easy3d-building: {} grown, {} regions, {} important, {} graph edges",
        a.segmentation.grown_count,
        a.segmentation.regions.len(),
        important,
        a.structure.graph.edge_count()
    );
    // The building has a flat roof with several levels, about a dozen
    // facades and a ground cut: at 1 % of 4,095 m² (41 m²) between 8 and 40
    // planes are plausible; every node should touch another.
    assert!(
        (8..=40).contains(&important),
        "{important} important regions"
    );
    let g = &a.structure.graph;
    assert!(g.node_indices().all(|n| g.neighbors(n).next().is_some()));
}

/// The angle between the true normal and the plane fitted (PCA) to
/// exactly the true patch's vertices: the error no segmentation can beat
/// at this noise, printed beside a failing angle.
fn oracle_angle(s: &Synthetic, p: &Patches, patch: usize) -> f64 {
    let vertices: BTreeSet<usize> = (0..s.mesh.face_count())
        .filter(|&f| p.of_face[f] == patch)
        .flat_map(|f| s.mesh.triangles[f].map(|v| v.index()))
        .collect();
    let normal = s.model.planes[p.plane[patch]].normal;
    common::oracle_angle(vertices.iter().map(|&v| s.mesh.positions[v]), normal).to_degrees()
}
