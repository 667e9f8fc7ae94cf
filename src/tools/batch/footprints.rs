//! 2D footprints that cut one mesh of many buildings into buildings.
//!
//! A footprint is a set of polygons in the xy-plane, each an outer ring
//! with holes; a point is inside a polygon by the even-odd rule over its
//! rings, and inside the footprint when inside any of its polygons. They
//! are read from
//! - GeoJSON (`.geojson`, or `.json` whose `type` is not `CityJSON`): each
//!   `Feature` with a `Polygon` or `MultiPolygon` geometry is a footprint,
//!   named by the feature's `id`, else its `properties.id` or
//!   `properties.identificatie` (the Dutch BAG's), else `footprint-K`
//!   (K counting features from 1);
//! - CityJSON or CityJSONSeq: each building's footprint is the xy
//!   projection of its surfaces' triangles (read as every input is,
//!   [`crate::io::building_mesh`]), named by the building's id.
//!
//! [`Footprints::cut`] gives each footprint the triangles whose centroids
//! fall inside it (the first footprint in file order where several
//! overlap), and those outside every footprint but within a margin of
//! one to the nearest (a wall's triangles straddle its footprint's
//! outline); the other triangles are left out. Coordinates
//! are the mesh's: footprints must be in its reference system.

use std::path::Path;

use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{AABB, RTree};
use serde_json::Value;

use super::{BatchError, sub_mesh};
use crate::io::{CITYJSON_PLANARITY, building_mesh};
use crate::mesh::TriangleMesh;

/// A polygon: its outer ring, then its holes, as xy points.
type Polygon2 = Vec<Vec<[f64; 2]>>;

/// Footprints read from a file, in file order.
#[derive(Debug)]
pub struct Footprints {
    /// Each footprint's id.
    pub ids: Vec<String>,
    /// Every polygon with the footprint it belongs to.
    polygons: Vec<(usize, Polygon2)>,
    /// The polygons' boxes, with their index into `polygons`.
    index: RTree<GeomWithData<Rectangle<[f64; 2]>, usize>>,
}

/// Reads the footprints of a GeoJSON or CityJSON file (see the module
/// documentation).
///
/// # Errors
/// [`BatchError::Footprints`] naming the file when it cannot be read, is
/// not GeoJSON or CityJSON, or holds no footprint; a building whose
/// surfaces cannot be read fails as an input would.
pub fn read_footprints(path: &Path) -> Result<Footprints, BatchError> {
    let fail = |message: String| BatchError::Footprints {
        path: path.to_path_buf(),
        message,
    };
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let mut footprints: Vec<(String, Vec<Polygon2>)> = Vec::new();
    let cityjson = match extension.as_deref() {
        Some("jsonl") => true,
        Some("json") | Some("geojson") => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| fail(format!("cannot read the footprints: {e}")))?;
            let value: Value =
                serde_json::from_str(&text).map_err(|e| fail(format!("not JSON: {e}")))?;
            if value["type"] == "CityJSON" {
                true
            } else {
                footprints = geojson_footprints(&value).map_err(fail)?;
                false
            }
        }
        _ => {
            return Err(fail(
                "footprints are GeoJSON (.geojson, .json) or CityJSON (.city.json, .jsonl)".into(),
            ));
        }
    };
    if cityjson {
        let buildings = crate::synth::read_cityjson(path, CITYJSON_PLANARITY)
            .map_err(crate::io::InputError::from)?;
        for building in &buildings {
            let mesh = building_mesh(path, building, usize::MAX)?.mesh;
            let polygons = (0..mesh.triangles.len())
                .map(|f| {
                    let c = mesh.corners(crate::mesh::FaceId(f as u32));
                    vec![c.iter().map(|p| [p[0], p[1]]).collect()]
                })
                .collect();
            footprints.push((building.id.clone(), polygons));
        }
    }
    if footprints.is_empty() {
        return Err(fail("holds no footprint".into()));
    }
    Ok(Footprints::new(footprints))
}

/// The footprints of a GeoJSON value (a `FeatureCollection`, a `Feature`
/// or a bare geometry).
fn geojson_footprints(value: &Value) -> Result<Vec<(String, Vec<Polygon2>)>, String> {
    let features: Vec<&Value> = match value["type"].as_str() {
        Some("FeatureCollection") => value["features"]
            .as_array()
            .ok_or("a FeatureCollection without a features list")?
            .iter()
            .collect(),
        Some("Feature") => vec![value],
        Some("Polygon" | "MultiPolygon") => vec![value],
        Some(other) => return Err(format!("GeoJSON of type {other:?} holds no footprints")),
        None => return Err("neither GeoJSON nor CityJSON (no \"type\")".into()),
    };
    let mut out = Vec::new();
    for (k, feature) in features.iter().enumerate() {
        let geometry = if feature["type"] == "Feature" {
            &feature["geometry"]
        } else {
            feature
        };
        let polygons = match geometry["type"].as_str() {
            Some("Polygon") => vec![polygon(&geometry["coordinates"])],
            Some("MultiPolygon") => geometry["coordinates"]
                .as_array()
                .map(|ps| ps.iter().map(polygon).collect())
                .unwrap_or_else(|| vec![None]),
            _ => continue,
        };
        let polygons: Option<Vec<Polygon2>> = polygons.into_iter().collect();
        let polygons =
            polygons.ok_or_else(|| format!("feature {}: malformed polygon coordinates", k + 1))?;
        let name = |v: &Value| match v {
            Value::String(s) => Some(s.clone()),
            Value::Number(n) => Some(n.to_string()),
            _ => None,
        };
        let id = name(&feature["id"])
            .or_else(|| name(&feature["properties"]["id"]))
            .or_else(|| name(&feature["properties"]["identificatie"]))
            .unwrap_or_else(|| format!("footprint-{}", k + 1));
        out.push((id, polygons));
    }
    Ok(out)
}

/// A GeoJSON polygon's rings, or `None` when malformed.
fn polygon(coordinates: &Value) -> Option<Polygon2> {
    coordinates
        .as_array()?
        .iter()
        .map(|ring| {
            ring.as_array()?
                .iter()
                .map(|p| {
                    let x = p.get(0)?.as_f64()?;
                    let y = p.get(1)?.as_f64()?;
                    (x.is_finite() && y.is_finite()).then_some([x, y])
                })
                .collect()
        })
        .collect()
}

impl Footprints {
    /// Footprints from `(id, polygons)` pairs, in order.
    pub fn new(footprints: Vec<(String, Vec<Polygon2>)>) -> Footprints {
        let mut ids = Vec::new();
        let mut polygons = Vec::new();
        for (k, (id, ps)) in footprints.into_iter().enumerate() {
            ids.push(id);
            polygons.extend(ps.into_iter().filter(|p| !p.is_empty()).map(|p| (k, p)));
        }
        let boxes = polygons
            .iter()
            .enumerate()
            .map(|(i, (_, p))| {
                let (lo, hi) = p[0].iter().fold(
                    ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
                    |(lo, hi), q| {
                        (
                            [lo[0].min(q[0]), lo[1].min(q[1])],
                            [hi[0].max(q[0]), hi[1].max(q[1])],
                        )
                    },
                );
                GeomWithData::new(Rectangle::from_corners(lo, hi), i)
            })
            .collect();
        Footprints {
            ids,
            polygons,
            index: RTree::bulk_load(boxes),
        }
    }

    /// The footprint a point falls in (the first in file order), or else
    /// the nearest within `margin` of it.
    pub fn locate(&self, point: [f64; 2], margin: f64) -> Option<usize> {
        let within = self
            .index
            .locate_in_envelope_intersecting(&AABB::from_point(point))
            .filter(|entry| inside(&self.polygons[entry.data].1, point))
            .map(|entry| self.polygons[entry.data].0)
            .min();
        if within.is_some() || margin.is_nan() || margin <= 0.0 {
            return within;
        }
        let near = AABB::from_corners(
            [point[0] - margin, point[1] - margin],
            [point[0] + margin, point[1] + margin],
        );
        self.index
            .locate_in_envelope_intersecting(&near)
            .map(|entry| {
                let (k, polygon) = &self.polygons[entry.data];
                (distance(polygon, point), *k)
            })
            .filter(|(d, _)| *d <= margin)
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, k)| k)
    }

    /// Each footprint's triangles of `mesh` (by centroid: inside it, or
    /// outside every footprint but within `margin` of it, the nearest),
    /// as `(id, mesh)` in footprint order, footprints without triangles
    /// left out. The margin takes the walls, whose triangles straddle the
    /// footprint's outline.
    pub fn cut(&self, mesh: &TriangleMesh, margin: f64) -> Vec<(String, TriangleMesh)> {
        let mut faces: Vec<Vec<usize>> = vec![Vec::new(); self.ids.len()];
        for f in 0..mesh.triangles.len() {
            let c = mesh.corners(crate::mesh::FaceId(f as u32));
            let centroid = [
                (c[0][0] + c[1][0] + c[2][0]) / 3.0,
                (c[0][1] + c[1][1] + c[2][1]) / 3.0,
            ];
            if let Some(k) = self.locate(centroid, margin) {
                faces[k].push(f);
            }
        }
        faces
            .iter()
            .enumerate()
            .filter(|(_, f)| !f.is_empty())
            .map(|(k, f)| (self.ids[k].clone(), sub_mesh(mesh, f.iter().copied())))
            .collect()
    }
}

/// The distance from `p` to the polygon's rings.
fn distance(polygon: &Polygon2, p: [f64; 2]) -> f64 {
    let mut best = f64::INFINITY;
    for ring in polygon {
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
            let length = ab[0] * ab[0] + ab[1] * ab[1];
            let t = if length > 0.0 {
                ((ap[0] * ab[0] + ap[1] * ab[1]) / length).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (dx, dy) = (ap[0] - t * ab[0], ap[1] - t * ab[1]);
            best = best.min(dx.hypot(dy));
        }
    }
    best
}

/// Whether `p` is inside the polygon by the even-odd rule over its rings
/// (a point on an edge may fall either side).
fn inside(polygon: &Polygon2, p: [f64; 2]) -> bool {
    let mut odd = false;
    for ring in polygon {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if p[0] < x {
                    odd = !odd;
                }
            }
        }
    }
    odd
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x: f64, y: f64, size: f64) -> Vec<[f64; 2]> {
        vec![[x, y], [x + size, y], [x + size, y + size], [x, y + size]]
    }

    #[test]
    fn points_fall_in_the_first_footprint_that_holds_them_holes_excepted() {
        let footprints = Footprints::new(vec![
            (
                "a".into(),
                vec![vec![square(0.0, 0.0, 10.0), square(4.0, 4.0, 2.0)]],
            ),
            ("b".into(), vec![vec![square(5.0, 5.0, 10.0)]]),
        ]);
        assert_eq!(footprints.locate([1.0, 1.0], 0.0), Some(0));
        // In a's hole, and in b.
        assert_eq!(footprints.locate([5.5, 5.5], 0.0), Some(1));
        // In a's hole only: within a margin of a's hole (and of b).
        assert_eq!(footprints.locate([4.5, 4.5], 0.0), None);
        assert_eq!(footprints.locate([4.5, 4.5], 0.6), Some(0));
        // In both: the first.
        assert_eq!(footprints.locate([8.0, 8.0], 0.0), Some(0));
        // Outside both: the nearest within the margin.
        assert_eq!(footprints.locate([20.0, 1.0], 0.0), None);
        assert_eq!(footprints.locate([15.2, 10.0], 0.5), Some(1));
        assert_eq!(footprints.locate([10.3, 1.0], 0.5), Some(0));
        assert_eq!(footprints.locate([10.3, 1.0], 0.2), None);
    }

    #[test]
    fn geojson_features_are_named_by_id_or_property() {
        let value: Value = serde_json::from_str(
            r#"{"type":"FeatureCollection","features":[
                {"type":"Feature","id":7,"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,0]]]}},
                {"type":"Feature","properties":{"identificatie":"NL.1"},"geometry":{"type":"MultiPolygon","coordinates":[[[[2,0],[3,0],[3,1],[2,0]]]]}},
                {"type":"Feature","properties":{},"geometry":{"type":"Point","coordinates":[0,0]}},
                {"type":"Feature","properties":null,"geometry":{"type":"Polygon","coordinates":[[[5,0],[6,0],[6,1],[5,0]]]}}
            ]}"#,
        )
        .unwrap();
        let ids: Vec<String> = geojson_footprints(&value)
            .unwrap()
            .into_iter()
            .map(|(id, _)| id)
            .collect();
        assert_eq!(ids, vec!["7", "NL.1", "footprint-4"]);
        let bad: Value = serde_json::from_str(
            r#"{"type":"Feature","geometry":{"type":"Polygon","coordinates":[[[0,"x"]]]}}"#,
        )
        .unwrap();
        assert!(geojson_footprints(&bad).unwrap_err().contains("malformed"));
    }
}
