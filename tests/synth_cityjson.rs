//! Every building of ../shared/data/lod2 converts into a synthetic
//! building (closed, on its true planes), after the reader's repair where
//! the file needs one.

use std::path::{Path, PathBuf};

use structura::mesh::{HygieneCounts, MeshReport};
use structura::synth::{Repairs, Source, SynthParams, read_cityjson, synthesize};

fn lod2_dir() -> Option<PathBuf> {
    crate::common::shared_data("lod2")
}

/// (building id, "ok" or the reason, what the reader repaired) for every
/// building of a file.
fn outcomes(path: &Path) -> Vec<(String, String, Repairs)> {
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
                        repairs: b.repairs,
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
            (b.id, outcome, b.repairs)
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

/// Every building of `file` converts, in id order, but those of
/// `unusable` (id, reason); `repaired` lists those the reader must repair
/// (all others need none).
fn assert_all_convert(
    file: &str,
    ids: &[&str],
    repaired: &[&str],
    unusable: &[(&str, &str)],
) -> Vec<(String, Repairs)> {
    let Some(dir) = lod2_dir() else {
        return Vec::new();
    };
    let got = outcomes(&dir.join(file));
    let names: Vec<&str> = got.iter().map(|(id, _, _)| id.as_str()).collect();
    assert_eq!(names, ids, "{file}");
    for (id, outcome, repairs) in &got {
        let expected = unusable
            .iter()
            .find(|(u, _)| u == id)
            .map_or("ok", |(_, why)| why);
        assert_eq!(outcome, expected, "{file}: {id}");
        assert_eq!(
            !repairs.is_empty(),
            repaired.contains(&id.as_str()),
            "{file}: {id}: {repairs}"
        );
    }
    got.into_iter().map(|(id, _, r)| (id, r)).collect()
}

#[test]
fn every_multi_lod_building_converts_from_its_lod_2_2_solid() {
    let ids = [
        "2128302", "2499572", "2921895", "3194274", "3374155", "408703", "596872", "6751773",
        "7115146", "8049533",
    ];
    assert_all_convert("cjio-multi_lod.city.json", &ids, &[], &[]);
}

#[test]
fn den_haag_buildings_convert_from_their_building_parts() {
    let ids = [
        "GUID_13974D93-CB4F-4B5A-AB1E-577DD9928CF2",
        "GUID_3D7D60B9-8F3A-4D3B-A3E5-CD9B5565A5B2",
        "GUID_8CE54418-E2F7-49A7-9A8D-C3D172BA62C4",
        "GUID_DBDABF53-7DD5-4C2F-BE7F-51F29A0CBA16",
    ];
    assert_all_convert("cjio-DH_01_subs.city.json", &ids, &[], &[]);
}

/// Rotterdam's row houses leave out the walls they share with their
/// neighbours, and have degenerate rings, T-junctions and corners one
/// millimetre apart: all 16 convert after repair, each with its missing
/// party walls closed, and a wall two houses of the file share is filled
/// in both. One house has a flap of wall standing on its lower roof (the
/// neighbour's wall above it) inside the loop of a missing party wall: the
/// face closing that loop and the flap are cut where they overlap, and
/// no other house needs that.
#[test]
fn rotterdam_row_houses_convert_with_their_party_walls_closed() {
    let ids = [
        "{19935DFC-F7B3-4D6E-92DD-C48EE1D1519A}",
        "{237D41CC-991E-4308-8986-42ABFB4F7431}",
        "{23D8CA22-0C82-4453-A11E-B3F2B3116DB4}",
        "{459F183A-D0C2-4F8A-8B5F-C498EFDE366D}",
        "{6271F75F-E8D8-4EE4-AC46-9DB02771A031}",
        "{64A9018E-4F56-47CD-941F-43F6F0C4285B}",
        "{71B60053-BC28-404D-BAB9-8A642AAC0CF4}",
        "{72390BDE-903C-4C8C-8A3F-2DF5647CD9B4}",
        "{8244B286-63E2-436E-9D4E-169B8ACFE9D0}",
        "{87316D28-7574-4763-B9CE-BF6A2DF8092C}",
        "{8D716FDE-18DD-4FB5-AB06-9D207377240E}",
        "{953BC999-2F92-4B38-95CF-218F7E05AFA9}",
        "{C6AAF95B-8C09-4130-AB4D-6777A2A18A2E}",
        "{C9D4A5CF-094A-47DA-97E4-4A3BFD75D3AE}",
        "{CD98680D-A8DD-4106-A18E-15EE2A908D75}",
        "{DE77E78F-B110-43D2-A55C-8B61911192DE}",
    ];
    let Some(dir) = lod2_dir() else { return };
    let flap = "{64A9018E-4F56-47CD-941F-43F6F0C4285B}";
    let got = assert_all_convert("cjio-rotterdam_subset.city.json", &ids, &ids, &[]);
    for (id, repairs) in &got {
        assert!(repairs.gaps_closed >= 1, "{id}: {repairs}");
        assert_eq!(
            repairs.faces_cut,
            if id == flap { 2 } else { 0 },
            "{id}: {repairs}"
        );
    }
    let file = dir.join("cjio-rotterdam_subset.city.json");
    shared_walls_match(&file);
}

/// The faces the repair adds to the row houses are walls (vertical to
/// 1 %), and a party wall two houses of the file share is
/// added to both: all the corners of some added face of a house lie on
/// added corners of another house (all to the files' 1 cm).
fn shared_walls_match(file: &Path) {
    use structura::synth::repair;
    let bytes = std::fs::read(file).unwrap();
    let raw = structura::synth::read_cityjson_bytes_strict(file, &bytes, 0.01).unwrap();
    let mut added = Vec::new();
    for b in &raw {
        let (repaired, repairs) = repair(b.surfaces.clone(), 0.01);
        let faces = repaired[repaired.len() - repairs.faces_added..].to_vec();
        for p in &faces {
            let n = p.outer.len();
            let normal = (0..n).fold([0.0; 3], |acc, k| {
                let (a, b) = (p.outer[k], p.outer[(k + 1) % n]);
                [
                    acc[0] + (a[1] - b[1]) * (a[2] + b[2]),
                    acc[1] + (a[2] - b[2]) * (a[0] + b[0]),
                    acc[2] + (a[0] - b[0]) * (a[1] + b[1]),
                ]
            });
            let length = normal.iter().map(|c| c * c).sum::<f64>().sqrt();
            assert!(
                normal[2].abs() <= 1e-2 * length,
                "{}: an added face is no wall: {p:?}",
                b.id
            );
        }
        added.push(faces);
    }
    let near = |p: [f64; 3], q: [f64; 3]| (0..3).all(|k| (p[k] - q[k]).abs() <= 0.01);
    let partnered = (0..added.len())
        .filter(|&a| {
            (0..added.len()).filter(|&b| b != a).any(|b| {
                added[a].iter().any(|f| {
                    f.outer
                        .iter()
                        .all(|&p| added[b].iter().flat_map(|g| &g.outer).any(|&q| near(p, q)))
                })
            })
        })
        .count();
    // Measured: 11 of the 16 (the others' neighbours are not in the file,
    // or cut their side of the wall into other pieces).
    assert!(partnered >= 11, "{partnered} of {} houses", added.len());
}

#[test]
fn both_3dbag_buildings_convert_one_after_repair() {
    assert_all_convert(
        "val3dity-3dbag_b2.city.jsonl",
        &[
            "NL.IMBAG.Pand.0503100000031927",
            "NL.IMBAG.Pand.0503100000028341",
        ],
        &["NL.IMBAG.Pand.0503100000031927"],
        &[],
    );
}
