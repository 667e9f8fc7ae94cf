//! The meshes in fixtures/ are built here; this test fails when the files
//! differ from what the code builds. `make fixtures` (STRUCTURA_BLESS=1)
//! rewrites them.

use std::path::{Path, PathBuf};

use structura::mesh::{self, MeshReport, PolygonMesh, VertexId};

fn polygons(positions: &[[f64; 3]], faces: &[&[u32]]) -> PolygonMesh {
    let mut mesh = PolygonMesh {
        positions: positions.to_vec(),
        ..PolygonMesh::default()
    };
    for f in faces {
        mesh.push_face(f.iter().copied().map(VertexId));
    }
    mesh
}

/// The unit cube [0, 1]³, twelve outward triangles.
fn unit_cube() -> PolygonMesh {
    let p: Vec<[f64; 3]> = (0..8)
        .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64])
        .collect();
    let triangles: Vec<[u32; 3]> = structura::mesh::CUBE_QUADS
        .iter()
        .map(|q| q.map(|i| i as u32))
        .flat_map(|[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    polygons(&p, &triangles.iter().map(|t| &t[..]).collect::<Vec<_>>())
}

/// A gable house: 10 × 6 m footprint, eaves at 3 m, ridge at 5 m along x;
/// seven outward polygons (floor, four walls of which two pentagons, two roof planes).
fn gable_house() -> PolygonMesh {
    let p = [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [10.0, 6.0, 0.0],
        [0.0, 6.0, 0.0],
        [0.0, 0.0, 3.0],
        [10.0, 0.0, 3.0],
        [10.0, 6.0, 3.0],
        [0.0, 6.0, 3.0],
        [0.0, 3.0, 5.0],
        [10.0, 3.0, 5.0],
    ];
    let faces: [&[u32]; 7] = [
        &[0, 3, 2, 1],
        &[0, 1, 5, 4],
        &[2, 3, 7, 6],
        &[3, 0, 4, 8, 7],
        &[1, 2, 6, 9, 5],
        &[4, 5, 9, 8],
        &[6, 7, 8, 9],
    ];
    polygons(&p, &faces)
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

fn check_or_bless(name: &str, mesh: &PolygonMesh) {
    let path = fixture(name);
    if std::env::var_os("STRUCTURA_BLESS").is_some() {
        mesh::write_mesh(&path, mesh).unwrap();
    }
    let (_, stored) =
        mesh::read_mesh(&path).unwrap_or_else(|e| panic!("{e} (run `make fixtures`)"));
    assert_eq!(
        &stored, mesh,
        "{name} differs from the code that builds it (run `make fixtures`)"
    );
}

/// A dense, noisy gable house with an open bottom, as an MVS mesh would be:
/// what `make demo` simplifies.
fn noisy_gable() -> PolygonMesh {
    use structura::synth::{Kind, SynthParams, generate};
    let params = SynthParams {
        kind: Kind::Gable,
        seed: 1,
        edge_length: 0.6,
        noise: 0.02,
        open_bottom: true,
        ..SynthParams::default()
    };
    PolygonMesh::from_triangles(&generate(&params).unwrap().mesh)
}

#[test]
fn fixtures_match_the_code_that_builds_them() {
    check_or_bless("unit-cube.off", &unit_cube());
    check_or_bless("gable-house.obj", &gable_house());
    check_or_bless("noisy-gable.off", &noisy_gable());
}

#[test]
fn fixtures_are_closed_outward_solids_of_known_volume() {
    for (mesh, volume, area) in [
        (unit_cube(), 1.0, 6.0),
        (
            gable_house(),
            240.0,
            60.0 + 2.0 * 30.0 + 2.0 * 24.0 + 2.0 * 10.0 * 13f64.sqrt(),
        ),
    ] {
        let cleaned = mesh::clean(&mesh).unwrap();
        let r = MeshReport::new(&cleaned.mesh, &cleaned.counts);
        assert!(r.watertight && r.manifold && r.consistently_oriented);
        assert_eq!(
            (r.euler_characteristic, r.genus, r.components),
            (2, Some(0), 1)
        );
        assert!((r.volume.unwrap() - volume).abs() < 1e-9, "{:?}", r.volume);
        assert!((r.surface_area - area).abs() < 1e-9, "{}", r.surface_area);
    }
}

#[test]
fn fixtures_stay_small() {
    let total: u64 = std::fs::read_dir(fixture(""))
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum();
    assert!(total < 1 << 20, "fixtures/ holds {total} bytes");
}
