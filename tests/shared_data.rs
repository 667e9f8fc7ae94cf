//! The public meshes of ../shared/data: known figures, defective files, and
//! truncated and garbled variants of every file, none of which may panic.

use crate::common;

use common::Rng;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use structura::mesh::{self, Format, MeshReport, ReadErrorKind, clean, load, read_mesh_bytes};

fn data_dir() -> Option<PathBuf> {
    crate::common::shared_data("")
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

fn all_files(data: &Path) -> Vec<PathBuf> {
    ["real", "bad", "lod2"]
        .iter()
        .flat_map(|sub| files_in(&data.join(sub)))
        .collect()
}

fn report_of(path: &Path) -> MeshReport {
    let loaded = load(path).unwrap_or_else(|e| panic!("{e}"));
    MeshReport::new(&loaded.cleaned.mesh, &loaded.cleaned.counts)
}

#[test]
fn easy3d_building_has_the_known_figures() {
    let Some(data) = data_dir() else { return };
    let r = report_of(&data.join("real/easy3d-building.off"));
    assert_eq!(r.hygiene.stored_vertices, 9_708);
    assert_eq!(r.hygiene.duplicate_vertices_merged, 9);
    assert_eq!(r.vertices, 9_699);
    assert_eq!(r.faces, 19_021);
    assert_eq!(r.edges, 28_766);
    assert_eq!(r.boundary_edges, 469);
    assert_eq!(r.non_manifold_edges, 0);
    assert!(!r.watertight);
    // Edge-connected pieces: one of 19,016 faces and two small ones.
    assert_eq!(r.components, 3);
    let mut sizes: Vec<usize> = r.per_component.iter().map(|c| c.faces).collect();
    sizes.sort();
    assert_eq!(sizes, [2, 3, 19_016]);
    // The bounding box the data README gives: about 69 × 66 × 17.5 m.
    let extent: Vec<f64> = (0..3)
        .map(|i| r.bounding_box.max[i] - r.bounding_box.min[i])
        .collect();
    assert!(
        (extent[0] - 69.1).abs() < 0.1
            && (extent[1] - 66.0).abs() < 0.1
            && (extent[2] - 17.55).abs() < 0.1,
        "{extent:?}"
    );
}

#[test]
fn every_real_mesh_loads() {
    let Some(data) = data_dir() else { return };
    for path in files_in(&data.join("real")) {
        let r = report_of(&path);
        assert!(r.faces > 1000 && r.surface_area > 0.0, "{}", path.display());
    }
    // Easy3D's house: 11,262 stored triangles, many of them repeated or degenerate.
    let house = report_of(&data.join("real/easy3d-house.obj"));
    assert_eq!(house.hygiene.stored_faces, 11_262);
    assert_eq!(
        house.faces
            + house.hygiene.degenerate_triangles_dropped
            + house.hygiene.repeated_triangles_dropped,
        11_262
    );
}

#[test]
fn defective_files_give_a_mesh_or_a_clean_error() {
    let Some(data) = data_dir() else { return };
    for path in files_in(&data.join("bad")) {
        match load(&path) {
            Ok(loaded) => drop(MeshReport::new(
                &loaded.cleaned.mesh,
                &loaded.cleaned.counts,
            )),
            Err(e) => assert!(
                e.to_string().starts_with(&path.display().to_string()),
                "{e}"
            ),
        }
    }
}

#[test]
fn defective_files_are_diagnosed() {
    let Some(data) = data_dir() else { return };
    let bad = data.join("bad");
    let r = report_of(&bad.join("easy3d-degenerate.off"));
    assert_eq!(r.hygiene.degenerate_triangles_dropped, 4);
    let r = report_of(&bad.join("easy3d-fold_tri.obj"));
    assert_eq!((r.hygiene.repeated_triangles_dropped, r.faces), (1, 1));
    let r = report_of(&bad.join("val3dity-obj-duplicatevertices.obj"));
    assert_eq!((r.hygiene.duplicate_vertices_merged, r.vertices), (10, 5));
    let r = report_of(&bad.join("easy3d-non_manifold-two_tetrahedra.off"));
    assert_eq!((r.non_manifold_edges, r.watertight), (1, false));
    let r = report_of(&bad.join("easy3d-non_manifold-complex_vertices.off"));
    assert_eq!((r.non_manifold_vertices, r.components), (1, 3));
    let r = report_of(&bad.join("easy3d-non_manifold-complex_and_isolated_vertices.obj"));
    assert_eq!(
        (
            r.hygiene.unreferenced_vertices_removed,
            r.non_manifold_vertices
        ),
        (2, 1)
    );
    let r = report_of(&bad.join("val3dity-obj-nonmanifold.off"));
    assert!(!r.watertight);
    // The same solid stored as OFF and as PLY gives the same report.
    let off = report_of(&bad.join("val3dity-poly-cube5.off"));
    let ply = report_of(&bad.join("val3dity-poly-cube5.ply"));
    assert_eq!(off, ply);
}

fn variants(bytes: &[u8], rng: &mut Rng) -> Vec<(String, Vec<u8>)> {
    let n = bytes.len();
    let mut out = Vec::new();
    for cut in [
        0,
        1,
        2,
        3,
        10,
        83,
        84,
        85,
        n / 3,
        n / 2,
        n.saturating_sub(1),
        rng.below(n),
        rng.below(n),
    ] {
        out.push((format!("truncated at {cut}"), bytes[..cut.min(n)].to_vec()));
    }
    const NASTY: &[u8] = b"0123456789-+.eE \n\t#/\x00\xff";
    for round in 0..24 {
        let mut garbled = bytes.to_vec();
        for _ in 0..1 + rng.below(8) {
            if garbled.is_empty() {
                break;
            }
            let at = rng.below(garbled.len());
            garbled[at] = if round % 2 == 0 {
                rng.next() as u8
            } else {
                NASTY[rng.below(NASTY.len())]
            };
        }
        out.push((format!("garbled #{round}"), garbled));
    }
    out
}

#[test]
fn no_variant_of_any_file_makes_a_reader_panic() {
    let Some(data) = data_dir() else { return };
    let mut rng = Rng(0x5eed);
    let mut failures = Vec::new();
    for path in all_files(&data) {
        let bytes = std::fs::read(&path).unwrap();
        let mut cases = variants(&bytes, &mut rng);
        cases.push(("as stored".into(), bytes));
        for (what, bytes) in &cases {
            for format in [Format::Off, Format::Obj, Format::Ply, Format::Stl] {
                let outcome = catch_unwind(AssertUnwindSafe(|| exercise(&path, format, bytes)));
                if outcome.is_err() {
                    failures.push(format!("{} read as {format}, {what}", path.display()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "panics:\n{}", failures.join("\n"));
}

/// Reads, cleans and reports, checking that every error names the file.
fn exercise(path: &Path, format: Format, bytes: &[u8]) {
    match read_mesh_bytes(path, format, bytes) {
        Ok(polygons) => match clean(&polygons) {
            Ok(cleaned) => drop(MeshReport::new(&cleaned.mesh, &cleaned.counts)),
            Err(kind) => assert!(matches!(kind, ReadErrorKind::NoValidFaces { .. }), "{kind}"),
        },
        Err(e) => assert!(
            e.to_string().starts_with(&path.display().to_string()),
            "{e}"
        ),
    }
}

#[test]
fn a_mesh_round_trips_through_every_writer() {
    let Some(data) = data_dir() else { return };
    let source = data.join("real/easy3d-domik.obj");
    let (_, stored) = mesh::read_mesh(&source).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for name in ["d.off", "d.obj", "d.ply"] {
        let path = dir.path().join(name);
        mesh::write_mesh(&path, &stored).unwrap();
        assert_eq!(mesh::read_mesh(&path).unwrap().1, stored, "{name}");
    }
}

#[test]
fn easy3d_building_simplifies_to_a_certified_model_as_measured() {
    let Some(data) = data_dir() else { return };
    let loaded = load(&data.join("real/easy3d-building.off")).unwrap();
    let result = structura::pipeline::simplify::simplify(
        &loaded.cleaned.mesh,
        &structura::pipeline::params::Params::default(),
    )
    .unwrap();
    assert!(result.certificate.is_valid(), "{:?}", result.certificate);
    assert!(
        result.ground_added,
        "the MVS mesh is open: a ground plane closes it"
    );
    // Measured 2026-12-25 (default parameters): 22 triangles, 9 polygons,
    // a mean distance of 1.3507 (1.39 % of the diagonal). 25 % either way
    // on the count, 25 % more on the distance (it used to be "under 300
    // triangles and at least 6 polygons", which any box passes: issue 34).
    let triangles = result.mesh.triangles.len();
    assert!((17..=27).contains(&triangles), "{triangles} triangles");
    let polygons = result.assembled.polygons.len();
    assert!((7..=11).contains(&polygons), "{polygons} polygons");
    let d = structura::tools::metrics::distances(&loaded.cleaned.mesh, &result.mesh, None, 1);
    let share = d.mean / d.diagonal;
    assert!(
        share <= 1.25 * 1.3507 / 97.1549,
        "mean distance {:.4} ({share:.5} of the diagonal)",
        d.mean
    );
}
