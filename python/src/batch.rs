//! Many buildings: the jobs of `structura batch` read into arrays, and
//! models written as one CityJSON file, so that any scheduler (Dask) can
//! map `simplify` over a tile in between.

use std::collections::HashMap;
use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use structura::assembly::cityjson::{BuildingModel, Carried, ReferenceSystem};
use structura::tools::batch::{Output, Split, jobs, write_models};

use crate::arrays::to_numpy;
use crate::errors::{InputError, ParamsError, StructuraError};

/// The buildings of `path` as `structura batch` lists them (a directory
/// of meshes and CityJSON files, a CityJSON or CityJSONSeq file, or a
/// mesh cut by `split`: `auto`, `none`, `components`, or the footprints
/// of the file `footprints`, each taking the triangles within
/// `footprint_margin` of it), each loaded after hygiene: a dict of `id`,
/// `origin`, `vertices` and `triangles`, or of `id`, `origin` and
/// `error` (the message) for a building that cannot be loaded.
#[pyfunction]
#[pyo3(signature = (path, split = "auto", footprints = None, footprint_margin = 0.5))]
pub fn read_buildings<'py>(
    py: Python<'py>,
    path: PathBuf,
    split: &str,
    footprints: Option<PathBuf>,
    footprint_margin: f64,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    if !(footprint_margin >= 0.0 && footprint_margin.is_finite()) {
        let message =
            format!("footprint_margin must be finite and at least 0, not {footprint_margin}");
        return Err(ParamsError::new_err(message));
    }
    let split = match (split, footprints) {
        (_, Some(f)) => Split::Footprints(f, footprint_margin),
        ("auto", None) => Split::Auto,
        ("none", None) => Split::None,
        ("components", None) => Split::Components,
        (other, None) => {
            let message = format!("split takes auto, none or components, not {other:?}");
            return Err(ParamsError::new_err(message));
        }
    };
    let loaded = py.detach(|| {
        jobs(&path, &split).map(|jobs| {
            let meshes = jobs.iter().map(|j| j.load(usize::MAX)).collect::<Vec<_>>();
            (jobs, meshes)
        })
    });
    let (jobs, meshes) = loaded.map_err(|e| InputError::new_err(e.to_string()))?;
    let mut out = Vec::with_capacity(jobs.len());
    for (job, mesh) in jobs.iter().zip(meshes) {
        let dict = PyDict::new(py);
        dict.set_item("id", &job.id)?;
        dict.set_item("origin", &job.origin)?;
        dict.set_item("input", pythonize::pythonize(py, &job.input())?)?;
        dict.set_item("repairs", pythonize::pythonize(py, &job.repairs())?)?;
        dict.set_item("attributes", pythonize::pythonize(py, &job.attributes())?)?;
        dict.set_item("reference_system", job.reference_system())?;
        match mesh {
            Ok(mesh) => {
                let (vertices, triangles) = to_numpy(py, &mesh);
                dict.set_item("vertices", vertices)?;
                dict.set_item("triangles", triangles)?;
            }
            Err(e) => dict.set_item("error", e.to_string())?,
        }
        out.push(dict);
    }
    Ok(out)
}

/// Writes `(id, model)` pairs, each model a dict of `positions`,
/// `polygons`, `surfaces` and `components` (a `BuildingModel`), as one
/// CityJSON 2.0 file with a `Building` per pair, in `crs` (`EPSG:CODE`
/// or an OGC URL) when given, certified as written, as `structura batch`
/// writes its output ([`structura::tools::batch::write_models`]): a building
/// whose certificate rounding to the file's grid breaks is left out and
/// the rest written again. Returns the `(id, message)` of those left out.
///
/// `attributes` (`{id: dict}`) are written on the buildings, and with
/// `params` (a dict of parameters, as `simplify` takes them) the file's
/// `metadata["+structura"]` records the tool and the parameters, as
/// `structura batch` carries them over.
#[pyfunction]
#[pyo3(signature = (path, models, crs = None, attributes = None, params = None))]
pub fn write_cityjson(
    py: Python<'_>,
    path: PathBuf,
    models: Vec<(String, Bound<'_, PyDict>)>,
    crs: Option<&str>,
    attributes: Option<&Bound<'_, PyDict>>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<(String, String)>> {
    let crs: Option<ReferenceSystem> = crs
        .map(ReferenceSystem::of_file)
        .transpose()
        .map_err(|e| ParamsError::new_err(format!("{e}")))?;
    let attributes: HashMap<String, serde_json::Map<String, serde_json::Value>> = match attributes {
        Some(a) => pythonize::depythonize(a.as_any())
            .map_err(|e| ParamsError::new_err(format!("attributes: {e}")))?,
        None => HashMap::new(),
    };
    let lineage = params
        .map(|p| crate::parse_params(Some(p)))
        .transpose()?
        .map(|p| p.lineage());
    let carried = Carried {
        reference_system: crs,
        transform: None,
        attributes,
        lineage,
    };
    let buildings = models
        .into_iter()
        .map(|(id, model)| {
            let model: BuildingModel = pythonize::depythonize(model.as_any()).map_err(|e| {
                ParamsError::new_err(format!("the model of {id:?} is no building model: {e}"))
            })?;
            model
                .validate()
                .map_err(|e| ParamsError::new_err(format!("the model of {id:?}: {e}")))?;
            Ok((id, model))
        })
        .collect::<PyResult<Vec<_>>>()?;
    py.detach(|| {
        let left_out = write_models(&Output::File(path), &buildings, &carried).map_err(failed)?;
        Ok(left_out
            .into_iter()
            .map(|(id, failure)| (id, failure.message))
            .collect())
    })
}

fn failed(e: impl std::fmt::Display) -> PyErr {
    StructuraError::new_err(e.to_string())
}
