//! `simplify` end to end on generator buildings: every kind, closed and
//! with an open bottom, without noise and with σ = 0.3 × the mean edge
//! length, gives a certified model; but in the cases issue 19 leaves open,
//! the model's planes correspond one to one to the true planes
//! of at least 1 % of the area (2 % at the higher noise), normals within
//! max(3°, 1.5 × the best possible fit's angle) (issue 19's decisions).

use crate::common;

use std::collections::BTreeSet;

use structura::mesh::{HygieneCounts, MeshReport};
use structura::pipeline::params::Params;
use structura::pipeline::simplify::{Simplified, simplify};
use structura::synth::{Kind, SynthParams, Synthetic, generate};

/// The cases whose models' planes do not correspond one to one to the
/// true planes today, as (kind, σ as a share of the edge length, open
/// bottom), measured 2026-12-24: t-hip tilts a plane and parapet loses its
/// top at σ = 0.3 × the edge length (docs/segmentation-notebook.md).
/// Issue 19 is open until this is empty.
const ISSUE_19_OPEN: [(Kind, f64, bool); 4] = [
    (Kind::THip, 0.3, false),
    (Kind::THip, 0.3, true),
    (Kind::Parapet, 0.3, false),
    (Kind::Parapet, 0.3, true),
];

/// The generator's edge length in every case.
const EDGE_LENGTH: f64 = 0.5;

/// A true plane (equal equations merged: the aligned walls of a `pair`) and
/// the mesh's area on it.
struct TruePlane {
    normal: [f64; 3],
    /// `normal · x = offset` on the plane.
    offset: f64,
    area: f64,
    /// The angle (radians) between the normal and the least-squares plane
    /// of exactly the noisy mesh's vertices on it: the best any fit can do.
    oracle: f64,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn true_planes(house: &Synthetic) -> Vec<TruePlane> {
    let (lo, hi) = house.model.bounds();
    let size = dot(
        [0, 1, 2].map(|i| hi[i] - lo[i]),
        [0, 1, 2].map(|i| hi[i] - lo[i]),
    )
    .sqrt();
    let mut planes: Vec<TruePlane> = Vec::new();
    let class: Vec<usize> = house
        .model
        .planes
        .iter()
        .map(|p| {
            let same = planes.iter().position(|q| {
                dot(q.normal, p.normal) > 1.0 - 1e-12 && (q.offset - p.offset).abs() <= 1e-9 * size
            });
            same.unwrap_or_else(|| {
                planes.push(TruePlane {
                    normal: p.normal,
                    offset: p.offset,
                    area: 0.0,
                    oracle: 0.0,
                });
                planes.len() - 1
            })
        })
        .collect();
    let mut vertices: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); planes.len()];
    for (t, plane) in house.triangle_planes.iter().enumerate() {
        let c = class[plane.index()];
        planes[c].area += house.mesh.face_area(structura::mesh::FaceId(t as u32));
        vertices[c].extend(house.mesh.triangles[t].map(|v| v.index()));
    }
    for (plane, on) in planes.iter_mut().zip(&vertices) {
        plane.oracle =
            common::oracle_angle(on.iter().map(|&v| house.mesh.positions[v]), plane.normal);
    }
    planes
}

/// Checks that the model's planes (the added ground plane aside: it is
/// placed at the lowest vertex, not fitted) correspond one to one to the
/// true planes of at least `least` of the mesh's area: each such true
/// plane is the nearest true plane of exactly one model plane, and every
/// model plane lies on a true plane (normal within max(3°, 1.5 × the true
/// plane's oracle angle), issue 19's decision 1; the centroid of its
/// polygons' vertices within `tolerance`).
fn planes_correspond(
    house: &Synthetic,
    result: &Simplified,
    tolerance: f64,
    least: f64,
) -> Result<(), String> {
    let truth = true_planes(house);
    let total: f64 = truth.iter().map(|t| t.area).sum();
    let mut matched = vec![0; truth.len()];
    for m in structura::tools::bench::lod2::model_planes(result) {
        let (p, normal, centroid) = (m.index, m.normal, m.centroid);
        let best = truth
            .iter()
            .enumerate()
            .filter(|(_, t)| {
                let angle = 3f64.to_radians().max(1.5 * t.oracle);
                dot(normal, t.normal).abs() >= angle.cos()
                    && (dot(t.normal, centroid) - t.offset).abs() <= tolerance
            })
            .max_by(|a, b| {
                dot(normal, a.1.normal)
                    .abs()
                    .total_cmp(&dot(normal, b.1.normal).abs())
            });
        match best {
            Some((t, _)) => matched[t] += 1,
            None => {
                return Err(format!(
                    "model plane {p} (normal {normal:.3?}, at {centroid:.2?}) is no true plane"
                ));
            }
        }
    }
    for (t, plane) in truth.iter().enumerate() {
        if plane.area >= least * total && matched[t] != 1 {
            return Err(format!(
                "true plane {:.3?} · x = {:.3} ({:.1} % of the area) is the plane of {} model planes",
                plane.normal,
                plane.offset,
                100.0 * plane.area / total,
                matched[t]
            ));
        }
    }
    Ok(())
}

/// Simplifies every kind, closed and open, without noise and with
/// σ = 0.3 × the edge length; returns the failures of certification and
/// volume, and those of the plane correspondence, each with its case
/// ("kind noise N open B").
fn simplify_every_case() -> (Vec<String>, Vec<(String, String)>) {
    let edge_length = EDGE_LENGTH;
    let mut failures = Vec::new();
    let mut planes = Vec::new();
    for kind in Kind::ALL {
        for noise in [0.0, 0.3 * edge_length] {
            for open_bottom in [false, true] {
                let params = SynthParams {
                    kind,
                    seed: 3,
                    edge_length,
                    noise,
                    open_bottom,
                    ..SynthParams::default()
                };
                let house = generate(&params).unwrap();
                let case = format!("{kind} noise {noise} open {open_bottom}");
                match simplify(&house.mesh, &Params::default()) {
                    Ok(result) if result.certificate.is_valid() => {
                        let tolerance = (2.0 * noise).max(0.01 * edge_length);
                        // Issue 19, decision 2: planes under 2 % of the area
                        // are required only at σ ≤ ¼ of the edge length.
                        let least = if noise <= 0.25 * edge_length {
                            0.01
                        } else {
                            0.02
                        };
                        if let Err(e) = planes_correspond(&house, &result, tolerance, least) {
                            planes.push((case.clone(), format!("{case}: {e}")));
                        }
                        assert_eq!(
                            result.ground_added, open_bottom,
                            "{case}: a ground plane is added exactly for open meshes"
                        );
                        let volume = MeshReport::new(&result.mesh, &HygieneCounts::default())
                            .volume
                            .unwrap();
                        let truth = house.model.volume();
                        // Details may be simplified away; the bulk must be there.
                        let bound = 0.1;
                        if (volume - truth).abs() > bound * truth {
                            failures.push(format!("{case}: volume {volume:.1} vs {truth:.1}"));
                        }
                    }
                    Ok(result) => {
                        failures.push(format!("{case}: not certified: {:?}", result.certificate))
                    }
                    Err(e) => failures.push(format!("{case}: {e}")),
                }
            }
        }
    }
    (failures, planes)
}

/// Every case gives a certified model with the bulk of the true volume,
/// and its model's planes correspond one to one to the true planes but in
/// the cases of [`ISSUE_19_OPEN`], which still do not: a new mismatch
/// fails the test, and so does an open case that now matches (then take
/// it off the list).
#[test]
fn every_kind_closed_or_open_with_or_without_noise_gives_a_certified_model() {
    let (failures, planes) = simplify_every_case();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let open: BTreeSet<String> = ISSUE_19_OPEN
        .iter()
        .map(|&(kind, share, open_bottom)| {
            format!("{kind} noise {} open {open_bottom}", share * EDGE_LENGTH)
        })
        .collect();
    let new: Vec<&String> = planes
        .iter()
        .filter(|(case, _)| !open.contains(case))
        .map(|(_, e)| e)
        .collect();
    assert!(new.is_empty(), "{new:#?}");
    let mended: Vec<&String> = open
        .iter()
        .filter(|case| !planes.iter().any(|(c, _)| c == *case))
        .collect();
    assert!(
        mended.is_empty(),
        "open cases that now match (take them off ISSUE_19_OPEN): {mended:?}"
    );
}

#[test]
fn a_coarse_clean_mesh_gives_its_planes() {
    // fixtures/gable-house.obj: a gable house of 16 large triangles (as
    // exported from CAD). Every vertex's k-ring is the whole mesh, so
    // growing makes one region; splitting finds the seven planes in it.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/gable-house.obj");
    let mesh = structura::mesh::load(&path).unwrap().cleaned.mesh;
    let result = simplify(&mesh, &Params::default()).unwrap();
    assert!(result.certificate.is_valid(), "{:?}", result.certificate);
    assert_eq!(result.analysis.segmentation.grown_count, 1);
    assert_eq!(result.analysis.structure.planes.len(), 7);
    assert_eq!(result.assembled.polygons.len(), 7);
    let volume = |m| {
        MeshReport::new(m, &HygieneCounts::default())
            .volume
            .unwrap()
    };
    let (got, truth) = (volume(&result.mesh), volume(&mesh));
    assert!(
        (got - truth).abs() < 1e-6 * truth,
        "volume {got} vs {truth}"
    );
}

#[test]
fn no_model_errors_carry_what_was_found() {
    // Complexity alone: choosing nothing is optimal, so there is no model.
    let house = generate(&SynthParams {
        kind: Kind::Gable,
        seed: 1,
        ..SynthParams::default()
    })
    .unwrap();
    let mut params = Params::default();
    params.selection.lambda_fitting = 0.0;
    params.selection.lambda_coverage = 0.0;
    match simplify(&house.mesh, &params) {
        Err(structura::Error::NoModel(found)) => {
            assert!(matches!(
                found.cause,
                structura::selection::SelectionError::Empty { .. }
            ));
            assert_eq!(found.planes, 7);
            assert_eq!(found.plane_equations.len(), 7);
            assert!(found.candidates > 7 && found.edges > 0);
            assert_eq!(found.fan_sizes.iter().sum::<usize>(), found.edges);
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("a model without fitting or coverage terms"),
    }
}

/// An open-bottom gable house standing in a flat sheet of terrain (a
/// separate grid at its base height, 6 m wide around it, with a hole at the
/// footprint and a rim 3 m lower), as MVS meshes of a city come.
fn house_in_terrain() -> (structura::mesh::TriangleMesh, f64, f64) {
    let house = generate(&SynthParams {
        kind: Kind::Gable,
        seed: 1,
        open_bottom: true,
        dimensions: Some(structura::synth::Dimensions {
            length: 10.0,
            width: 6.0,
            eave: 4.0,
            ridge: 6.0,
        }),
        ..SynthParams::default()
    })
    .unwrap();
    let mut mesh = house.mesh;
    let (min, max) = bounds(&mesh.positions);
    let (z, h) = (min[2], 0.5);
    let (x0, y0) = (min[0] - 6.0, min[1] - 6.0);
    let (nx, ny) = (
        ((max[0] - x0 + 6.0) / h) as usize,
        ((max[1] - y0 + 6.0) / h) as usize,
    );
    let base = mesh.positions.len() as u32;
    for j in 0..=ny {
        for i in 0..=nx {
            // The outer rim drops 3 m, an embankment below the base.
            let rim = i == 0 || j == 0 || i == nx || j == ny;
            let dip = if rim { 3.0 } else { 0.0 };
            mesh.positions
                .push([x0 + i as f64 * h, y0 + j as f64 * h, z - dip]);
        }
    }
    let v = |i: usize, j: usize| structura::mesh::VertexId(base + (j * (nx + 1) + i) as u32);
    for j in 0..ny {
        for i in 0..nx {
            let (cx, cy) = (x0 + (i as f64 + 0.5) * h, y0 + (j as f64 + 0.5) * h);
            let inside =
                (min[0] - h..=max[0] + h).contains(&cx) && (min[1] - h..=max[1] + h).contains(&cy);
            if !inside {
                mesh.triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
                mesh.triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
            }
        }
    }
    (mesh, z, house.model.volume())
}

#[test]
fn the_default_ground_models_the_house_without_the_terrain() {
    let (mesh, base, volume) = house_in_terrain();
    let result = simplify(&mesh, &Params::default()).unwrap();
    assert!(result.certificate.is_valid(), "{:?}", result.certificate);
    let terrain = result.terrain.as_ref().expect("the sheet is the terrain");
    assert!((terrain.height - base).abs() < 1e-9, "{}", terrain.height);
    assert!(result.ground_added);
    let report = MeshReport::new(&result.mesh, &HygieneCounts::default());
    assert_eq!(report.per_component.len(), 1);
    let v = report.volume.unwrap();
    assert!(
        (v - volume).abs() < 0.05 * volume,
        "volume {v:.1} vs {volume:.1}"
    );
    // Nothing of the terrain is modelled: the model stays on the 10 × 6 footprint.
    let (min, max) = bounds(&result.mesh.positions);
    assert!(
        max[0] - min[0] < 10.5 && max[1] - min[1] < 6.5,
        "{min:?} {max:?}"
    );
    // At the lowest vertex the model encloses the terrain down to its rim.
    let lowest = Params {
        ground: structura::pipeline::params::Ground::Lowest,
        ..Params::default()
    };
    let result = simplify(&mesh, &lowest).unwrap();
    assert!(result.terrain.is_none());
    let v = MeshReport::new(&result.mesh, &HygieneCounts::default())
        .volume
        .unwrap();
    assert!(v > 2.0 * volume, "volume {v:.1} vs {volume:.1}");
}

fn bounds(points: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    points.iter().fold(
        ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
        |(lo, hi), p| {
            (
                [0, 1, 2].map(|i| lo[i].min(p[i])),
                [0, 1, 2].map(|i| hi[i].max(p[i])),
            )
        },
    )
}
