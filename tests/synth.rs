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

#[test]
fn same_seed_gives_identical_bytes_and_other_seeds_differ() {
    let dir = tempfile::tempdir().unwrap();
    let write = |seed: u64, name: &str| {
        let p = SynthParams {
            noise: 0.05,
            bumps: 3,
            holes: 0.05,
            random_rotation: true,
            ..params(Kind::THip, seed)
        };
        let s = generate(&p).unwrap();
        let path = dir.path().join(name);
        structura::mesh::write_mesh(
            &path,
            &structura::mesh::PolygonMesh::from_triangles(&s.mesh),
        )
        .unwrap();
        let truth = dir.path().join(format!("{name}.json"));
        structura::synth::write_truth(&truth, &s).unwrap();
        (std::fs::read(path).unwrap(), std::fs::read(truth).unwrap())
    };
    let (a, b, c) = (write(11, "a.off"), write(11, "b.off"), write(12, "c.off"));
    assert_eq!(a, b);
    assert_ne!(a.0, c.0);
    assert_ne!(a.1, c.1);
    // In parallel threads too.
    let threaded: Vec<Vec<u8>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2)
            .map(|_| {
                scope.spawn(|| {
                    generate(&SynthParams {
                        noise: 0.05,
                        ..params(Kind::THip, 11)
                    })
                    .unwrap()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| format!("{:?}", h.join().unwrap().mesh.positions).into_bytes())
            .collect()
    });
    assert_eq!(threaded[0], threaded[1]);
}

#[test]
fn noise_has_the_requested_deviation_along_the_normal() {
    let sigma = 0.05;
    let clean = generate(&params(Kind::Box, 9)).unwrap();
    let noisy = generate(&SynthParams {
        noise: sigma,
        ..params(Kind::Box, 9)
    })
    .unwrap();
    assert_eq!(clean.mesh.triangles, noisy.mesh.triangles);
    let mut sum2 = [0.0; 3];
    for (p, q) in clean.mesh.positions.iter().zip(&noisy.mesh.positions) {
        for k in 0..3 {
            sum2[k] += (q[k] - p[k]).powi(2);
        }
    }
    let n = clean.mesh.positions.len() as f64;
    // A box's normals are the axes: each axis is a normal direction for some faces, tangential for others.
    for s in sum2 {
        let measured = (s / n).sqrt();
        assert!((measured - sigma).abs() < 0.1 * sigma, "{measured}");
    }
    let err = plane_error(&noisy) * noisy.model.size();
    assert!(err > 2.0 * sigma && err < 6.0 * sigma, "{err}");
}

#[test]
fn open_bottom_leaves_a_boundary_and_no_ground_triangles() {
    for kind in [Kind::Gable, Kind::LHip, Kind::Pair] {
        let s = generate(&SynthParams {
            open_bottom: true,
            ..params(kind, 2)
        })
        .unwrap();
        let r = report(&s.mesh);
        assert!(
            !r.watertight && r.manifold && r.boundary_edges > 0,
            "{kind}"
        );
        assert_eq!(
            r.boundary_loops,
            if kind == Kind::Pair { 2 } else { 1 },
            "{kind}"
        );
        assert!(
            s.triangle_planes
                .iter()
                .all(|p| s.model.planes[p.index()].semantic != Semantic::Ground)
        );
        let ground: f64 = s
            .model
            .planes
            .iter()
            .filter(|p| p.semantic == Semantic::Ground)
            .map(|p| p.area)
            .sum();
        assert!((r.surface_area - (s.model.area() - ground)).abs() < 1e-9 * s.model.area());
    }
}

#[test]
fn holes_remove_about_the_requested_share_and_bumps_leave_the_boundary() {
    let clean = generate(&params(Kind::Hip, 4)).unwrap();
    let holed = generate(&SynthParams {
        holes: 0.1,
        ..params(Kind::Hip, 4)
    })
    .unwrap();
    let (a, b) = (
        report(&clean.mesh).surface_area,
        report(&holed.mesh).surface_area,
    );
    let share = 1.0 - b / a;
    assert!((0.1..0.12).contains(&share), "{share}");
    assert!(report(&holed.mesh).boundary_loops >= 1);
    let bumped = generate(&SynthParams {
        bumps: 4,
        bump_height: 0.2,
        ..params(Kind::Hip, 4)
    })
    .unwrap();
    let r = report(&bumped.mesh);
    assert!(r.watertight && r.manifold);
    let err = plane_error(&bumped) * bumped.model.size();
    assert!(err > 0.05 && err <= 0.2 + 1e-9, "{err}");
}

#[test]
fn large_translations_rotation_and_scale_keep_the_relative_accuracy() {
    for kind in [Kind::ChimneyDormer, Kind::Twin] {
        let base = generate(&params(kind, 6)).unwrap();
        let moved = SynthParams {
            translate: [853_210.25, 4_462_000.5, 12.0],
            rotation_degrees: 37.0,
            scale: 1.5,
            ..params(kind, 6)
        };
        let s = generate(&moved).unwrap();
        assert!(plane_error(&s) < 1e-9, "{kind}: {}", plane_error(&s));
        let r = report(&s.mesh);
        assert!(r.watertight && r.manifold && r.consistently_oriented);
        assert!((s.model.area() - 2.25 * base.model.area()).abs() < 1e-9 * s.model.area());
        assert!((r.surface_area - s.model.area()).abs() < 1e-9 * s.model.area());
        assert!(r.bounding_box.min[0] > 8e5 && r.bounding_box.min[1] > 4e6);
    }
}

#[test]
fn the_true_model_triangulates_into_the_same_closed_shape() {
    for kind in Kind::ALL {
        let s = generate(&params(kind, 8)).unwrap();
        let coarse = structura::synth::triangulate(&s.model).unwrap();
        let r = report(&coarse);
        assert!(r.watertight && r.manifold, "{kind}");
        assert!(
            (r.volume.unwrap() - s.model.volume()).abs() < 1e-9 * s.model.volume(),
            "{kind}"
        );
        assert_eq!(coarse.positions.len(), s.model.vertices.len());
    }
}
