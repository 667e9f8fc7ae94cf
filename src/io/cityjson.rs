//! Buildings of CityJSON 1.x / 2.0 files (and CityJSONSeq `.jsonl`) as
//! polygonal models (what `structura simplify` and `info` read, and the
//! true models of `structura synth --cityjson`).
//!
//! - Vertices are decoded with the file's `transform` (`v · scale + translate`).
//! - A building's geometry is its own when it has one of LoD ≥ 2, otherwise
//!   that of its `BuildingPart` children, each part taking its own highest
//!   LoD ≥ 2. Of the building's own geometries the highest LoD is used.
//! - `Solid` (outer shell; inner shells, i.e. cavities, are ignored),
//!   `MultiSolid` / `CompositeSolid` (outer shells), `MultiSurface` and
//!   `CompositeSurface` are read; template instances are not.
//! - Semantic surfaces give roof / wall / ground; other surface types and
//!   surfaces without semantics are classified by their normal.
//! - Faces that appear twice with the same corners (walls shared by two
//!   parts) cancel, and, except in the strict reading, coplanar faces
//!   facing opposite ways cancel where they overlap (a lower annex against
//!   a taller block: the block's wall keeps the strips the annex does not
//!   cover; `io/shared_walls.rs`), so touching parts become one closed
//!   surface.
//! - What LoD2 producers commonly emit is repaired ([`repair`]): corners
//!   within the tolerance welded, repeated corners and spikes dropped,
//!   rings under three distinct corners dropped, T-junctions split, gaps
//!   (such as the walls a row house shares with its neighbours) closed with
//!   planar faces, unless the faces closing them overlap the file's own
//!   (the model then does not triangulate closed on its own corners);
//!   [`CityBuilding::repairs`] says what was done.
//!   [`read_cityjson_bytes_strict`] reads without repair. The tolerance
//!   (1 cm by default) is taken at most a hundredth of the building's
//!   size, so that a small model is not welded or cancelled into nothing.
//! - Each face's true plane is fitted (Newell normal, mean offset); a face
//!   whose corners lie farther than the modelling tolerance
//!   (`SynthParams::planarity_tolerance`, 1 cm by default) from it makes the
//!   building unusable. Within it, the dense mesh's boundary points keep the
//!   file's corners (the deviation is reported per plane); interior points
//!   lie on the fitted plane.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::Value;

use crate::io::model::{ModelError, Polygon3, PolygonalModel, Semantic};
use crate::io::repair::{Repairs, repair, repair_with};
use crate::mesh::Point3;

/// Why a CityJSON file, or a building of it, cannot be read. Every
/// variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CityJsonError {
    /// The file cannot be read or is not valid CityJSON: the message
    /// says what is wrong; fix the file or export it again.
    #[error("{}: {message}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// No city object with this id exists in the file: check the id (the
    /// error lists how many buildings there are).
    #[error("{}: no building with id '{id}' ({count} buildings in the file)", path.display())]
    UnknownBuilding {
        /// The file.
        path: PathBuf,
        /// The id asked for.
        id: String,
        /// Buildings in the file.
        count: usize,
    },
    /// The run's time limit passed while the file was read (see
    /// [`read_cityjson_within`]): raise the limit.
    #[error("{}: the time limit passed while the file was read", path.display())]
    TimeLimit {
        /// The file.
        path: PathBuf,
    },
    /// A building cannot be used (as a model to simplify, or as ground truth).
    #[error("{}: building '{id}' cannot be used: {reason}", path.display())]
    Unusable {
        /// The file.
        path: PathBuf,
        /// The building's id.
        id: String,
        /// Why.
        reason: Unusable,
    },
}

/// Why a building of a city model cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Unusable {
    /// Neither the building nor its parts have a geometry of LoD 2 or more.
    #[error("no LoD >= 2 geometry (LoDs present: {lods})")]
    NoLod2 {
        /// The LoDs found, comma-separated, or "none".
        lods: String,
    },
    /// The geometry's structure is broken (the message says where); fix the file.
    #[error("malformed geometry: {0}")]
    Malformed(String),
    /// The surfaces do not make a closed planar model (see [`ModelError`]).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// One building of a CityJSON file.
#[derive(Clone, Debug)]
pub struct CityBuilding {
    /// The building's id.
    pub id: String,
    /// The LoD used (the highest ≥ 2 present), when there is one.
    pub lod: Option<String>,
    /// The true model, or why there is none.
    pub model: Result<PolygonalModel, Unusable>,
    /// When the surfaces make no model: the surfaces of the geometry used,
    /// as they are (faces two parts share left out), which is what an
    /// open or non-manifold building still is. Empty when there is a
    /// model, or when the geometry is missing or malformed.
    pub surfaces: Vec<Polygon3>,
    /// What the reader repaired in the surfaces (see [`repair`]); the
    /// model, or the surfaces, are those repaired.
    pub repairs: Repairs,
    /// The building's `attributes` as the file has them (empty when it
    /// has none), for writing them with its model.
    pub attributes: serde_json::Map<String, Value>,
    /// Its `BuildingPart` children.
    pub parts: usize,
}

/// A CityJSON `transform`: a vertex is `v · scale + translate`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Per axis.
    pub scale: Point3,
    /// Per axis.
    pub translate: Point3,
}

impl Transform {
    /// The grid's step: the largest scale (how far rounding to the grid
    /// may move a corner, per axis).
    pub fn step(&self) -> f64 {
        self.scale.into_iter().fold(0.0, f64::max)
    }
}

/// What a file says of all its buildings: its reference system and
/// transform (the header's, for CityJSONSeq).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Header {
    /// `metadata.referenceSystem` as written (CityJSON 1.0 files have a
    /// URN such as `urn:ogc:def:crs:EPSG::7415`).
    pub reference_system: Option<String>,
    /// The `transform`, when the file has one.
    pub transform: Option<Transform>,
}

/// Reads every building (`Building` city objects) of a CityJSON file, in id order
/// (CityJSONSeq: in file order, then id order within a feature).
///
/// # Errors
/// [`CityJsonError::Invalid`] naming the file when it cannot be read, is not
/// JSON (with line and column), or is not CityJSON. Problems of single
/// buildings are not errors: they are in [`CityBuilding::model`].
pub fn read_cityjson(
    path: &Path,
    planarity_tolerance: f64,
) -> Result<Vec<CityBuilding>, CityJsonError> {
    read_cityjson_within(path, planarity_tolerance, None, None).map(|r| r.buildings)
}

/// As [`read_cityjson`], from the file's bytes; `path` names the file in
/// errors and its extension tells CityJSONSeq (`.jsonl`).
///
/// # Errors
/// As [`read_cityjson`], and when the bytes are not UTF-8.
pub fn read_cityjson_bytes(
    path: &Path,
    bytes: &[u8],
    planarity_tolerance: f64,
) -> Result<Vec<CityBuilding>, CityJsonError> {
    let reading = Reading::lenient(planarity_tolerance);
    read(path, bytes, &reading).map(|r| r.buildings)
}

/// As [`read_cityjson`], only the building `only` when given (the others
/// are counted, not read), stopping with [`CityJsonError::TimeLimit`] once
/// `deadline` has passed (checked after parsing and before each step of
/// each building's repair, so a run's budget covers its input).
///
/// # Errors
/// As [`read_cityjson`], and [`CityJsonError::TimeLimit`].
pub fn read_cityjson_within(
    path: &Path,
    planarity_tolerance: f64,
    only: Option<&str>,
    deadline: Option<Instant>,
) -> Result<Read, CityJsonError> {
    let bytes = std::fs::read(path).map_err(|e| CityJsonError::Invalid {
        path: path.to_path_buf(),
        message: format!("cannot read the file: {e}"),
    })?;
    read_cityjson_bytes_within(path, &bytes, planarity_tolerance, only, deadline)
}

/// As [`read_cityjson_within`], from the file's bytes (standard input,
/// say); `path` names them in errors. CityJSONSeq is told by a `.jsonl`
/// extension or by the bytes: a first line that is a whole `CityJSON`
/// object with more lines after it.
///
/// # Errors
/// As [`read_cityjson_within`].
pub fn read_cityjson_bytes_within(
    path: &Path,
    bytes: &[u8],
    planarity_tolerance: f64,
    only: Option<&str>,
    deadline: Option<Instant>,
) -> Result<Read, CityJsonError> {
    let reading = Reading {
        only,
        deadline,
        ..Reading::lenient(planarity_tolerance)
    };
    read(path, bytes, &reading)
}

/// Whether `text` is CityJSONSeq: its first line a whole JSON object of
/// type `CityJSON`, and more lines after it. (A CityJSON document on one
/// line has none; a pretty-printed one starts with a line that is no
/// whole object.)
fn looks_like_seq(text: &str) -> bool {
    let text = text.trim_start();
    let Some((first, rest)) = text.split_once('\n') else {
        return false;
    };
    if rest.trim().is_empty() {
        return false;
    }
    serde_json::from_str::<Value>(first)
        .is_ok_and(|v| v.get("type").and_then(Value::as_str) == Some("CityJSON"))
}

/// What [`read_cityjson_within`] read.
#[derive(Debug)]
pub struct Read {
    /// The buildings read, in the order of [`read_cityjson`].
    pub buildings: Vec<CityBuilding>,
    /// Buildings in the file, read or not.
    pub count: usize,
    /// The file's reference system and transform.
    pub header: Header,
}

/// How a file is read.
struct Reading<'a> {
    tolerance: f64,
    repairing: bool,
    only: Option<&'a str>,
    deadline: Option<Instant>,
}

impl Reading<'_> {
    fn lenient(tolerance: f64) -> Self {
        Reading {
            tolerance,
            repairing: true,
            only: None,
            deadline: None,
        }
    }

    fn passed(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// As [`read_cityjson_bytes`], without [`repair`]: the surfaces as they are
/// (what certifying a written file reads, since whatever a reader has to
/// repair is a defect of the file).
///
/// # Errors
/// As [`read_cityjson_bytes`].
pub fn read_cityjson_bytes_strict(
    path: &Path,
    bytes: &[u8],
    planarity_tolerance: f64,
) -> Result<Vec<CityBuilding>, CityJsonError> {
    let reading = Reading {
        repairing: false,
        ..Reading::lenient(planarity_tolerance)
    };
    read(path, bytes, &reading).map(|r| r.buildings)
}

fn read(path: &Path, bytes: &[u8], reading: &Reading<'_>) -> Result<Read, CityJsonError> {
    let time_limit = || CityJsonError::TimeLimit {
        path: path.to_path_buf(),
    };
    let fail = |message: String| CityJsonError::Invalid {
        path: path.to_path_buf(),
        message,
    };
    let text = std::str::from_utf8(bytes).map_err(|e| fail(format!("not UTF-8 text: {e}")))?;
    let is_seq = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("jsonl"))
        || looks_like_seq(text);
    let mut documents = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if is_seq && line.trim().is_empty() {
            continue;
        }
        if !is_seq {
            documents.push(parse(text).map_err(fail)?);
            break;
        }
        documents.push(parse(line).map_err(|e| fail(format!("line {}: {e}", n + 1)))?);
        if reading.passed() {
            return Err(time_limit());
        }
    }
    if reading.passed() {
        return Err(time_limit());
    }
    let header = documents
        .first()
        .ok_or_else(|| fail("the file is empty".into()))?;
    if header.get("type").and_then(Value::as_str) != Some("CityJSON") {
        return Err(fail(
            "not a CityJSON file (no \"type\": \"CityJSON\")".into(),
        ));
    }
    let given = Transform::of(header).map_err(fail)?;
    let transform = given.unwrap_or(Transform::IDENTITY);
    let header = Header {
        reference_system: header
            .pointer("/metadata/referenceSystem")
            .and_then(Value::as_str)
            .map(str::to_string),
        transform: given,
    };
    let mut buildings = Vec::new();
    let mut count = 0;
    for (k, doc) in documents.iter().enumerate() {
        let where_ = if is_seq {
            format!("line {}: ", k + 1)
        } else {
            String::new()
        };
        let vertices =
            decode_vertices(doc, &transform).map_err(|e| fail(format!("{where_}{e}")))?;
        let objects = match doc.get("CityObjects") {
            Some(Value::Object(map)) => map,
            _ => return Err(fail(format!("{where_}no \"CityObjects\" object"))),
        };
        for (id, object) in objects {
            if object.get("type").and_then(Value::as_str) != Some("Building") {
                continue;
            }
            count += 1;
            if reading.only.is_some_and(|only| only != id) {
                continue;
            }
            let read = building(id, object, objects, &vertices, reading);
            buildings.push(read.ok_or_else(time_limit)?);
        }
    }
    Ok(Read {
        buildings,
        count,
        header,
    })
}

fn parse(text: &str) -> Result<Value, String> {
    serde_json::from_str(text).map_err(|e| format!("invalid JSON: {e}"))
}

impl Transform {
    /// The identity: what a file without a `transform` means.
    const IDENTITY: Transform = Transform {
        scale: [1.0; 3],
        translate: [0.0; 3],
    };

    fn of(doc: &Value) -> Result<Option<Self>, String> {
        let Some(t) = doc.get("transform") else {
            return Ok(None);
        };
        let triple = |key: &str| {
            let v = t
                .get(key)
                .ok_or_else(|| format!("transform has no \"{key}\""))?;
            triple(v).ok_or_else(|| format!("transform \"{key}\" is not three numbers"))
        };
        Ok(Some(Transform {
            scale: triple("scale")?,
            translate: triple("translate")?,
        }))
    }
}

fn triple(v: &Value) -> Option<Point3> {
    let a = v.as_array()?;
    if a.len() != 3 {
        return None;
    }
    let mut out = [0.0; 3];
    for (o, x) in out.iter_mut().zip(a) {
        *o = x.as_f64().filter(|f| f.is_finite())?;
    }
    Some(out)
}

fn decode_vertices(doc: &Value, t: &Transform) -> Result<Vec<Point3>, String> {
    let Some(list) = doc.get("vertices").and_then(Value::as_array) else {
        return Err("no \"vertices\" array".into());
    };
    list.iter()
        .enumerate()
        .map(|(i, v)| {
            let p = triple(v).ok_or_else(|| format!("vertex {i} is not three finite numbers"))?;
            Ok([0, 1, 2].map(|k| p[k] * t.scale[k] + t.translate[k]))
        })
        .collect()
}

/// The LoD of a geometry as text and as a number for comparison.
fn lod_of(geometry: &Value) -> Option<(String, f64)> {
    match geometry.get("lod")? {
        Value::String(s) => Some((s.clone(), s.parse().ok()?)),
        Value::Number(n) => Some((n.to_string(), n.as_f64()?)),
        _ => None,
    }
}

/// The geometry of highest LoD ≥ 2 of a city object, with its LoD.
fn best_geometry(object: &Value) -> Option<(&Value, String)> {
    let geometries = object.get("geometry")?.as_array()?;
    geometries
        .iter()
        .filter_map(|g| lod_of(g).filter(|(_, l)| *l >= 2.0).map(|(s, l)| (g, s, l)))
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(g, s, _)| (g, s))
}

fn all_lods(objects: &[&Value]) -> String {
    let mut lods: Vec<String> = objects
        .iter()
        .filter_map(|o| o.get("geometry")?.as_array())
        .flatten()
        .filter_map(|g| lod_of(g).map(|(s, _)| s))
        .collect();
    lods.sort();
    lods.dedup();
    if lods.is_empty() {
        "none".into()
    } else {
        lods.join(", ")
    }
}

fn building(
    id: &str,
    object: &Value,
    objects: &serde_json::Map<String, Value>,
    vertices: &[Point3],
    reading: &Reading<'_>,
) -> Option<CityBuilding> {
    let (tolerance, repairing) = (reading.tolerance, reading.repairing);
    // Each step below is linear (or n log n) in the building's corners;
    // the deadline is checked before each.
    let within = || (!reading.passed()).then_some(());
    within()?;
    let parts: Vec<&Value> = object
        .get("children")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(|c| objects.get(c.as_str()?))
        .filter(|o| o.get("type").and_then(Value::as_str) == Some("BuildingPart"))
        .collect();
    let sources: Vec<(&Value, String)> = match best_geometry(object) {
        Some(g) => vec![g],
        None => parts.iter().filter_map(|p| best_geometry(p)).collect(),
    };
    let mut all = vec![object];
    all.extend(&parts);
    let lod = sources.iter().map(|(_, l)| l.clone()).max();
    let mut repairs = Repairs::default();
    let mut polygons = if sources.is_empty() {
        Err(Unusable::NoLod2 {
            lods: all_lods(&all),
        })
    } else {
        collect_surfaces(&sources, vertices)
    };
    // The tolerance is the file's (1 cm by default) up to a hundredth of
    // the building's size: at 1 cm, a cube of 1 cm had its opposite faces
    // taken for a wall two parts share and cancelled, and was read as
    // nothing (issue 34, item 8). Buildings of a metre or more keep it.
    let tolerance = match &polygons {
        Ok(p) => tolerance.min(0.01 * size_of(p)),
        Err(_) => tolerance,
    };
    within()?;
    if repairing {
        polygons = polygons.map(|p| crate::io::shared_walls::cancel_overlaps(p, tolerance).0);
        within()?;
    }
    let model = match &polygons {
        Ok(p) if repairing => {
            let (mut repaired, mut done) = repair(p.clone(), tolerance);
            within()?;
            let mut made = PolygonalModel::from_polygons(&repaired, tolerance);
            // Faces closing a gap can overlap the file's own faces in their
            // plane (a loop round a flap of wall): the model then does not
            // triangulate closed on its own corners. Where such a face
            // faces the other way (a flap standing on a lower roof where
            // the neighbour's wall was left out), the two cancel where they
            // overlap, as parts' shared walls do; otherwise, or if that
            // does not close it, the gaps stay open.
            let overlapping =
                |m: &PolygonalModel| matches!(m.triangulate(), Err(ModelError::MeshCheck(_)));
            if done.faces_added > 0 && made.as_ref().is_ok_and(overlapping) {
                let (cut, faces_cut) = crate::io::shared_walls::cancel_overlaps(
                    std::mem::take(&mut repaired),
                    tolerance,
                );
                let closed = (faces_cut > 0)
                    .then(|| PolygonalModel::from_polygons(&cut, tolerance))
                    .and_then(Result::ok)
                    .filter(|m| !overlapping(m));
                if let Some(m) = closed {
                    done.faces_cut = faces_cut;
                    (repaired, made) = (cut, Ok(m));
                } else {
                    (repaired, done) = repair_with(p.clone(), tolerance, false);
                    made = PolygonalModel::from_polygons(&repaired, tolerance);
                }
            }
            repairs = done;
            polygons = Ok(repaired);
            made.map_err(Unusable::from)
        }
        Ok(p) => PolygonalModel::from_polygons(p, tolerance).map_err(Unusable::from),
        Err(e) => Err(e.clone()),
    };
    // The surfaces are kept only where they make no model.
    let surfaces = match (&model, polygons) {
        (Err(_), Ok(p)) => p,
        _ => Vec::new(),
    };
    let attributes = match object.get("attributes") {
        Some(Value::Object(map)) => map.clone(),
        _ => serde_json::Map::new(),
    };
    Some(CityBuilding {
        id: id.to_string(),
        lod,
        model,
        surfaces,
        repairs,
        attributes,
        parts: parts.len(),
    })
}

/// The surfaces of every source geometry, the faces two parts share (same
/// corners) left out. The lenient reading then cancels the overlap of
/// coplanar faces facing opposite ways (`io/shared_walls.rs`); the strict
/// reading reads them as they are.
fn collect_surfaces(
    sources: &[(&Value, String)],
    vertices: &[Point3],
) -> Result<Vec<Polygon3>, Unusable> {
    let mut polygons = Vec::new();
    for (geometry, _) in sources {
        polygons.extend(surfaces(geometry, vertices)?);
    }
    Ok(cancel_shared_faces(polygons))
}

fn surfaces(geometry: &Value, vertices: &[Point3]) -> Result<Vec<Polygon3>, Unusable> {
    let kind = geometry.get("type").and_then(Value::as_str).unwrap_or("");
    let boundaries = geometry.get("boundaries").unwrap_or(&Value::Null);
    let values = geometry.get("semantics").and_then(|s| s.get("values"));
    let types: Vec<Option<Semantic>> = geometry
        .get("semantics")
        .and_then(|s| s.get("surfaces"))
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .map(|s| semantic(s.get("type").and_then(Value::as_str)))
        .collect();
    // (surface list, matching semantic values) per shell used.
    let shells: Vec<(&Value, Option<&Value>)> = match kind {
        "MultiSurface" | "CompositeSurface" => vec![(boundaries, values)],
        "Solid" => vec![(at(boundaries, 0)?, values.and_then(|v| v.get(0)))],
        "MultiSolid" | "CompositeSolid" => array(boundaries)?
            .iter()
            .enumerate()
            .map(|(i, solid)| Ok((at(solid, 0)?, values.and_then(|v| v.get(i)?.get(0)))))
            .collect::<Result<_, Unusable>>()?,
        other => {
            return Err(Unusable::Malformed(format!(
                "geometry type '{other}' is not supported"
            )));
        }
    };
    let mut out = Vec::new();
    for (list, values) in shells {
        for (i, surface) in array(list)?.iter().enumerate() {
            let rings = array(surface)?
                .iter()
                .map(|ring| ring_points(ring, vertices))
                .collect::<Result<Vec<_>, _>>()?;
            let mut rings = rings.into_iter();
            let outer = rings
                .next()
                .ok_or_else(|| Unusable::Malformed("a surface has no ring".into()))?;
            let sem = values
                .and_then(|v| v.get(i))
                .and_then(Value::as_u64)
                .and_then(|k| types.get(k as usize).copied().flatten());
            out.push(Polygon3 {
                outer,
                holes: rings.collect(),
                semantic: sem,
            });
        }
    }
    Ok(out)
}

fn semantic(name: Option<&str>) -> Option<Semantic> {
    match name? {
        "RoofSurface" => Some(Semantic::Roof),
        "WallSurface" => Some(Semantic::Wall),
        "GroundSurface" => Some(Semantic::Ground),
        _ => None,
    }
}

fn array(v: &Value) -> Result<&Vec<Value>, Unusable> {
    v.as_array().ok_or_else(|| {
        Unusable::Malformed(format!(
            "expected an array of boundaries, found {}",
            short(v)
        ))
    })
}

fn at(v: &Value, i: usize) -> Result<&Value, Unusable> {
    array(v)?
        .get(i)
        .ok_or_else(|| Unusable::Malformed("a solid has no shell".into()))
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 40 {
        format!("{}…", &s[..40])
    } else {
        s
    }
}

fn ring_points(ring: &Value, vertices: &[Point3]) -> Result<Vec<Point3>, Unusable> {
    array(ring)?
        .iter()
        .map(|i| {
            let k = i.as_u64().ok_or_else(|| {
                Unusable::Malformed(format!("vertex index {} is not an integer", short(i)))
            })?;
            vertices.get(k as usize).copied().ok_or_else(|| {
                Unusable::Malformed(format!(
                    "vertex index {k} out of range ({} vertices)",
                    vertices.len()
                ))
            })
        })
        .collect()
}

/// The diagonal of the bounding box of the polygons' corners (0 for none).
fn size_of(polygons: &[Polygon3]) -> f64 {
    let corners = polygons
        .iter()
        .flat_map(|p| p.outer.iter().chain(p.holes.iter().flatten()));
    let [lo, hi] = crate::geometry::boxes::bounds(corners.copied());
    let d: f64 = (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt();
    if d.is_finite() { d } else { 0.0 }
}

/// Removes pairs of hole-free faces with the same corner set (a wall two
/// parts share), keeping the order of the rest.
fn cancel_shared_faces(polygons: Vec<Polygon3>) -> Vec<Polygon3> {
    let key = |p: &Polygon3| {
        let mut k: Vec<[u64; 3]> = p.outer.iter().map(|q| q.map(f64::to_bits)).collect();
        k.sort();
        k.dedup();
        k
    };
    let mut count: HashMap<Vec<[u64; 3]>, usize> = HashMap::new();
    for p in polygons.iter().filter(|p| p.holes.is_empty()) {
        *count.entry(key(p)).or_default() += 1;
    }
    polygons
        .into_iter()
        .filter(|p| !p.holes.is_empty() || count[&key(p)] != 2)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    const CUBE: &str = r#"{"type":"CityJSON","version":"2.0",
      "transform":{"scale":[0.001,0.001,0.001],"translate":[100000,400000,0]},
      "vertices":[[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],[0,0,1000],[1000,0,1000],[1000,1000,1000],[0,1000,1000]],
      "CityObjects":{
        "a":{"type":"Building","geometry":[{"type":"Solid","lod":"2.2","boundaries":[[
          [[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]],
          "semantics":{"surfaces":[{"type":"GroundSurface"},{"type":"RoofSurface"},{"type":"WallSurface"}],
                       "values":[[0,1,2,2,2,2]]}}]},
        "b":{"type":"Building","geometry":[{"type":"MultiSurface","lod":2,"boundaries":[[[0,3,2,1]],[[4,5,6,7]]]}]},
        "c":{"type":"Building","geometry":[{"type":"Solid","lod":"1.2","boundaries":[]}]}}}"#;

    #[test]
    fn a_cube_converts_and_broken_buildings_say_why() {
        let dir = tempfile::tempdir().unwrap();
        let buildings = read_cityjson(&write(&dir, "cube.city.json", CUBE), 0.01).unwrap();
        let ids: Vec<&str> = buildings.iter().map(|b| b.id.as_str()).collect();
        assert_eq!(ids, ["a", "b", "c"]);
        let a = buildings[0].model.as_ref().unwrap();
        assert!((a.volume() - 1.0).abs() < 1e-9);
        assert_eq!(
            a.planes
                .iter()
                .filter(|p| p.semantic == Semantic::Wall)
                .count(),
            4
        );
        assert!(
            a.vertices
                .iter()
                .all(|p| p[0] >= 100000.0 && p[1] >= 400000.0)
        );
        assert!(matches!(
            buildings[1].model,
            Err(Unusable::Model(ModelError::NotClosed { open: 8, .. }))
        ));
        assert_eq!(
            buildings[2].model,
            Err(Unusable::NoLod2 { lods: "1.2".into() })
        );
    }

    #[test]
    fn one_building_is_read_by_id_and_a_passed_deadline_stops_the_reading() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(&dir, "cube.city.json", CUBE);
        let read = read_cityjson_within(&path, 0.01, Some("b"), None).unwrap();
        let ids: Vec<&str> = read.buildings.iter().map(|b| b.id.as_str()).collect();
        assert_eq!((ids, read.count), (vec!["b"], 3));
        let none = read_cityjson_within(&path, 0.01, Some("z"), None).unwrap();
        assert_eq!((none.buildings.len(), none.count), (0, 3));
        let later = Instant::now() + std::time::Duration::from_secs(3600);
        assert_eq!(
            read_cityjson_within(&path, 0.01, None, Some(later))
                .unwrap()
                .count,
            3
        );
        let err = read_cityjson_within(&path, 0.01, None, Some(Instant::now())).unwrap_err();
        assert!(matches!(err, CityJsonError::TimeLimit { .. }), "{err}");
        assert!(
            err.to_string().starts_with(&path.display().to_string()),
            "{err}"
        );
    }

    /// A lower part (x 0–2, height 1) against a higher one (x 2–4, height
    /// 2), y 0–1, its north wall left out (a party wall), and a flap on
    /// that plane standing on the lower roof (x 1–2, z 1–2, facing south:
    /// the neighbour's wall above it).
    const FLAP: &str = r#"{"type":"CityJSON","version":"2.0",
      "transform":{"scale":[0.001,0.001,0.001],"translate":[0,0,0]},
      "vertices":[[0,0,0],[4000,0,0],[4000,1000,0],[0,1000,0],
                  [0,0,1000],[2000,0,1000],[2000,1000,1000],[0,1000,1000],
                  [2000,0,2000],[4000,0,2000],[4000,1000,2000],[2000,1000,2000],
                  [1000,1000,1000],[1000,1000,2000]],
      "CityObjects":{
        "a":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2.2","boundaries":[
          [[0,3,2,1]],[[4,5,6,7]],[[8,9,10,11]],[[5,8,11,6]],[[0,4,7,3]],[[1,2,10,9]],
          [[0,1,9,8,5,4]],[[12,6,11,13]]]}]}}}"#;

    #[test]
    fn a_party_walls_gap_round_a_flap_closes_with_the_flap_cut_out() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(&dir, "flap.city.json", FLAP);
        let buildings = read_cityjson(&path, 0.01).unwrap();
        let a = &buildings[0];
        let model = a.model.as_ref().unwrap();
        assert!((model.volume() - 6.0).abs() < 1e-9, "{}", model.volume());
        assert_eq!(
            (a.repairs.gaps_closed, a.repairs.faces_cut),
            (1, 2),
            "{}",
            a.repairs
        );
        // The north wall is what the gap's face keeps: x 0–4 up to z 1,
        // x 2–4 up to z 2 (area 6), and no face is left over the flap.
        let north: f64 = model
            .planes
            .iter()
            .filter(|p| p.normal[1] > 0.5)
            .map(|p| p.area)
            .sum();
        let south_of_north = model
            .planes
            .iter()
            .filter(|p| p.normal[1] < -0.5 && (p.offset + 1.0).abs() < 1e-9)
            .count();
        assert_eq!(south_of_north, 0);
        assert!((north - 6.0).abs() < 1e-9, "{north}");
        // The strict reading repairs nothing, so the building stays open.
        let strict = read_cityjson_bytes_strict(&path, FLAP.as_bytes(), 0.01).unwrap();
        assert!(strict[0].model.is_err());
    }

    #[test]
    fn bad_files_are_errors_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        for (name, text, expected) in [
            ("x.city.json", "{\"type\":\"CityJSON\",", "invalid JSON"),
            ("y.city.json", "[1,2]", "not a CityJSON file"),
            (
                "z.city.json",
                "{\"type\":\"CityJSON\",\"vertices\":[[0,0]],\"CityObjects\":{}}",
                "vertex 0",
            ),
            ("w.city.jsonl", "", "empty"),
        ] {
            let path = write(&dir, name, text);
            let err = read_cityjson(&path, 0.01).unwrap_err().to_string();
            assert!(err.contains(name) && err.contains(expected), "{err}");
        }
    }
}
