//! Near-concurrent corners made exact (`structura::planes::corners`, on by
//! default): where four planes meet, the model has one vertex, as the true
//! model does, at the origin and at national-grid coordinates, noise-free
//! and noisy.

use structura::pipeline::params::Params;
use structura::pipeline::simplify::simplify;
use structura::synth::{Kind, SynthParams, generate};

/// Kinds whose corners join four planes (hip roofs' eaves), all of whose
/// planes the segmentation recovers.
const FOUR_PLANE_KINDS: [Kind; 4] = [Kind::Hip, Kind::LHip, Kind::THip, Kind::Pair];

/// The model's distinct vertices and its shortest polygon edge.
fn vertices_and_shortest_edge(result: &structura::pipeline::simplify::Simplified) -> (usize, f64) {
    let mesh = result.assembled.polygon_mesh(&result.scaffold);
    let mut shortest = f64::INFINITY;
    for f in 0..mesh.offsets.len() - 1 {
        let ring = &mesh.indices[mesh.offsets[f]..mesh.offsets[f + 1]];
        for k in 0..ring.len() {
            let (p, q) = (
                mesh.positions[ring[k].index()],
                mesh.positions[ring[(k + 1) % ring.len()].index()],
            );
            let d = (0..3).map(|i| (p[i] - q[i]).powi(2)).sum::<f64>().sqrt();
            shortest = shortest.min(d);
        }
    }
    (mesh.positions.len(), shortest)
}

fn check(kind: Kind, seed: u64, noise: f64, translate: [f64; 3]) -> Result<(), String> {
    let params = SynthParams {
        kind,
        seed,
        noise,
        translate,
        ..SynthParams::default()
    };
    let house = generate(&params).unwrap();
    let truth = house.model.vertices.len();
    let result = simplify(&house.mesh, &Params::default()).map_err(|e| e.to_string())?;
    let (vertices, shortest) = vertices_and_shortest_edge(&result);
    let diagonal = house.model.size();
    let case = format!("{kind} seed {seed} noise {noise} at {translate:?}");
    if vertices != truth {
        return Err(format!(
            "{case}: {vertices} vertices, the truth {truth} ({:?})",
            result.corners
        ));
    }
    if shortest < 1e-6 * diagonal {
        return Err(format!("{case}: an edge of {shortest:e}"));
    }
    if result.corners.merged == 0 {
        return Err(format!("{case}: no corner merged ({:?})", result.corners));
    }
    Ok(())
}

#[test]
fn four_plane_corners_are_one_vertex_noise_free_at_the_origin_and_far_from_it() {
    let mut failures = Vec::new();
    for kind in FOUR_PLANE_KINDS {
        for seed in 1..=3 {
            for translate in [[0.0; 3], [500_000.0, 5_800_000.0, 10.0]] {
                if let Err(e) = check(kind, seed, 0.0, translate) {
                    failures.push(e);
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn four_plane_corners_are_one_vertex_with_noise() {
    let mut failures = Vec::new();
    for kind in FOUR_PLANE_KINDS {
        for seed in 1..=3 {
            if let Err(e) = check(kind, seed, 0.05, [0.0; 3]) {
                failures.push(e);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn without_corner_merging_the_corners_split() {
    // The defect the stage removes, so that the tests above can fail.
    let house = generate(&SynthParams {
        kind: Kind::Hip,
        seed: 3,
        ..SynthParams::default()
    })
    .unwrap();
    let mut params = Params::default();
    params.corners.tolerance = structura::pipeline::params::Distance::Absolute(0.0);
    let result = simplify(&house.mesh, &params).unwrap();
    let (vertices, shortest) = vertices_and_shortest_edge(&result);
    assert!(vertices > house.model.vertices.len(), "{vertices}");
    assert!(shortest < 1e-6, "{shortest}");
}
