//! CityJSON 2.0 output: one `Building` with a `Solid` of LoD 2.2 and
//! semantic surfaces.
//!
//! A model of several separate components (two houses side by side) is
//! one `Building` whose `BuildingPart` children, `ID-1`, `ID-2`, … in
//! order of their first polygon, each hold the `Solid` of one component:
//! a solid's shell must be connected (ISO 19107, as val3dity checks), and
//! CityJSON allows no `MultiSolid` for a building.
//!
//! What a file carries besides the models is a [`Carried`]: the
//! coordinate reference system, when known, as `metadata.referenceSystem`,
//! an OGC URL ([`ReferenceSystem`]); the lineage (the tool and its
//! parameters) as `metadata["+structura"]`; each building's attributes;
//! and, when given, the transform to write on. With neither a reference
//! system nor a lineage there is no `metadata` (the schema does not allow
//! a null one). A CityJSONSeq stream is [`seq_header`] and a [`feature`]
//! per building.
//!
//! Vertices are stored as integers through a `transform`: unless one is
//! carried, `translate` is
//! the model's lowest corner and `scale` is [`CITYJSON_SCALE`] (1 mm for
//! models in metres) on every axis, or for a model under 10 m across a
//! finer power of ten with 10,000 steps across it ([`grid_scale`]), so
//! coordinates are rounded to the nearest millimetre — the one place
//! where the exact model is rounded for a format. Distinct exact vertices that round to the same integers
//! (where four planes nearly meet in a point) are written once, and a
//! polygon narrower than the scale is left out. Surfaces are classified
//! by their plane's normal: upward (`n_z ≥ 0.17`, slopes under 80°) is
//! `RoofSurface`; downward on a plane that carries the lowest corner of
//! its component (house or part) is `GroundSurface`, on other planes
//! `OuterCeilingSurface`; the rest `WallSurface`. The shell is oriented outwards, as CityJSON requires.

use std::collections::HashMap;
use std::path::Path;
use std::str::FromStr;

use serde_json::{Value, json};

use super::Assembled;
use crate::candidates::scaffold::{PlaneId, PointId, Scaffold};
use crate::exact::Number;
pub use crate::io::cityjson::Transform;
use crate::mesh::{StagedFile, WriteError, WriteErrorKind, stage_bytes};

/// The `transform` scale of written CityJSON: 1 mm for models in metres
/// (for models under 10 m across, see [`grid_scale`]).
pub const CITYJSON_SCALE: f64 = 0.001;

/// Grid steps at least across a model's largest extent.
const GRID_STEPS: f64 = 1e4;

/// The `transform` scale for a model `extent` across (its bounding box's
/// largest side): [`CITYJSON_SCALE`], or for a model under 10 m across the
/// largest power of ten that gives 10,000 steps across it, so
/// that the model of a 5 cm maquette keeps its shape.
pub fn grid_scale(extent: f64) -> f64 {
    if !(extent.is_finite() && extent > 0.0) || extent >= CITYJSON_SCALE * GRID_STEPS {
        return CITYJSON_SCALE;
    }
    let exponent = (extent / GRID_STEPS).log10().floor() as i32;
    // Formatted and parsed, so that the scale is the f64 nearest a power
    // of ten (as 0.0001 is written), not a product of roundings.
    format!("1e{exponent}").parse().unwrap_or(CITYJSON_SCALE)
}

/// Least upward normal component of a roof (sin 10°: slopes under 80°).
const ROOF_MIN_NZ: f64 = 0.17;

/// A coordinate reference system as CityJSON names it: an OGC URL
/// `https://www.opengis.net/def/crs/…`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReferenceSystem(String);

impl ReferenceSystem {
    /// The URL written as `metadata.referenceSystem`.
    pub fn url(&self) -> &str {
        &self.0
    }

    /// A file's `referenceSystem`: as [`FromStr`], and also the URN of
    /// CityJSON 1.0, `urn:ogc:def:crs:EPSG::CODE` (or with a version,
    /// `…:EPSG:6.6:CODE`), read as `EPSG:CODE`.
    ///
    /// # Errors
    /// As [`FromStr`].
    pub fn of_file(text: &str) -> Result<ReferenceSystem, ReferenceSystemError> {
        let urn = text
            .strip_prefix("urn:ogc:def:crs:EPSG:")
            .and_then(|rest| rest.rsplit(':').next())
            .map(|code| format!("EPSG:{code}"));
        urn.as_deref().unwrap_or(text).parse()
    }
}

/// A string that names no reference system (see [`ReferenceSystem`]'s `FromStr`).
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error(
    "{0:?} is no reference system: give EPSG:CODE (such as EPSG:7415) or an OGC URL https://www.opengis.net/def/crs/…"
)]
pub struct ReferenceSystemError(pub String);

impl FromStr for ReferenceSystem {
    type Err = ReferenceSystemError;

    /// `EPSG:CODE` (any case, CODE digits) becomes
    /// `https://www.opengis.net/def/crs/EPSG/0/CODE`; an OGC URL
    /// (`http` or `https`, `www.opengis.net/def/crs/` and more) is kept as
    /// it is.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || ReferenceSystemError(s.to_string());
        let epsg = s.get(..5).filter(|p| p.eq_ignore_ascii_case("epsg:"));
        if epsg.is_some() {
            let code = &s[5..];
            if code.is_empty() || !code.bytes().all(|b| b.is_ascii_digit()) {
                return Err(bad());
            }
            return Ok(Self(format!(
                "https://www.opengis.net/def/crs/EPSG/0/{code}"
            )));
        }
        let rest = ["https://", "http://"]
            .iter()
            .find_map(|scheme| s.strip_prefix(scheme))
            .and_then(|r| r.strip_prefix("www.opengis.net/def/crs/"))
            .ok_or_else(bad)?;
        if rest.is_empty() || rest.contains(char::is_whitespace) {
            return Err(bad());
        }
        Ok(Self(s.to_string()))
    }
}

/// Writes the model as a CityJSON 2.0 file with one building `id` (with a
/// part per component when there are several) in `reference_system`, if
/// known.
///
/// # Errors
/// A [`WriteError`] when the file cannot be written (nothing is left behind).
pub fn write_cityjson<N: Number>(
    path: &Path,
    scaffold: &Scaffold<N>,
    assembled: &Assembled,
    id: &str,
    carried: &Carried,
) -> Result<(), WriteError> {
    stage_cityjson(path, scaffold, assembled, id, carried)?.commit()
}

/// Writes the model's CityJSON document (as [`write_cityjson`]) into any
/// writer: a buffer, a socket, standard output.
///
/// # Errors
/// The writer's I/O error.
pub fn write_cityjson_to<N: Number>(
    out: impl std::io::Write,
    scaffold: &Scaffold<N>,
    assembled: &Assembled,
    id: &str,
    carried: &Carried,
) -> std::io::Result<()> {
    let model = BuildingModel::of(scaffold, assembled);
    serde_json::to_writer(out, &document(&[(id, &model)], carried)).map_err(std::io::Error::other)
}

/// As [`write_cityjson`], but leaves the file under a temporary name until
/// [`StagedFile::commit`] (or [`crate::mesh::commit_all`]) puts it in place.
///
/// # Errors
/// A [`WriteError`] when the temporary file cannot be written.
pub fn stage_cityjson<N: Number>(
    path: &Path,
    scaffold: &Scaffold<N>,
    assembled: &Assembled,
    id: &str,
    carried: &Carried,
) -> Result<StagedFile, WriteError> {
    let model = BuildingModel::of(scaffold, assembled);
    stage_document(path, &document(&[(id, &model)], carried))
}

/// The component of each polygon (polygons sharing a vertex are in one),
/// numbered in order of their first polygon, and the number of components.
fn components(assembled: &Assembled) -> (Vec<usize>, usize) {
    let n = assembled.polygons.len();
    let mut pieces = petgraph::unionfind::UnionFind::<usize>::new(n);
    let mut holder: HashMap<PointId, usize> = HashMap::new();
    for (i, p) in assembled.polygons.iter().enumerate() {
        for v in p.outer.iter().chain(p.holes.iter().flatten()) {
            pieces.union(i, *holder.entry(*v).or_insert(i));
        }
    }
    let mut number: HashMap<usize, usize> = HashMap::new();
    let component = (0..n)
        .map(|i| {
            let r = pieces.find_mut(i);
            let next = number.len();
            *number.entry(r).or_insert(next)
        })
        .collect();
    (component, number.len())
}

/// A polygon's semantic surface in CityJSON (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Surface {
    /// Upward: slopes under 80°.
    RoofSurface,
    /// Neither up nor down.
    WallSurface,
    /// Downward, on a plane that carries its component's lowest corner.
    GroundSurface,
    /// Downward elsewhere.
    OuterCeilingSurface,
}

impl Surface {
    /// Every kind, in the order of the written `semantics.surfaces`.
    const ALL: [Surface; 4] = [
        Surface::RoofSurface,
        Surface::WallSurface,
        Surface::GroundSurface,
        Surface::OuterCeilingSurface,
    ];

    fn index(self) -> usize {
        Surface::ALL
            .iter()
            .position(|s| *s == self)
            .expect("listed")
    }
}

/// One building's model as CityJSON stores it, before rounding to the
/// file's grid: plain data, so that it can be kept (a batch's report
/// holds it) and written later with other buildings
/// ([`write_buildings`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BuildingModel {
    /// The vertices' coordinates (the exact vertices rounded to f64), in
    /// order of first use.
    pub positions: Vec<[f64; 3]>,
    /// Each polygon's rings, outer first, as indices into `positions`.
    pub polygons: Vec<Vec<Vec<usize>>>,
    /// Each polygon's semantic surface.
    pub surfaces: Vec<Surface>,
    /// Each polygon's component (polygons sharing a vertex are in one),
    /// numbered from 0 in order of their first polygon.
    pub components: Vec<usize>,
}

impl BuildingModel {
    /// The model of an assembled building on its scaffold.
    pub fn of<N: Number>(scaffold: &Scaffold<N>, assembled: &Assembled) -> BuildingModel {
        let mut order: Vec<PointId> = Vec::new();
        let mut index = HashMap::new();
        let mut ring = |r: &[PointId]| -> Vec<usize> {
            r.iter()
                .map(|v| {
                    *index.entry(*v).or_insert_with(|| {
                        order.push(*v);
                        order.len() - 1
                    })
                })
                .collect()
        };
        let polygons: Vec<Rings> = assembled
            .polygons
            .iter()
            .map(|p| {
                std::iter::once(&p.outer)
                    .chain(&p.holes)
                    .map(|r| ring(r))
                    .collect()
            })
            .collect();
        let positions: Vec<[f64; 3]> = order
            .iter()
            .map(|v| scaffold.vertices[v.index()].rounded)
            .collect();
        let (components, _) = components(assembled);
        let surfaces = semantics(scaffold, assembled, &components, &positions, &index);
        BuildingModel {
            positions,
            polygons,
            surfaces,
            components,
        }
    }

    /// Why the model cannot be written, when its parts do not fit (a ring
    /// naming a missing vertex or of fewer than three, surfaces or
    /// components not one per polygon): for models made by hand or read
    /// from elsewhere; [`BuildingModel::of`] always fits.
    ///
    /// # Errors
    /// What does not fit.
    pub fn validate(&self) -> Result<(), String> {
        let (n, polygons) = (self.positions.len(), self.polygons.len());
        if self.surfaces.len() != polygons || self.components.len() != polygons {
            return Err(format!(
                "{polygons} polygons but {} surfaces and {} components",
                self.surfaces.len(),
                self.components.len()
            ));
        }
        if let Some(i) = self.polygons.iter().flatten().flatten().find(|&&i| i >= n) {
            return Err(format!("a ring names vertex {i} of {n}"));
        }
        if self.polygons.iter().any(|p| p.is_empty())
            || self.polygons.iter().flatten().any(|r| r.len() < 3)
        {
            return Err("a polygon without rings or a ring of fewer than 3 vertices".into());
        }
        if self.positions.iter().flatten().any(|c| !c.is_finite()) {
            return Err("a vertex is not finite".into());
        }
        Ok(())
    }

    /// Components: one more than the largest number (0 without polygons).
    pub fn component_count(&self) -> usize {
        self.components.iter().max().map_or(0, |c| c + 1)
    }
}

/// Writes many buildings, each `(id, model)`, as one CityJSON 2.0 file:
/// one `Building` per entry in the order given (with a part per
/// component where a model has several), on one `transform` whose
/// translate is the lowest corner of them all.
///
/// # Errors
/// A [`WriteError`] when the file cannot be written (nothing is left behind).
pub fn write_buildings(
    path: &Path,
    buildings: &[(String, BuildingModel)],
    carried: &Carried,
) -> Result<(), WriteError> {
    stage_buildings(path, buildings, carried)?.commit()
}

/// As [`write_buildings`], leaving the file under a temporary name until
/// [`StagedFile::commit`].
///
/// # Errors
/// A [`WriteError`] when the temporary file cannot be written.
pub fn stage_buildings(
    path: &Path,
    buildings: &[(String, BuildingModel)],
    carried: &Carried,
) -> Result<StagedFile, WriteError> {
    let named: Vec<(&str, &BuildingModel)> =
        buildings.iter().map(|(id, m)| (id.as_str(), m)).collect();
    stage_document(path, &document(&named, carried))
}

/// The bytes [`write_buildings`] writes.
pub fn buildings_bytes(buildings: &[(String, BuildingModel)], carried: &Carried) -> Vec<u8> {
    let named: Vec<(&str, &BuildingModel)> =
        buildings.iter().map(|(id, m)| (id.as_str(), m)).collect();
    serde_json::to_vec(&document(&named, carried)).expect("CityJSON documents serialise")
}

fn stage_document(path: &Path, document: &serde_json::Value) -> Result<StagedFile, WriteError> {
    let text = serde_json::to_string(document).map_err(|e| WriteError {
        path: path.to_path_buf(),
        kind: WriteErrorKind::Io(e.into()),
    })?;
    stage_bytes(path, text.as_bytes())
}

/// What a written CityJSON carries besides the models: its reference
/// system, the transform it is written on, each building's attributes,
/// and its lineage (what made it). The default carries nothing: the
/// models' own grid ([`grid_scale`] from their lowest corner), no
/// `metadata`, no attributes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Carried {
    /// Written as `metadata.referenceSystem`.
    pub reference_system: Option<ReferenceSystem>,
    /// The transform to write on (an input's, kept): `None` for the
    /// models' own grid. Vertices are rounded to it, so a coarse scale
    /// can break a certificate as written.
    pub transform: Option<Transform>,
    /// Each building's attributes, by id (carried over from the input).
    pub attributes: HashMap<String, serde_json::Map<String, Value>>,
    /// Written as `metadata["+structura"]`: the tool and its parameters.
    pub lineage: Option<Value>,
}

impl Carried {
    /// Only a reference system (or nothing).
    pub fn in_crs(reference_system: Option<ReferenceSystem>) -> Carried {
        Carried {
            reference_system,
            ..Carried::default()
        }
    }

    /// The transform the models are written on: the carried one, or
    /// their own grid ([`grid_scale`] of their extent, from their lowest
    /// corner).
    pub fn transform_for<'a>(
        &self,
        models: impl IntoIterator<Item = &'a BuildingModel> + Clone,
    ) -> Transform {
        if let Some(t) = self.transform {
            return t;
        }
        let bound = |i: usize, pick: fn(f64, f64) -> f64, start: f64| {
            let value = models
                .clone()
                .into_iter()
                .flat_map(|m| m.positions.iter().map(move |p| p[i]))
                .fold(start, pick);
            if value.is_finite() { value } else { 0.0 }
        };
        let lowest = [0, 1, 2].map(|i| bound(i, f64::min, f64::INFINITY));
        let highest = [0, 1, 2].map(|i| bound(i, f64::max, f64::NEG_INFINITY));
        let scale = grid_scale((0..3).map(|i| highest[i] - lowest[i]).fold(0.0, f64::max));
        Transform {
            scale: [scale; 3],
            translate: lowest,
        }
    }

    /// The transform of a CityJSONSeq stream whose first building is
    /// `first`: the carried one, or [`CITYJSON_SCALE`] from `first`'s
    /// lowest corner (the stream's extent is not known when its header is
    /// written; a model under the grid's resolution then fails its
    /// certificate as written).
    pub fn stream_transform(&self, first: Option<&BuildingModel>) -> Transform {
        if let Some(t) = self.transform {
            return t;
        }
        let translate = first.map_or([0.0; 3], |m| self.transform_for([m]).translate);
        Transform {
            scale: [CITYJSON_SCALE; 3],
            translate,
        }
    }

    /// The `metadata` object, `None` when there is nothing to put in it
    /// (the schema allows no empty placeholder).
    fn metadata(&self) -> Option<Value> {
        let mut metadata = serde_json::Map::new();
        if let Some(crs) = &self.reference_system {
            metadata.insert("referenceSystem".into(), crs.url().into());
        }
        if let Some(lineage) = &self.lineage {
            metadata.insert("+structura".into(), lineage.clone());
        }
        (!metadata.is_empty()).then_some(Value::Object(metadata))
    }
}

/// The first line of a CityJSONSeq stream: the document without city
/// objects, on `transform` (every [`feature`] must use the same).
pub fn seq_header(transform: &Transform, carried: &Carried) -> Value {
    let mut header = json!({
        "type": "CityJSON",
        "version": "2.0",
        "transform": { "scale": transform.scale, "translate": transform.translate },
        "CityObjects": {},
        "vertices": []
    });
    if let Some(metadata) = carried.metadata() {
        header["metadata"] = metadata;
    }
    header
}

/// One building as a `CityJSONFeature` of a CityJSONSeq stream whose
/// header ([`seq_header`]) has `transform`.
pub fn feature(id: &str, model: &BuildingModel, transform: &Transform, carried: &Carried) -> Value {
    let (objects, vertices) = city_objects(&[(id, model)], transform, carried);
    json!({
        "type": "CityJSONFeature",
        "id": id,
        "CityObjects": objects,
        "vertices": vertices
    })
}

/// The bytes of a CityJSONSeq stream of `buildings`: the header on
/// [`Carried::stream_transform`] of the first, then a feature per
/// building, a line each.
pub fn seq_bytes(buildings: &[(String, BuildingModel)], carried: &Carried) -> Vec<u8> {
    let transform = carried.stream_transform(buildings.first().map(|(_, m)| m));
    let mut bytes = seq_header(&transform, carried).to_string().into_bytes();
    bytes.push(b'\n');
    for (id, model) in buildings {
        bytes.extend(
            feature(id, model, &transform, carried)
                .to_string()
                .into_bytes(),
        );
        bytes.push(b'\n');
    }
    bytes
}

fn document(buildings: &[(&str, &BuildingModel)], carried: &Carried) -> Value {
    let transform = carried.transform_for(buildings.iter().map(|(_, m)| *m));
    let (objects, vertices) = city_objects(buildings, &transform, carried);
    let mut document = json!({
        "type": "CityJSON",
        "version": "2.0",
        "transform": { "scale": transform.scale, "translate": transform.translate },
        "CityObjects": objects,
        "vertices": vertices
    });
    if let Some(metadata) = carried.metadata() {
        document["metadata"] = metadata;
    }
    document
}

/// The buildings' city objects and the vertices they index, on `transform`.
fn city_objects(
    buildings: &[(&str, &BuildingModel)],
    transform: &Transform,
    carried: &Carried,
) -> (serde_json::Map<String, Value>, Vec<[i64; 3]>) {
    let Transform { scale, translate } = transform;
    // Every building's rings by index into one list of rounded vertices.
    let mut vertices: Vec<[i64; 3]> = Vec::new();
    let mut surfaces: Vec<Rings> = Vec::new();
    for (_, model) in buildings {
        let base = vertices.len();
        vertices.extend(
            model
                .positions
                .iter()
                .map(|p| [0, 1, 2].map(|i| ((p[i] - translate[i]) / scale[i]).round() as i64)),
        );
        surfaces.extend(model.polygons.iter().map(|rings| {
            rings
                .iter()
                .map(|r| r.iter().map(|v| v + base).collect())
                .collect()
        }));
    }
    let (surfaces, vertices) = weld(&surfaces, &vertices);
    let mut objects = serde_json::Map::new();
    let mut first = 0;
    for (id, model) in buildings {
        let welded = &surfaces[first..first + model.polygons.len()];
        first += model.polygons.len();
        let solid = |c: usize| {
            let mine = |i: &usize| model.components[*i] == c && welded[*i].is_some();
            let shell: Vec<_> = (0..welded.len())
                .filter(mine)
                .filter_map(|i| welded[i].as_ref())
                .collect();
            let kinds: Vec<usize> = (0..welded.len())
                .filter(mine)
                .map(|i| model.surfaces[i].index())
                .collect();
            let kinds_named: Vec<_> = Surface::ALL
                .iter()
                .map(|s| json!({ "type": format!("{s:?}") }))
                .collect();
            json!({
                "type": "Solid",
                "lod": "2.2",
                "boundaries": [shell],
                "semantics": { "surfaces": kinds_named, "values": [kinds] }
            })
        };
        let mut building = json!({ "type": "Building" });
        if let Some(attributes) = carried.attributes.get(*id).filter(|a| !a.is_empty()) {
            building["attributes"] = Value::Object(attributes.clone());
        }
        let count = model.component_count();
        if count <= 1 {
            let geometry: Vec<_> = (0..count).map(solid).collect();
            building["geometry"] = json!(geometry);
            objects.insert(id.to_string(), building);
        } else {
            let parts: Vec<String> = (1..=count).map(|k| format!("{id}-{k}")).collect();
            building["children"] = json!(parts);
            objects.insert(id.to_string(), building);
            for (c, part) in parts.into_iter().enumerate() {
                objects.insert(
                    part,
                    json!({ "type": "BuildingPart", "parents": [id], "geometry": [solid(c)] }),
                );
            }
        }
    }
    (objects, vertices)
}

/// A polygon's rings (outer first, then holes) as vertex indices.
type Rings = Vec<Vec<usize>>;

/// Welds the vertices that round to the same integer coordinates: distinct
/// exact vertices less than the scale apart (where four planes nearly meet
/// in a point) would otherwise be written as duplicates, and a ring would
/// repeat a point. Rings lose repeated consecutive vertices; a ring left
/// with fewer than three is dropped, and with its outer ring the whole
/// polygon (`None`): a sliver narrower than the scale. Returns the rings by
/// index into the returned vertices, which are numbered in order of first
/// use, so that none is unused.
fn weld(surfaces: &[Rings], vertices: &[[i64; 3]]) -> (Vec<Option<Rings>>, Vec<[i64; 3]>) {
    let collapse = |ring: &[usize]| {
        let mut keys: Vec<[i64; 3]> = Vec::with_capacity(ring.len());
        for &i in ring {
            if keys.last() != Some(&vertices[i]) {
                keys.push(vertices[i]);
            }
        }
        while keys.len() > 1 && keys.first() == keys.last() {
            keys.pop();
        }
        keys
    };
    let mut number: HashMap<[i64; 3], usize> = HashMap::new();
    let mut kept = Vec::new();
    let welded = surfaces
        .iter()
        .map(|rings| {
            let rings: Vec<Vec<[i64; 3]>> = rings.iter().map(|r| collapse(r)).collect();
            if rings[0].len() < 3 {
                return None;
            }
            let indexed = rings
                .into_iter()
                .filter(|r| r.len() >= 3)
                .map(|r| {
                    r.into_iter()
                        .map(|k| {
                            *number.entry(k).or_insert_with(|| {
                                kept.push(k);
                                kept.len() - 1
                            })
                        })
                        .collect()
                })
                .collect();
            Some(indexed)
        })
        .collect();
    (welded, kept)
}

/// Each polygon's semantic surface. Downward polygons are
/// ground on the planes that carry their component's lowest corner (so
/// a noisy, slightly tilted floor is ground whole, and a part standing on
/// higher ground has its own), outer ceiling elsewhere.
fn semantics<N: Number>(
    scaffold: &Scaffold<N>,
    assembled: &Assembled,
    component: &[usize],
    positions: &[[f64; 3]],
    index: &HashMap<PointId, usize>,
) -> Vec<Surface> {
    let height = |v: &PointId| positions[index[v]][2];
    let mut lowest: HashMap<usize, f64> = HashMap::new();
    for (p, &c) in assembled.polygons.iter().zip(component) {
        let low = p.outer.iter().map(height).fold(f64::INFINITY, f64::min);
        let entry = lowest.entry(c).or_insert(f64::INFINITY);
        *entry = entry.min(low);
    }
    let nz: Vec<f64> = assembled
        .polygons
        .iter()
        .map(|p| outward_nz(scaffold, p, positions, index))
        .collect();
    let ground: std::collections::HashSet<(usize, PlaneId)> = assembled
        .polygons
        .iter()
        .zip(component)
        .zip(&nz)
        .filter(|((p, c), nz)| {
            **nz <= -ROOF_MIN_NZ && p.outer.iter().any(|v| height(v) == lowest[c])
        })
        .map(|((p, &c), _)| (c, p.plane))
        .collect();
    assembled
        .polygons
        .iter()
        .zip(component)
        .zip(nz)
        .map(|((p, &c), nz)| {
            if nz >= ROOF_MIN_NZ {
                Surface::RoofSurface
            } else if nz > -ROOF_MIN_NZ {
                Surface::WallSurface
            } else if ground.contains(&(c, p.plane)) {
                Surface::GroundSurface
            } else {
                Surface::OuterCeilingSurface
            }
        })
        .collect()
}

/// The vertical component of a polygon's outward unit normal: its plane's
/// normal, turned to the polygon's orientation (which may be opposite).
fn outward_nz<N: Number>(
    scaffold: &Scaffold<N>,
    p: &super::OutputPolygon,
    positions: &[[f64; 3]],
    index: &HashMap<PointId, usize>,
) -> f64 {
    let (normal, _) = scaffold.planes[p.plane.index()].to_f64();
    let ring: Vec<[f64; 3]> = p.outer.iter().map(|v| positions[index[v]]).collect();
    let mut newell = [0.0; 3];
    for k in 0..ring.len() {
        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
        newell[0] += (a[1] - b[1]) * (a[2] + b[2]);
        newell[1] += (a[2] - b[2]) * (a[0] + b[0]);
        newell[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    let dot = normal[0] * newell[0] + normal[1] * newell[1] + normal[2] * newell[2];
    if dot < 0.0 { -normal[2] } else { normal[2] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_systems_are_read_from_epsg_codes_and_ogc_urls() {
        let url = |s: &str| s.parse::<ReferenceSystem>().map(|r| r.url().to_string());
        assert_eq!(
            url("EPSG:7415").unwrap(),
            "https://www.opengis.net/def/crs/EPSG/0/7415"
        );
        assert_eq!(
            url("epsg:28992").unwrap(),
            "https://www.opengis.net/def/crs/EPSG/0/28992"
        );
        for kept in [
            "https://www.opengis.net/def/crs/EPSG/0/7415",
            "http://www.opengis.net/def/crs/OGC/1.3/CRS84",
        ] {
            assert_eq!(url(kept).unwrap(), kept);
        }
        for bad in [
            "",
            "7415",
            "EPSG:",
            "EPSG:74a5",
            "EPSG: 7415",
            "https://example.com/def/crs/EPSG/0/7415",
            "https://www.opengis.net/def/crs/",
            "https://www.opengis.net/def/crs/EPSG/0/7415 x",
        ] {
            assert_eq!(
                url(bad),
                Err(ReferenceSystemError(bad.to_string())),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn the_grid_is_a_millimetre_but_for_models_under_ten_metres() {
        assert_eq!(grid_scale(25.0), 0.001);
        assert_eq!(grid_scale(10.0), 0.001);
        assert_eq!(grid_scale(5.0), 0.0001);
        assert_eq!(grid_scale(0.05), 1e-6);
        assert_eq!(grid_scale(2e-8), 1e-12);
        assert_eq!(grid_scale(0.0), 0.001);
        assert_eq!(grid_scale(f64::NAN), 0.001);
    }

    /// A box `size` across, as the assembly hands it on.
    fn box_model(size: f64) -> BuildingModel {
        let corner = |i: usize| {
            [i & 1, (i >> 1) & 1, (i >> 2) & 1]
                .map(|b| 1000.0 + b as f64 * size * (1.0 + 0.1 * b as f64))
        };
        BuildingModel {
            positions: (0..8).map(corner).collect(),
            polygons: crate::mesh::CUBE_QUADS
                .iter()
                .map(|q| vec![q.to_vec()])
                .collect(),
            surfaces: [
                Surface::GroundSurface,
                Surface::RoofSurface,
                Surface::WallSurface,
                Surface::WallSurface,
                Surface::WallSurface,
                Surface::WallSurface,
            ]
            .to_vec(),
            components: vec![0; 6],
        }
    }

    #[test]
    fn written_vertices_keep_their_coordinates_at_every_size() {
        // Models under 10 m get a finer grid: the vertices must be
        // quantised on the grid the transform names (they once were on
        // 1 mm whatever the transform said, so a 5 m house came out 0.5 m).
        for size in [25.0, 5.0, 0.05, 1e-5] {
            let model = box_model(size);
            let bytes = buildings_bytes(&[("b".to_string(), model.clone())], &Carried::default());
            let document: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
            let transform = &document["transform"];
            let scale: Vec<f64> = serde_json::from_value(transform["scale"].clone()).unwrap();
            let translate: Vec<f64> =
                serde_json::from_value(transform["translate"].clone()).unwrap();
            let vertices: Vec<[i64; 3]> =
                serde_json::from_value(document["vertices"].clone()).unwrap();
            assert_eq!(vertices.len(), 8, "size {size}");
            for p in &model.positions {
                let nearest = vertices
                    .iter()
                    .map(|v| {
                        (0..3)
                            .map(|i| (v[i] as f64 * scale[i] + translate[i] - p[i]).abs())
                            .fold(0.0, f64::max)
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    nearest <= 0.51 * scale[0],
                    "size {size}: {p:?} is {nearest} from the file's vertices"
                );
            }
        }
    }

    #[test]
    fn welding_merges_equal_rounded_vertices_and_drops_slivers() {
        // Vertices 1 and 2 round to the same point; 4 is used by no kept ring.
        let vertices = [[0, 0, 0], [10, 0, 0], [10, 0, 0], [10, 10, 0], [5, 5, 5]];
        let surfaces = vec![
            // A square whose second edge is shorter than the scale: a triangle.
            vec![vec![0, 1, 2, 3]],
            // A sliver: two of its three corners weld.
            vec![vec![1, 2, 4]],
            // A polygon whose hole degenerates: the hole is dropped.
            vec![vec![0, 1, 3], vec![1, 2]],
        ];
        let (welded, kept) = weld(&surfaces, &vertices);
        assert_eq!(kept, vec![[0, 0, 0], [10, 0, 0], [10, 10, 0]]);
        assert_eq!(
            welded,
            vec![Some(vec![vec![0, 1, 2]]), None, Some(vec![vec![0, 1, 2]])]
        );
        // A ring closing on its first vertex loses the repeat.
        let (welded, _) = weld(&[vec![vec![0, 1, 3, 0]]], &vertices);
        assert_eq!(welded, vec![Some(vec![vec![0, 1, 2]])]);
    }
}
