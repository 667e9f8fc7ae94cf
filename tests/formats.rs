//! Readers and writers against each other, and against hostile bytes.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use structura::mesh::{
    self, Format, MeshReport, PlyEncoding, PolygonMesh, ReadErrorKind, VertexId, WriteOptions,
    read_mesh_bytes,
};

fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e3..1e3f64,
        (-1e6..1e6f64).prop_map(|x| x.round() + 0.25),
        // Readers refuse coordinates beyond mesh::COORDINATE_LIMIT.
        (prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO)
            .prop_filter("within the coordinate limit", |x| x.abs()
                <= mesh::COORDINATE_LIMIT),
    ]
}

fn polygon_mesh() -> impl Strategy<Value = PolygonMesh> {
    prop::collection::vec([coordinate(), coordinate(), coordinate()], 3..40).prop_flat_map(
        |positions| {
            let n = positions.len() as u32;
            let face = prop::collection::vec(0..n, 3..9);
            prop::collection::vec(face, 1..30).prop_map(move |faces| {
                let mut mesh = PolygonMesh {
                    positions: positions.clone(),
                    ..PolygonMesh::default()
                };
                for f in faces {
                    mesh.push_face(f.into_iter().map(VertexId));
                }
                mesh
            })
        },
    )
}

const WRITERS: [(&str, PlyEncoding); 5] = [
    ("m.off", PlyEncoding::Ascii),
    ("m.obj", PlyEncoding::Ascii),
    ("m.ply", PlyEncoding::Ascii),
    ("m.ply", PlyEncoding::BinaryLittleEndian),
    ("m.ply", PlyEncoding::BinaryBigEndian),
];

proptest! {
    // Shrunk failures are kept in proptest-regressions/ and replayed first.
    // PROPTEST_CASES sets the number of cases (256 by default).
    #![proptest_config(ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/formats.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_writer_round_trips_exactly(mesh in polygon_mesh()) {
        let dir = tempfile::tempdir().unwrap();
        for (name, ply_encoding) in WRITERS {
            let path = dir.path().join(name);
            mesh::write_mesh_with(&path, &mesh, WriteOptions { format: None, ply_encoding }).unwrap();
            let (_, back) = mesh::read_mesh(&path).unwrap();
            prop_assert_eq!(&back, &mesh, "{} {:?}", name, ply_encoding);
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600), prefix in 0usize..5) {
        let heads: [&[u8]; 5] = [b"", b"OFF\n", b"ply\nformat binary_little_endian 1.0\n", b"v 0 0 0\n", b"solid x\n"];
        let bytes = [heads[prefix], &bytes].concat();
        for format in [Format::Off, Format::Obj, Format::Ply, Format::Stl] {
            if let Ok(m) = read_mesh_bytes(Path::new("x"), format, &bytes)
                && let Ok(c) = mesh::clean(&m) {
                    MeshReport::new(&c.mesh, &c.counts);
                }
        }
    }

    #[test]
    fn cleaning_keeps_every_non_degenerate_triangle_once(mesh in polygon_mesh()) {
        // The generator's meshes are ones a reader could return (finite,
        // indices in range, faces of three or more): the only refusal is
        // that no triangle is left, and then no stored triangle had three
        // corners at distinct positions (it used to assert nothing then).
        let cleaned = mesh::clean(&mesh);
        if let Err(e) = &cleaned {
            prop_assert!(matches!(e, structura::mesh::ReadErrorKind::NoValidFaces { .. }), "{e}");
            let distinct = |f: &[VertexId]| {
                let p = |i: usize| mesh.positions[f[i].index()];
                f.len() == 3 && p(0) != p(1) && p(1) != p(2) && p(0) != p(2)
            };
            let collinear_or_repeated = mesh.faces().filter(|f| distinct(f)).all(|f| {
                use structura::exact::{Number, Rational};
                let exact = |i: usize| mesh.positions[f[i].index()].map(|c| Rational::from_f64(c).unwrap());
                let [a, b, c] = [exact(0), exact(1), exact(2)];
                let u: Vec<Rational> = (0..3).map(|i| b[i].sub(&a[i])).collect();
                let v: Vec<Rational> = (0..3).map(|i| c[i].sub(&a[i])).collect();
                (0..3).all(|i| {
                    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                    u[j].mul(&v[k]).sub(&u[k].mul(&v[j])).sign() == structura::exact::Sign::Zero
                })
            });
            prop_assert!(collinear_or_repeated, "a triangle with three distinct, non-collinear corners was dropped");
        }
        if let Ok(cleaned) = cleaned {
            let c = cleaned.counts;
            let produced = mesh.faces().filter(|f| f.len() == 3).count() + c.triangles_from_polygons;
            prop_assert_eq!(cleaned.mesh.triangles.len() + c.degenerate_triangles_dropped + c.repeated_triangles_dropped, produced);
            prop_assert_eq!(cleaned.face_origin.len(), cleaned.mesh.triangles.len());
            for (stored, new) in cleaned.vertex_map.iter().enumerate() {
                if let Some(v) = new {
                    prop_assert_eq!(cleaned.mesh.positions[v.index()], mesh.positions[stored]);
                }
            }
        }
    }
}

/// An STL cube, binary or ASCII, written by hand.
fn stl_cube(binary: bool) -> Vec<u8> {
    let p = |i: usize| [(i & 1) as f32, (i >> 1 & 1) as f32, (i >> 2 & 1) as f32];
    let triangles: Vec<[[f32; 3]; 3]> = structura::mesh::CUBE_QUADS
        .iter()
        .flat_map(|&[a, b, c, d]| [[p(a), p(b), p(c)], [p(a), p(c), p(d)]])
        .collect();
    if binary {
        let mut bytes = b"solid but actually binary".to_vec();
        bytes.resize(80, 0);
        bytes.extend((triangles.len() as u32).to_le_bytes());
        for t in &triangles {
            bytes.extend([0u8; 12]);
            t.iter()
                .flatten()
                .for_each(|c| bytes.extend(c.to_le_bytes()));
            bytes.extend([0u8; 2]);
        }
        bytes
    } else {
        let mut text = String::from("solid cube\n");
        for t in &triangles {
            text += "facet normal 0 0 0\nouter loop\n";
            t.iter()
                .for_each(|[x, y, z]| text += &format!("vertex {x} {y} {z}\n"));
            text += "endloop\nendfacet\n";
        }
        (text + "endsolid cube\n").into_bytes()
    }
}

#[test]
fn stl_corners_are_merged_into_a_closed_cube() {
    for binary in [true, false] {
        let stored =
            read_mesh_bytes(Path::new("cube.stl"), Format::Stl, &stl_cube(binary)).unwrap();
        assert_eq!(stored.positions.len(), 36);
        let cleaned = mesh::clean(&stored).unwrap();
        assert_eq!(cleaned.counts.duplicate_vertices_merged, 28);
        let r = MeshReport::new(&cleaned.mesh, &cleaned.counts);
        assert!(
            r.watertight && r.manifold && r.consistently_oriented,
            "binary: {binary}"
        );
        assert_eq!(r.volume, Some(1.0));
    }
}

#[test]
fn headers_announcing_more_than_the_file_holds_are_refused() {
    let cases: [(&str, Format, &[u8]); 4] = [
        ("huge.off", Format::Off, b"OFF\n4000000000 4000000000 0\n0 0 0\n"),
        ("huge.ply", Format::Ply, b"ply\nformat ascii 1.0\nelement vertex 3000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n"),
        ("huge-bin.ply", Format::Ply, b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 3000000000\nproperty list uchar int vertex_indices\nend_header\n"),
        ("huge.stl", Format::Stl, &[&[0u8; 80][..], &u32::MAX.to_le_bytes(), &[0u8; 100]].concat()),
    ];
    for (name, format, bytes) in cases {
        let err = read_mesh_bytes(Path::new(name), format, bytes).unwrap_err();
        assert!(
            matches!(err.kind, ReadErrorKind::CountTooLarge { .. }),
            "{name}: {err}"
        );
        assert!(err.to_string().starts_with(name), "{err}");
    }
}

#[test]
fn every_text_format_names_the_line_of_a_bad_number() {
    let ply_header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    let stl = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 x\nendloop\nendfacet\nendsolid s\n";
    let cases = [
        (
            "a.off",
            Format::Off,
            "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n".to_string(),
            5,
        ),
        (
            "a.obj",
            Format::Obj,
            "v 0 0 0\nv 1 0 0\nv 0 1 x\nf 1 2 3\n".to_string(),
            3,
        ),
        (
            "a.ply",
            Format::Ply,
            format!("{ply_header}0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n"),
            12,
        ),
        ("a.stl", Format::Stl, stl.to_string(), 6),
    ];
    for (name, format, text, line) in cases {
        let err = read_mesh_bytes(Path::new(name), format, text.as_bytes()).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("{name}:line {line}: malformed number 'x'")
        );
    }
}
