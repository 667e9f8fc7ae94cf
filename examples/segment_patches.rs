//! Shows how segmentation treats each true plane of a generator building:
//! which regions hold its faces (after growing and at the end), how far
//! their planes are off, and how far a plane fitted to only the true faces
//! each region holds would be off. Used to study the failures of the
//! acceptance tests (`tests/segment.rs`, `tests/simplify.rs`):
//!
//! ```sh
//! cargo run --release --example segment_patches -- t-gable 1 0.25
//! cargo run --release --example segment_patches -- l-hip 2 0.125 0.5
//! ```
//!
//! Arguments: kind, seed, noise σ and the edge length (0.5 m, as the
//! acceptance tests use, when left out), all in metres.

use std::collections::{BTreeMap, BTreeSet};
use std::process::ExitCode;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use structura::analysis::segment::RegionId;
use structura::analysis::structure::analyse;
use structura::mesh::{FaceId, Point3};
use structura::pipeline::params::Params;
use structura::synth::{Kind, SynthParams, Synthetic, generate};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("segment_patches: {e}");
            eprintln!("usage: segment_patches KIND SEED NOISE [EDGE_LENGTH]");
            ExitCode::from(2)
        }
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let [kind, seed, noise, rest @ ..] = args else {
        return Err("expected at least three arguments".into());
    };
    let kind: Kind = kind.parse().map_err(|e| format!("kind {kind}: {e}"))?;
    let seed: u64 = seed.parse().map_err(|e| format!("seed {seed}: {e}"))?;
    let noise: f64 = noise.parse().map_err(|e| format!("noise {noise}: {e}"))?;
    let edge_length: f64 = match rest {
        [] => 0.5,
        [e] => e.parse().map_err(|err| format!("edge length {e}: {err}"))?,
        _ => return Err("expected at most four arguments".into()),
    };
    let s = generate(&SynthParams {
        kind,
        seed,
        noise,
        edge_length,
        ..SynthParams::default()
    })
    .map_err(|e| e.to_string())?;
    let a = analyse(&s.mesh, &Params::default().analysis()).map_err(|e| e.to_string())?;
    let segmentation = &a.segmentation;
    let area = |f: usize| s.mesh.face_area(FaceId(f as u32));
    let total: f64 = (0..s.mesh.face_count()).map(area).sum();
    println!(
        "{kind} seed {seed} noise {noise} edge {edge_length}: {} faces, {} grown, {} regions, {} important",
        s.mesh.face_count(),
        segmentation.grown_count,
        segmentation.regions.len(),
        a.structure.graph.node_count()
    );
    let held = |labels: &[RegionId]| {
        let mut by_plane: BTreeMap<usize, BTreeMap<u32, f64>> = BTreeMap::new();
        for (f, r) in labels.iter().enumerate() {
            let plane = s.triangle_planes[f].index();
            *by_plane.entry(plane).or_default().entry(r.0).or_default() += area(f);
        }
        by_plane
    };
    let (now, grown) = (
        held(&segmentation.face_region),
        held(&segmentation.grown_face_region),
    );
    for (&plane, regions) in &now {
        let truth = &s.model.planes[plane];
        let plane_area: f64 = regions.values().sum();
        println!(
            "true plane {plane} ({:?}, normal {:.3?}): {:.2} % of the area",
            truth.semantic,
            truth.normal,
            100.0 * plane_area / total
        );
        for (r, share) in largest(regions, 4) {
            let region = &segmentation.regions[r as usize];
            let own: Vec<usize> = region
                .faces
                .iter()
                .map(|f| f.index())
                .filter(|&f| s.triangle_planes[f].index() == plane)
                .collect();
            println!(
                "  region {r}: {:.1} % of the plane; region {:.2} % of the area; normal {:.2}° off (its faces on this plane alone: {:.2}°)",
                100.0 * share / plane_area,
                100.0 * region.area / total,
                angle(region.plane.normal, truth.normal),
                fit_angle(&s, &own, truth.normal)
            );
        }
        let after_growing: Vec<String> = largest(&grown[&plane], 4)
            .into_iter()
            .map(|(r, share)| format!("{r}: {:.0} %", 100.0 * share / plane_area))
            .collect();
        println!("  after growing: {}", after_growing.join(", "));
    }
    Ok(())
}

/// The `n` regions holding the largest areas, largest first.
fn largest(regions: &BTreeMap<u32, f64>, n: usize) -> Vec<(u32, f64)> {
    let mut sorted: Vec<(u32, f64)> = regions.iter().map(|(&r, &a)| (r, a)).collect();
    sorted.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    sorted.truncate(n);
    sorted
}

/// The angle between two unit normals, in degrees, regardless of orientation.
fn angle(a: Point3, b: Point3) -> f64 {
    let cos: f64 = (0..3).map(|i| a[i] * b[i]).sum();
    cos.abs().min(1.0).acos().to_degrees()
}

/// The angle between `truth` and the plane fitted (PCA) to the distinct
/// vertices of `faces`; NaN for fewer than three.
fn fit_angle(s: &Synthetic, faces: &[usize], truth: Point3) -> f64 {
    let vertices: BTreeSet<usize> = faces
        .iter()
        .flat_map(|&f| s.mesh.triangles[f].map(|v| v.index()))
        .collect();
    if vertices.len() < 3 {
        return f64::NAN;
    }
    let points: Vec<Vector3<f64>> = vertices
        .iter()
        .map(|&v| Vector3::from(s.mesh.positions[v]))
        .collect();
    let centroid = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    let scatter: Matrix3<f64> = points
        .iter()
        .map(|q| (q - centroid) * (q - centroid).transpose())
        .sum();
    let eigen = SymmetricEigen::new(scatter);
    let normal = eigen.eigenvectors.column(eigen.eigenvalues.imin());
    angle([normal[0], normal[1], normal[2]], truth)
}
