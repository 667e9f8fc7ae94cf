//! NumPy arrays to meshes and back.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use structura::mesh::{PolygonMesh, TriangleMesh, VertexId};

/// The triangles of `triangles` (m × 3 vertex indices) on the positions
/// of `vertices` (n × 3), as a polygon mesh for [`structura::mesh::clean`].
///
/// # Errors
/// `ValueError` for an array that is not n × 3, or an index that is
/// negative or beyond `u32`. Indices past the last vertex and non-finite
/// coordinates are left to hygiene, which names them as in a file.
pub fn polygon_mesh(
    vertices: &PyReadonlyArray2<'_, f64>,
    triangles: &PyReadonlyArray2<'_, i64>,
) -> PyResult<PolygonMesh> {
    let positions = rows("vertices", vertices, Ok)?;
    let triangles = rows("triangles", triangles, |i| {
        u32::try_from(i)
            .map(VertexId)
            .map_err(|_| format!("holds the index {i}: indices are 0-based and below 2^32"))
    })?;
    Ok(PolygonMesh::from_triangles(&TriangleMesh {
        positions,
        triangles,
    }))
}

/// The rows of an n × 3 array, each entry converted by `convert`.
fn rows<T: numpy::Element + Copy, U: Copy + Default>(
    name: &str,
    array: &PyReadonlyArray2<'_, T>,
    convert: impl Fn(T) -> Result<U, String>,
) -> PyResult<Vec<[U; 3]>> {
    // Reading an unaligned array would be undefined behaviour (ndarray
    // checks it only in debug builds); the Python wrapper copies such
    // arrays (`np.require(..., "ALIGNED")`) before they get here.
    if !array.is_aligned() {
        let message = format!(
            "{name} is not aligned for its dtype: copy it first (np.require(a, requirements=\"ALIGNED\"))"
        );
        return Err(PyValueError::new_err(message));
    }
    let view = array.as_array();
    if view.ncols() != 3 {
        let shape = view.shape();
        let message = format!("{name} must be an (n, 3) array, not {shape:?}");
        return Err(PyValueError::new_err(message));
    }
    let bad = |m: String| PyValueError::new_err(format!("{name} {m}"));
    view.rows()
        .into_iter()
        .map(|row| {
            let mut out = [U::default(); 3];
            for (o, x) in out.iter_mut().zip(row) {
                *o = convert(*x).map_err(bad)?;
            }
            Ok(out)
        })
        .collect()
}

/// A mesh as NumPy arrays: n × 3 float64 vertices, m × 3 int64 triangles.
pub type Arrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>);

/// A triangle mesh as `(vertices, triangles)` arrays.
pub fn to_numpy<'py>(py: Python<'py>, mesh: &TriangleMesh) -> Arrays<'py> {
    let corners = mesh.triangles.iter().map(|t| t.map(|v| i64::from(v.0)));
    (
        n_by_3(py, mesh.positions.iter().copied()),
        n_by_3(py, corners),
    )
}

/// An n × 3 array of these rows.
pub fn n_by_3<'py, T: numpy::Element>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [T; 3]>,
) -> Bound<'py, PyArray2<T>> {
    let n = rows.len();
    let flat: Vec<T> = rows.flatten().collect();
    PyArray1::from_vec(py, flat)
        .reshape([n, 3])
        .expect("n × 3 entries make an n × 3 array")
}
