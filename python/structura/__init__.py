"""structura: dense building meshes in, certified piecewise-planar models out.

The Python face of the Rust library ``structura``: the same pipeline,
hygiene and certificate as the ``structura`` command line.

>>> import structura
>>> vertices, triangles = structura.read("fixtures/noisy-gable.off")
>>> model = structura.simplify(vertices, triangles, importance=0.01)
>>> len(model.polygons), model.certificate["valid"]
(7, True)

Functions:

- :func:`read` -- a mesh file, or one building of a CityJSON file, as arrays;
- :func:`simplify` -- arrays in, a certified :class:`Model` out;
- :func:`read_buildings` -- every building of a tile or directory, as
  ``structura batch`` lists them (:class:`Building`);
- :func:`write_cityjson` -- many models as one CityJSON 2.0 file;
- :func:`params` -- every parameter with its default, range and doc;
- :func:`params_sha256` -- the parameters' hash a batch report records.

``structura.__version__`` is the library's version.

Errors are :class:`StructuraError` and its subclasses, with the messages
the command line prints. The work runs without the GIL, so threads run
buildings side by side; ``examples/dask_tile.py`` maps :func:`simplify`
over a tile with ``dask.distributed``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Iterable, Optional, Sequence, Tuple

import numpy as np

__all__ = [
    "Building",
    "InputError",
    "Model",
    "NoModelError",
    "ParamsError",
    "StructuraError",
    "TimeLimitError",
    "params",
    "params_sha256",
    "read",
    "read_buildings",
    "simplify",
    "write_cityjson",
]


class StructuraError(Exception):
    """Any error of structura; the message is the command line's."""


class InputError(StructuraError):
    """The input cannot be read or used (``structura simplify`` exit code 3):
    a missing or malformed file, an unknown building, a mesh with no
    usable structure. The message names the file."""


class ParamsError(StructuraError, ValueError):
    """A parameter is unknown (serde's message names it) or out of range."""


class NoModelError(StructuraError):
    """No model was found, or the result failed its certificate (exit code 4)."""


class TimeLimitError(StructuraError):
    """The time limit (``selection={"time_limit_seconds": ...}``) passed
    before a model was found (exit code 5)."""


# After the exceptions: the extension raises them from this module.
from . import _structura  # noqa: E402

#: The version of the structura library the module is built from.
__version__: str = _structura.__version__


@dataclass(eq=False)
class Model:
    """A certified model: watertight, 2-manifold, outward, free of
    self-intersections (``certificate["valid"]`` is always true: a result
    that is not certified raises :class:`NoModelError`).

    Attributes:
        vertices: (k, 3) float64 array, the exact vertices rounded to float.
        polygons: one list of rings per polygon, each ring a list of
            vertex indices, the outer ring first, then the holes; outer
            rings run counter-clockwise seen from outside.
        triangles: (t, 3) int64 array, the polygons' exact triangulation
            (what the certificate is about).
        surfaces: each polygon's CityJSON semantic surface
            (``"RoofSurface"``, ``"WallSurface"``, ``"GroundSurface"``,
            ``"OuterCeilingSurface"``).
        components: each polygon's connected component, numbered from 0.
        report: ``params``, ``times_seconds``, ``counts``, ``partition``,
            ``selection_parts`` as ``structura simplify --report`` writes
            them, and ``hygiene`` (what cleaning the input changed).
        certificate: the certificate's figures (``report`` of the
            triangles, ``outward``, ``self_intersections``) and ``valid``.
    """

    vertices: np.ndarray
    polygons: list
    triangles: np.ndarray
    surfaces: list
    components: list
    report: dict
    certificate: dict

    def __repr__(self) -> str:
        return (
            f"Model({len(self.vertices)} vertices, {len(self.polygons)} polygons, "
            f"{len(self.triangles)} triangles)"
        )

    def building_model(self) -> dict:
        """The model as the library's ``BuildingModel`` (plain lists), what
        :func:`write_cityjson` writes."""
        return {
            "positions": self.vertices.tolist(),
            "polygons": self.polygons,
            "surfaces": self.surfaces,
            "components": self.components,
        }


@dataclass(eq=False)
class Building:
    """One building of :func:`read_buildings`: its mesh, or why it has none.

    Attributes:
        id: its id in the output (the CityJSON id, the file stem, or
            ``STEM-K`` for the K-th connected component).
        origin: where it comes from (the file, and the building or piece).
        vertices: (n, 3) float64 array after hygiene, or None.
        triangles: (m, 3) int64 array after hygiene, or None.
        error: the message when it cannot be loaded, else None.
        input: the file it comes from, as ``structura batch``'s report
            records it: ``{"file": ..., "sha256": ...}`` (None when the file
            cannot be read).
        repairs: what the CityJSON reader repaired in its surfaces (None
            when nothing, or for a mesh).
        attributes: its CityJSON attributes (None for a mesh or none).
        reference_system: its CityJSON file's ``referenceSystem`` (None when
            it names none, or for a mesh).
    """

    id: str
    origin: str
    vertices: Optional[np.ndarray] = None
    triangles: Optional[np.ndarray] = None
    error: Optional[str] = None
    input: Optional[dict] = None
    repairs: Optional[dict] = None
    attributes: Optional[dict] = None
    reference_system: Optional[str] = None


def _n_by_3(name: str, array: Any, dtype: Any) -> np.ndarray:
    """``array`` as an aligned, C-contiguous (n, 3) array of ``dtype``
    (copied when it is not: an array unpickled from a buffer, as Dask's
    workers receive them, may start at an address that is not a multiple
    of its item size).

    Raises TypeError for entries of the wrong kind and ValueError for the
    wrong shape."""
    a = np.asarray(array)
    if dtype is np.int64 and a.size and a.dtype.kind not in "iu":
        raise TypeError(f"{name} must hold integers, not {a.dtype}")
    if a.dtype.kind not in "iuf" and a.size:
        raise TypeError(f"{name} must hold numbers, not {a.dtype}")
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name} must be an (n, 3) array, not of shape {a.shape}")
    return np.require(a, dtype=dtype, requirements=["C_CONTIGUOUS", "ALIGNED"])


def simplify(vertices: Any, triangles: Any, **params: Any) -> Model:
    """Simplifies a dense triangle mesh into a certified piecewise-planar model.

    Args:
        vertices: (n, 3) array-like of float coordinates (z up).
        triangles: (m, 3) array-like of 0-based vertex indices. The mesh
            goes through the hygiene files get (duplicate vertices merged,
            degenerate and repeated triangles dropped).
        **params: fields of the library's ``Params``, nested ones as dicts,
            e.g. ``importance=0.02``, ``distance={"absolute": 0.1}``,
            ``ground="lowest"``, ``selection={"time_limit_seconds": 30}``.
            Fields not given keep their defaults.

    Returns:
        The :class:`Model`.

    Raises:
        TypeError, ValueError: arrays of the wrong kind or shape.
        ParamsError: an unknown or out-of-range parameter.
        InputError: a mesh hygiene leaves empty, or with no usable structure.
        NoModelError: no model, or a result that is not certified.
        TimeLimitError: the time limit passed.
    """
    v = _n_by_3("vertices", vertices, np.float64)
    t = _n_by_3("triangles", triangles, np.int64)
    return Model(**_structura.simplify(v, t, params))


def read(path: "str | os.PathLike[str]", id: Optional[str] = None) -> Tuple[np.ndarray, np.ndarray]:
    """Reads a mesh file (OFF, OBJ, PLY, STL) or one building of a CityJSON
    (``.json``) or CityJSONSeq (``.jsonl``) file, as ``structura simplify``
    does.

    Args:
        path: the file.
        id: the CityJSON building (needed when the file has several).

    Returns:
        ``(vertices, triangles)``: (n, 3) float64 and (m, 3) int64 arrays of
        the mesh after hygiene.

    Raises:
        InputError: the file cannot be read or has no such building; the
            message names the file.
    """
    return _structura.read(os.fspath(path), id)


def read_buildings(
    path: "str | os.PathLike[str]",
    split: str = "auto",
    footprints: "Optional[str | os.PathLike[str]]" = None,
    footprint_margin: float = 0.5,
) -> list:
    """Reads every building of a tile, as ``structura batch`` lists them.

    Args:
        path: a CityJSON or CityJSONSeq file (each ``Building`` is one), a
            directory (each mesh file is one, named by its stem, and each
            CityJSON file gives its buildings), or a mesh file of many
            buildings.
        split: how mesh files are cut: ``"auto"`` (a single mesh file by
            connected components, a directory's files whole), ``"none"``
            or ``"components"``.
        footprints: a GeoJSON or CityJSON file of footprints to cut mesh
            files by instead (each footprint's building takes the triangles
            whose centroids fall inside it, or outside every footprint but
            within ``footprint_margin`` of it, the nearest).
        footprint_margin: that margin, in model units (a wall's triangles
            straddle its footprint's outline).

    Returns:
        A list of :class:`Building`, in the batch's order; a building that
        cannot be loaded has its ``error`` set instead of arrays.

    Raises:
        InputError: the input itself cannot be read.
        ParamsError: an unknown ``split``, or a negative margin.
    """
    fp = None if footprints is None else os.fspath(footprints)
    found = _structura.read_buildings(os.fspath(path), split, fp, footprint_margin)
    return [Building(**b) for b in found]


def params() -> list:
    """Every parameter :func:`simplify` takes, as ``structura params``
    lists it: a list of dicts with ``name`` (its path: ``corners.angle_degrees``
    is ``simplify(..., corners={"angle_degrees": ...})``), ``default``,
    ``range`` (what :func:`simplify` accepts; others raise
    :class:`ParamsError`) and ``doc``.
    """
    return _structura.params()


def params_sha256(**params: Any) -> str:
    """The SHA-256 of the parameters (as :func:`simplify` takes them,
    validated), as ``structura batch``'s report lines record it: a line
    whose hash differs was made with other parameters, and ``structura
    batch --resume`` refuses it.

    Raises:
        ParamsError: an unknown or out-of-range parameter.
    """
    return _structura.params_sha256(params)


def write_cityjson(
    path: "str | os.PathLike[str]",
    models: Iterable[Tuple[str, Model]],
    crs: Optional[str] = None,
    attributes: Optional[dict] = None,
    params: Optional[dict] = None,
) -> dict:
    """Writes models as one CityJSON 2.0 file, as ``structura batch`` does:
    a ``Building`` per ``(id, model)`` pair in the order given (with a
    ``BuildingPart`` per component where a model has several), vertices on
    a 1 mm grid.

    The file is certified as written: its bytes are read back and each
    building certified on what the reader gets. A building whose
    certificate the rounding breaks is left out (and the rest written
    again), as ``structura batch`` leaves it out.

    Args:
        path: the file (written atomically: nothing is left on failure).
        models: ``(id, model)`` pairs of ids and :func:`simplify` results.
        crs: the coordinate reference system, ``EPSG:CODE`` or an OGC URL
            (or a CityJSON 1.0 URN).
        attributes: ``{id: dict}``, each building's attributes (as
            :class:`Building` carries them from its file).
        params: the parameters the models were made with (as
            :func:`simplify` takes them): recorded with the tool in the
            file's ``metadata["+structura"]``, as ``structura batch`` does.

    Returns:
        ``{id: message}`` of the buildings left out; normally empty.

    Raises:
        ParamsError: a bad ``crs`` or a model that is not one.
        StructuraError: the file cannot be written.
    """
    pairs: Sequence[Tuple[str, dict]] = [(str(i), m.building_model()) for i, m in models]
    return dict(_structura.write_cityjson(os.fspath(path), pairs, crs, attributes, params))
