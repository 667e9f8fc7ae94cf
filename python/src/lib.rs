//! `structura._structura`: the extension module behind the Python package
//! `structura` (`python/structura/__init__.py`, which documents the API
//! users see and turns array-likes into the arrays taken here).
//!
//! Every function does what a `structura` command does, through the same
//! library calls: files are read by [`structura::input::load_input`],
//! arrays go through the same hygiene as a file ([`structura::mesh::clean`]),
//! and a result that fails its certificate is refused, as `structura
//! simplify` refuses it. The work runs with the GIL released, so threads
//! (and Dask workers with several threads) run buildings side by side.
//!
//! Errors are the Python exceptions of `structura` (`src/errors.rs`), whose
//! messages are the CLI's.

mod arrays;
mod batch;
mod errors;
mod model;

use std::path::PathBuf;

use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use structura::input::load_input;
use structura::params::Params;

use errors::{InputError, ParamsError};

/// Simplifies the mesh `vertices` (n × 3 float64) and `triangles` (m × 3
/// int64) with `params`, a dict of [`Params`] fields (nested ones as
/// dicts; absent fields keep their defaults, unknown ones are refused),
/// into a dict of the model's fields (see [`model::Model::into_py`]).
#[pyfunction]
#[pyo3(signature = (vertices, triangles, params = None))]
fn simplify<'py>(
    py: Python<'py>,
    vertices: PyReadonlyArray2<'py, f64>,
    triangles: PyReadonlyArray2<'py, i64>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let params = parse_params(params)?;
    let polygons = arrays::polygon_mesh(&vertices, &triangles)?;
    let model = py.detach(|| model::Model::simplify(&polygons, &params));
    model?.into_py(py)
}

/// The mesh of `path` (a mesh file, or the building `id` of a CityJSON
/// file: the only one when `id` is None) after hygiene, as `(vertices,
/// triangles)` arrays.
#[pyfunction]
#[pyo3(signature = (path, id = None))]
fn read<'py>(py: Python<'py>, path: PathBuf, id: Option<&str>) -> PyResult<arrays::Arrays<'py>> {
    let input = py
        .detach(|| load_input(&path, id, usize::MAX))
        .map_err(|e| InputError::new_err(python_words(&e)))?;
    Ok(arrays::to_numpy(py, &input.cleaned.mesh))
}

/// An input error as Python callers name things: a tile of several
/// buildings asks for `id=`, not the command line's `--id`.
fn python_words(e: &structura::io::InputError) -> String {
    match e {
        structura::io::InputError::Ambiguous { path, count, first } => format!(
            "{}: {count} buildings ({}{}): pick one with id=",
            path.display(),
            first.join(", "),
            if *count > first.len() { ", …" } else { "" }
        ),
        other => other.to_string(),
    }
}

/// [`Params`] from a dict of its fields, as a JSON parameter file is
/// read (serde's message names an unknown field), then validated.
pub(crate) fn parse_params(params: Option<&Bound<'_, PyDict>>) -> PyResult<Params> {
    let params: Params = match params {
        None => Params::default(),
        Some(dict) => {
            let value: serde_json::Value = pythonize::depythonize(dict.as_any())
                .map_err(|e| ParamsError::new_err(e.to_string()))?;
            serde_json::from_value(value).map_err(|e| ParamsError::new_err(e.to_string()))?
        }
    };
    params
        .validate()
        .map_err(|e| ParamsError::new_err(e.to_string()))?;
    Ok(params)
}

/// The SHA-256 of `params` (a dict of [`Params`] fields, validated), as
/// `structura batch`'s report lines record it.
#[pyfunction]
#[pyo3(signature = (params = None))]
fn params_sha256(params: Option<&Bound<'_, PyDict>>) -> PyResult<String> {
    Ok(structura::tools::batch::params_sha256(&parse_params(
        params,
    )?))
}

/// Every parameter with its default, range and what it does
/// ([`structura::params::describe`]), as a list of dicts.
#[pyfunction]
fn params(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    Ok(pythonize::pythonize(py, &structura::params::describe())?)
}

/// The module: the functions above; the exceptions are `structura`'s own.
#[pymodule]
fn _structura(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simplify, m)?)?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(batch::read_buildings, m)?)?;
    m.add_function(wrap_pyfunction!(batch::write_cityjson, m)?)?;
    m.add_function(wrap_pyfunction!(params_sha256, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
