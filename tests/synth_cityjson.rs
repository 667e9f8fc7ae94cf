//! Every building of ../shared/data/lod2 either converts into a synthetic
//! building (closed, on its true planes) or is reported with a reason.

use std::path::{Path, PathBuf};

use structura::mesh::{HygieneCounts, MeshReport};
use structura::synth::{Source, SynthParams, read_cityjson, synthesize};

fn lod2_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/lod2");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("notice: {} is absent; skipping", dir.display());
        None
    }
}

/// (building id, "ok" or the reason) for every building of a file.
fn outcomes(path: &Path) -> Vec<(String, String)> {
    let params = SynthParams {
        edge_length: 1.0,
        ..SynthParams::default()
    };
    read_cityjson(path, params.planarity_tolerance)
        .unwrap_or_else(|e| panic!("{e}"))
        .into_iter()
        .map(|b| {
            let outcome = match b.model {
                Err(reason) => reason.to_string(),
                Ok(model) => {
                    let source = Source::CityJson {
                        file: path.display().to_string(),
                        id: b.id.clone(),
                    };
                    match synthesize(&model, source, &params) {
                        Err(e) => e.to_string(),
                        Ok(s) => {
                            check(&s);
                            "ok".to_string()
                        }
                    }
                }
            };
            (b.id, outcome)
        })
        .collect()
}

fn check(s: &structura::synth::Synthetic) {
    let r = MeshReport::new(&s.mesh, &HygieneCounts::default());
    assert!(r.watertight && r.manifold && r.consistently_oriented);
    // Corners of city models lie off their fitted planes by up to the
    // modelling tolerance, so the mesh area agrees to that order only.
    let truth = s.model.area();
    assert!(
        (r.surface_area - truth).abs() < 1e-4 * truth,
        "{} vs {truth}",
        r.surface_area
    );
    let deviation = s
        .model
        .planes
        .iter()
        .map(|p| p.max_deviation)
        .fold(0.0, f64::max);
    for (t, p) in s.mesh.triangles.iter().zip(&s.triangle_planes) {
        for v in t {
            let d = s.model.planes[p.index()].distance(s.mesh.positions[v.index()]);
            assert!(
                d.abs() <= deviation + 1e-9 * s.model.size(),
                "{d} > {deviation}"
            );
        }
    }
}

fn assert_outcomes(file: &str, expected: &[(&str, &str)]) {
    let Some(dir) = lod2_dir() else { return };
    let got = outcomes(&dir.join(file));
    let got: Vec<(&str, &str)> = got.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    assert_eq!(got, expected, "{file}");
}

const OPEN: &str = "(gaps or T-junctions), 0 with more than two";

#[test]
fn every_multi_lod_building_converts_from_its_lod_2_2_solid() {
    let ids = [
        "2128302", "2499572", "2921895", "3194274", "3374155", "408703", "596872", "6751773",
        "7115146", "8049533",
    ];
    let expected: Vec<(&str, &str)> = ids.iter().map(|id| (*id, "ok")).collect();
    assert_outcomes("cjio-multi_lod.city.json", &expected);
}

#[test]
fn den_haag_buildings_convert_from_their_building_parts() {
    assert_outcomes(
        "cjio-DH_01_subs.city.json",
        &[
            ("GUID_13974D93-CB4F-4B5A-AB1E-577DD9928CF2", "ok"),
            ("GUID_3D7D60B9-8F3A-4D3B-A3E5-CD9B5565A5B2", "ok"),
            ("GUID_8CE54418-E2F7-49A7-9A8D-C3D172BA62C4", "ok"),
            ("GUID_DBDABF53-7DD5-4C2F-BE7F-51F29A0CBA16", "ok"),
        ],
    );
}

#[test]
fn rotterdam_multisurfaces_are_reported_as_degenerate_or_open() {
    let degenerate =
        |f: usize| format!("face {f} has a ring with fewer than three distinct corners");
    let open = |n: usize| format!("not closed: {n} edges with one face {OPEN}");
    let expected = [
        ("{19935DFC-F7B3-4D6E-92DD-C48EE1D1519A}", degenerate(11)),
        ("{237D41CC-991E-4308-8986-42ABFB4F7431}", open(23)),
        ("{23D8CA22-0C82-4453-A11E-B3F2B3116DB4}", open(29)),
        ("{459F183A-D0C2-4F8A-8B5F-C498EFDE366D}", degenerate(5)),
        ("{6271F75F-E8D8-4EE4-AC46-9DB02771A031}", degenerate(5)),
        ("{64A9018E-4F56-47CD-941F-43F6F0C4285B}", degenerate(12)),
        ("{71B60053-BC28-404D-BAB9-8A642AAC0CF4}", open(20)),
        ("{72390BDE-903C-4C8C-8A3F-2DF5647CD9B4}", degenerate(11)),
        ("{8244B286-63E2-436E-9D4E-169B8ACFE9D0}", open(22)),
        ("{87316D28-7574-4763-B9CE-BF6A2DF8092C}", degenerate(5)),
        ("{8D716FDE-18DD-4FB5-AB06-9D207377240E}", degenerate(3)),
        ("{953BC999-2F92-4B38-95CF-218F7E05AFA9}", open(26)),
        ("{C6AAF95B-8C09-4130-AB4D-6777A2A18A2E}", degenerate(6)),
        ("{C9D4A5CF-094A-47DA-97E4-4A3BFD75D3AE}", open(26)),
        ("{CD98680D-A8DD-4106-A18E-15EE2A908D75}", degenerate(11)),
        ("{DE77E78F-B110-43D2-A55C-8B61911192DE}", open(19)),
    ];
    let expected: Vec<(&str, &str)> = expected.iter().map(|(a, b)| (*a, b.as_str())).collect();
    assert_outcomes("cjio-rotterdam_subset.city.json", &expected);
}

#[test]
fn one_3dbag_building_converts_and_one_has_open_edges() {
    let open = format!("not closed: 3 edges with one face {OPEN}");
    assert_outcomes(
        "val3dity-3dbag_b2.city.jsonl",
        &[
            ("NL.IMBAG.Pand.0503100000031927", open.as_str()),
            ("NL.IMBAG.Pand.0503100000028341", "ok"),
        ],
    );
}
