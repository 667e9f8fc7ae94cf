"""Errors are exceptions of structura's hierarchy (or TypeError and
ValueError for arrays of the wrong kind), with the CLI's messages; no
input crashes the interpreter."""

from __future__ import annotations

import numpy as np
import pytest
import structura
from conftest import NOISY_GABLE


@pytest.fixture(scope="module")
def gable():
    return structura.read(NOISY_GABLE)


def test_the_hierarchy():
    for e in [structura.InputError, structura.ParamsError, structura.NoModelError, structura.TimeLimitError]:
        assert issubclass(e, structura.StructuraError)
    assert issubclass(structura.StructuraError, Exception)
    assert issubclass(structura.ParamsError, ValueError)


def test_a_missing_file_is_an_input_error_naming_it(tmp_path):
    missing = tmp_path / "missing.off"
    with pytest.raises(structura.InputError, match="missing.off: cannot read the file"):
        structura.read(missing)


def test_a_malformed_file_is_an_input_error_naming_it(tmp_path):
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n")
    with pytest.raises(structura.InputError, match=r"bad\.off:line 4: malformed number 'zero'"):
        structura.read(bad)
    with pytest.raises(structura.InputError, match="unknown mesh format"):
        structura.read(tmp_path / "mesh.txt")


def test_cityjson_buildings_must_be_picked(rotterdam):
    # In Python's words: id=, not the command line's --id.
    with pytest.raises(structura.InputError, match="16 buildings .*pick one with id=$"):
        structura.read(rotterdam)
    with pytest.raises(structura.InputError, match="no-such-id"):
        structura.read(rotterdam, id="no-such-id")
    with pytest.raises(structura.InputError, match="names a CityJSON building"):
        structura.read(NOISY_GABLE, id="x")


@pytest.mark.parametrize(
    "params, message",
    [
        ({"importanc": 0.01}, "unknown field `importanc`, expected one of `k_ring`"),
        ({"selection": {"time_limit": 5}}, "unknown field `time_limit`"),
        ({"ground": "up"}, "unknown variant `up`"),
        ({"importance": "high"}, "invalid type"),
    ],
)
def test_unknown_or_mistyped_params_are_params_errors(gable, params, message):
    with pytest.raises(structura.ParamsError, match=message):
        structura.simplify(*gable, **params)


@pytest.mark.parametrize(
    "params, name",
    [
        ({"importance": 2.0}, "importance = 2 is out of range: in \\(0, 1\\)"),
        ({"k_ring": 0}, "k_ring = 0"),
        ({"distance": {"absolute": -1.0}}, "distance.absolute = -1"),
        ({"selection": {"lambda_fitting": 1.5}}, "selection.lambda_fitting = 1.5"),
    ],
)
def test_params_out_of_range_are_params_errors(gable, params, name):
    with pytest.raises(structura.ParamsError, match="parameter " + name):
        structura.simplify(*gable, **params)


def test_a_flat_open_sheet_has_no_model():
    x, y = np.meshgrid(np.arange(5.0), np.arange(5.0))
    vertices = np.column_stack([x.ravel(), y.ravel(), np.zeros(25)])
    quads = [(i * 5 + j, i * 5 + j + 1, i * 5 + j + 6, i * 5 + j + 5) for i in range(4) for j in range(4)]
    triangles = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    with pytest.raises(structura.StructuraError):
        structura.simplify(vertices, triangles)


def test_garbage_is_a_structura_error_not_a_crash():
    rng = np.random.default_rng(7)
    for _ in range(3):
        vertices = rng.random((20, 3))
        triangles = rng.integers(0, 20, (30, 3))
        try:
            model = structura.simplify(vertices, triangles, selection={"time_limit_seconds": 1})
        except structura.StructuraError:
            continue
        assert model.certificate["valid"]
    one = np.eye(3)
    for triangles in [[[0, 1, 2]], [[0, 1, 2], [0, 2, 1]]]:
        with pytest.raises(structura.StructuraError):
            structura.simplify(one, triangles)


def test_bad_values_in_the_arrays_are_input_errors(gable):
    vertices, triangles = gable
    beyond = triangles.copy()
    beyond[3, 1] = len(vertices)
    with pytest.raises(structura.InputError, match="face 3 refers to vertex 1134"):
        structura.simplify(vertices, beyond)
    nan = vertices.copy()
    nan[5, 2] = np.nan
    with pytest.raises(structura.InputError, match="vertex 5 has a non-finite coordinate"):
        structura.simplify(nan, triangles)
    with pytest.raises(structura.InputError, match="no valid face"):
        structura.simplify(np.zeros((3, 3)), [[0, 1, 2]])
    with pytest.raises(structura.InputError):
        structura.simplify(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))


@pytest.mark.parametrize(
    "vertices, triangles, error, message",
    [
        (np.zeros((4, 2)), [[0, 1, 2]], ValueError, r"vertices must be an \(n, 3\) array, not of shape \(4, 2\)"),
        (np.zeros(12), [[0, 1, 2]], ValueError, "vertices must be an"),
        (np.zeros((4, 3)), [0, 1, 2], ValueError, "triangles must be an"),
        (np.zeros((4, 3)), [[0, 1, 2, 3]], ValueError, "triangles must be an"),
        (np.zeros((4, 3)), [[0.0, 1.0, 2.0]], TypeError, "triangles must hold integers"),
        (np.zeros((4, 3)), [[True, False, True]], TypeError, "triangles must hold integers"),
        ([["a", "b", "c"]], [[0, 1, 2]], TypeError, "vertices must hold numbers"),
        (np.zeros((4, 3)), [[0, -1, 2]], ValueError, "triangles holds the index -1"),
        (np.zeros((4, 3)), [[0, 2**33, 2]], ValueError, "below 2\\^32"),
        ([[0, 0], [1, 0, 0]], [[0, 1, 2]], ValueError, "inhomogeneous"),
    ],
)
def test_arrays_of_the_wrong_shape_or_kind(vertices, triangles, error, message):
    with pytest.raises(error, match=message):
        structura.simplify(vertices, triangles)


def test_the_module_says_the_version_of_the_library_it_is_built_from(structura_bin):
    from conftest import run_cli

    assert run_cli(structura_bin, "--version").stdout.split() == ["structura", structura.__version__]


def test_every_parameter_is_listed_with_its_default_and_range():
    listed = {p["name"]: p for p in structura.params()}
    assert listed["importance"]["default"] == 0.01
    assert listed["importance"]["range"] == "in (0, 1)"
    assert listed["selection.method"]["default"] == "auto"
    assert all(p["doc"] for p in listed.values())
    # What the listing says is what simplify refuses.
    with pytest.raises(structura.ParamsError, match="importance"):
        structura.simplify(np.zeros((3, 3)), np.array([[0, 1, 2]]), importance=1.0)
