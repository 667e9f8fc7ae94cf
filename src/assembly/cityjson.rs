//! CityJSON 2.0 output: one `Building` with a `Solid` of LoD 2.2 and
//! semantic surfaces.
//!
//! Vertices are stored as integers through a `transform`: `translate` is
//! the model's lowest corner and `scale` is [`CITYJSON_SCALE`] (1 mm for
//! models in metres) on every axis, so coordinates are rounded to the
//! nearest millimetre — the one place where the exact model is rounded for
//! a format. Surfaces are classified by their plane's normal: upward
//! (`n_z ≥ 0.17`, slopes under 80°) is `RoofSurface`; downward at the
//! model's lowest height (within the scale) is `GroundSurface`, elsewhere
//! `OuterCeilingSurface`; the rest `WallSurface`. The shell is oriented
//! outwards, as CityJSON requires.

use std::path::Path;

use serde_json::json;

use super::Assembled;
use crate::exact::Number;
use crate::mesh::{WriteError, WriteErrorKind, write_file_atomically};
use crate::scaffold::{PointId, Scaffold};

/// The `transform` scale of written CityJSON: 1 mm for models in metres.
pub const CITYJSON_SCALE: f64 = 0.001;

/// Least upward normal component of a roof (sin 10°: slopes under 80°).
const ROOF_MIN_NZ: f64 = 0.17;

/// Writes the model as a CityJSON 2.0 file with one building `id`.
///
/// # Errors
/// A [`WriteError`] when the file cannot be written (nothing is left behind).
pub fn write_cityjson<N: Number>(
    path: &Path,
    scaffold: &Scaffold<N>,
    assembled: &Assembled,
    id: &str,
) -> Result<(), WriteError> {
    let text =
        serde_json::to_string(&document(scaffold, assembled, id)).map_err(|e| WriteError {
            path: path.to_path_buf(),
            kind: WriteErrorKind::Io(e.into()),
        })?;
    write_file_atomically(path, text.as_bytes())
}

fn document<N: Number>(
    scaffold: &Scaffold<N>,
    assembled: &Assembled,
    id: &str,
) -> serde_json::Value {
    let mut order: Vec<PointId> = Vec::new();
    let mut index = std::collections::HashMap::new();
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
    let surfaces: Vec<Vec<Vec<usize>>> = assembled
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
        .map(|v| scaffold.vertices[v.index()].point.to_f64())
        .collect();
    let lowest = [0, 1, 2].map(|i| positions.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min));
    let vertices: Vec<[i64; 3]> = positions
        .iter()
        .map(|p| [0, 1, 2].map(|i| ((p[i] - lowest[i]) / CITYJSON_SCALE).round() as i64))
        .collect();
    let values: Vec<usize> = assembled
        .polygons
        .iter()
        .map(|p| semantic(scaffold, p, &positions, &index, lowest[2]))
        .collect();
    json!({
        "type": "CityJSON",
        "version": "2.0",
        "transform": { "scale": [CITYJSON_SCALE, CITYJSON_SCALE, CITYJSON_SCALE], "translate": lowest },
        "metadata": { "referenceSystem": null },
        "CityObjects": {
            id: {
                "type": "Building",
                "attributes": { "generator": format!("structura {}", env!("CARGO_PKG_VERSION")) },
                "geometry": [{
                    "type": "Solid",
                    "lod": "2.2",
                    "boundaries": [surfaces],
                    "semantics": {
                        "surfaces": [
                            { "type": "RoofSurface" },
                            { "type": "WallSurface" },
                            { "type": "GroundSurface" },
                            { "type": "OuterCeilingSurface" }
                        ],
                        "values": [values]
                    }
                }]
            }
        },
        "vertices": vertices
    })
}

/// 0 roof, 1 wall, 2 ground, 3 outer ceiling (indices into the semantic surfaces).
fn semantic<N: Number>(
    scaffold: &Scaffold<N>,
    p: &super::OutputPolygon,
    positions: &[[f64; 3]],
    index: &std::collections::HashMap<PointId, usize>,
    lowest: f64,
) -> usize {
    let (normal, _) = scaffold.planes[p.plane.index()].to_f64();
    // The polygon's orientation may be opposite to its plane's.
    let ring: Vec<[f64; 3]> = p.outer.iter().map(|v| positions[index[v]]).collect();
    let mut newell = [0.0; 3];
    for k in 0..ring.len() {
        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
        newell[0] += (a[1] - b[1]) * (a[2] + b[2]);
        newell[1] += (a[2] - b[2]) * (a[0] + b[0]);
        newell[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    let dot = normal[0] * newell[0] + normal[1] * newell[1] + normal[2] * newell[2];
    let nz = if dot < 0.0 { -normal[2] } else { normal[2] };
    let top = ring.iter().map(|q| q[2]).fold(f64::NEG_INFINITY, f64::max);
    if nz >= ROOF_MIN_NZ {
        0
    } else if nz <= -ROOF_MIN_NZ {
        if top - lowest <= CITYJSON_SCALE { 2 } else { 3 }
    } else {
        1
    }
}
