//! Synthetic buildings: closedness, accuracy against the true model,
//! determinism and perturbations, for every procedural kind.

use structura::mesh::{HygieneCounts, MeshReport, Point3, TriangleMesh};
use structura::synth::{Kind, Semantic, SynthParams, Synthetic, generate};

fn params(kind: Kind, seed: u64) -> SynthParams {
    SynthParams {
        kind,
        seed,
        ..SynthParams::default()
    }
}

fn report(mesh: &TriangleMesh) -> MeshReport {
    MeshReport::new(mesh, &HygieneCounts::default())
}

fn sub(a: Point3, b: Point3) -> Point3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: Point3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Largest distance of a triangle's corner from its true plane, relative to the model size.
fn plane_error(s: &Synthetic) -> f64 {
    let size = s.model.size();
    s.mesh
        .triangles
        .iter()
        .zip(&s.triangle_planes)
        .flat_map(|(t, p)| {
            t.map(|v| s.model.planes[p.index()].distance(s.mesh.positions[v.index()]))
        })
        .map(|d| d.abs() / size)
        .fold(0.0, f64::max)
}

fn min_angle_degrees(mesh: &TriangleMesh) -> f64 {
    let mut least = 180.0f64;
    for t in &mesh.triangles {
        let p = t.map(|v| mesh.positions[v.index()]);
        for i in 0..3 {
            let (a, b) = (sub(p[(i + 1) % 3], p[i]), sub(p[(i + 2) % 3], p[i]));
            let cos = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (norm(a) * norm(b));
            least = least.min(cos.clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    least
}

#[test]
fn every_kind_is_closed_two_manifold_and_outward() {
    for kind in Kind::ALL {
        for seed in [0, 1, 2] {
            let s = generate(&params(kind, seed)).unwrap_or_else(|e| panic!("{kind}: {e}"));
            let r = report(&s.mesh);
            assert!(
                r.watertight && r.manifold && r.consistently_oriented,
                "{kind} {seed}: {r}"
            );
            let expected_components = if kind == Kind::Pair { 2 } else { 1 };
            assert_eq!(r.components, expected_components, "{kind}");
            assert_eq!(r.genus, Some(0), "{kind}");
            let volume = r.volume.unwrap();
            assert!(
                (volume - s.model.volume()).abs() < 1e-9 * volume,
                "{kind}: {volume}"
            );
        }
    }
}

#[test]
fn before_noise_vertices_lie_on_their_true_planes_and_areas_agree() {
    for kind in Kind::ALL {
        for seed in [3, 4] {
            let s = generate(&params(kind, seed)).unwrap();
            let err = plane_error(&s);
            assert!(err < 1e-9, "{kind} {seed}: {err}");
            let (area, truth) = (report(&s.mesh).surface_area, s.model.area());
            assert!(
                (area - truth).abs() < 1e-9 * truth,
                "{kind}: {area} vs {truth}"
            );
        }
    }
}

#[test]
fn triangles_are_well_shaped_and_near_the_target_length() {
    for kind in Kind::ALL {
        let s = generate(&params(kind, 5)).unwrap();
        let angle = min_angle_degrees(&s.mesh);
        assert!(angle > 10.0, "{kind}: smallest angle {angle}°");
        let r = report(&s.mesh);
        assert!(
            r.mean_edge_length > 0.3 && r.mean_edge_length < 0.6,
            "{kind}: {}",
            r.mean_edge_length
        );
    }
}
