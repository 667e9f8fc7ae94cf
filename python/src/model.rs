//! A simplified, certified model as plain data for Python.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{Value, json};
use structura::assembly::cityjson::BuildingModel;
use structura::certify::Certificate;
use structura::mesh::{Cleaned, PolygonMesh, clean};
use structura::pipeline::params::Params;
use structura::pipeline::simplify::{Counts, Simplified, simplify};

use crate::arrays::n_by_3;
use crate::errors::{InputError, NoModelError, raise};

/// What `structura.simplify` returns (the Python `Model`'s fields).
pub struct Model {
    /// Vertices, polygons (rings of vertex indices, outer first), their
    /// semantic surfaces and components: what CityJSON is written from.
    building: BuildingModel,
    /// The certified triangles, on the same vertices.
    triangles: Vec<[i64; 3]>,
    /// Parameters, times and counts, as `structura simplify --report` writes them.
    report: Value,
    /// The serialised [`Certificate`] with `valid`.
    certificate: Value,
}

impl Model {
    /// Cleans the mesh, simplifies it and checks the certificate, as
    /// `structura simplify` does.
    ///
    /// # Errors
    /// `InputError` when hygiene leaves no mesh, the pipeline's error
    /// ([`raise`]), and `NoModelError` for a result that is not certified.
    pub fn simplify(mesh: &PolygonMesh, params: &Params) -> PyResult<Model> {
        let cleaned = clean(mesh)
            .map_err(|kind| InputError::new_err(format!("vertices and triangles: {kind}")))?;
        let result = simplify(&cleaned.mesh, params).map_err(raise)?;
        if !result.certificate.is_valid() {
            return Err(NoModelError::new_err(not_certified(&result.certificate)));
        }
        Ok(Model::new(&result, &cleaned, params))
    }

    fn new(s: &Simplified, cleaned: &Cleaned, params: &Params) -> Model {
        let building = BuildingModel::of(&s.scaffold, &s.assembled);
        // Both number the vertices in first use over the polygons' rings.
        debug_assert_eq!(building.positions, s.mesh.positions);
        let mut certificate = serde_json::to_value(&s.certificate).expect("certificates serialise");
        certificate["valid"] = Value::Bool(s.certificate.is_valid());
        Model {
            building,
            triangles: s
                .mesh
                .triangles
                .iter()
                .map(|t| t.map(|v| i64::from(v.0)))
                .collect(),
            report: report(s, cleaned, params),
            certificate,
        }
    }

    /// The model as a dict of NumPy arrays, lists and dicts: `vertices`,
    /// `polygons`, `surfaces` (CityJSON's names), `components`,
    /// `triangles`, `report`, `certificate`.
    pub fn into_py(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let b = self.building;
        let dict = PyDict::new(py);
        dict.set_item("vertices", n_by_3(py, b.positions.into_iter()))?;
        dict.set_item("polygons", b.polygons)?;
        dict.set_item("surfaces", pythonize::pythonize(py, &b.surfaces)?)?;
        dict.set_item("components", b.components)?;
        dict.set_item("triangles", n_by_3(py, self.triangles.into_iter()))?;
        dict.set_item("report", pythonize::pythonize(py, &self.report)?)?;
        dict.set_item("certificate", pythonize::pythonize(py, &self.certificate)?)?;
        Ok(dict)
    }
}

/// What `structura simplify --report` writes, but for the input and
/// output names: parameters, times in seconds, counts, the partition's
/// size and the selection's parts; and what hygiene changed.
fn report(s: &Simplified, cleaned: &Cleaned, params: &Params) -> Value {
    let t = &s.times;
    json!({
        "params": params,
        "hygiene": cleaned.counts,
        "times_seconds": {
            "analysis": t.analysis.as_secs_f64(),
            "scaffold": t.scaffold.as_secs_f64(),
            "arrangement": t.arrangement.as_secs_f64(),
            "coverage": t.coverage.as_secs_f64(),
            "selection": t.selection.as_secs_f64(),
            "assembly": t.assembly.as_secs_f64(),
        },
        "counts": Counts::of(s, &cleaned.mesh),
        "partition": s.partition,
        "selection": {
            "method": params.selection.method,
            "answer": s.selection.answer,
            "energy": s.selection.energy,
            "optimal": s.selection.optimal,
            "labelling": s.labelling,
        },
        "selection_parts": s.selection.parts,
    })
}

/// The CLI's refusal of a result that fails its certificate.
fn not_certified(c: &Certificate) -> String {
    format!("the result is not certified ({})", c.verdict())
}
