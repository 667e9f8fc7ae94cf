"""structura.read and structura.simplify on bundled meshes, against the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
import structura
from conftest import NOISY_GABLE, edge_uses, run_cli


@pytest.fixture(scope="module")
def gable():
    """The noisy gable house's arrays and its model."""
    vertices, triangles = structura.read(NOISY_GABLE)
    return vertices, triangles, structura.simplify(vertices, triangles)


def test_read_gives_the_cleaned_mesh_as_arrays(gable):
    vertices, triangles, _ = gable
    assert vertices.dtype == np.float64 and vertices.shape == (1134, 3)
    assert triangles.dtype == np.int64 and triangles.shape == (2186, 3)
    assert triangles.min() == 0 and triangles.max() == len(vertices) - 1


def test_the_model_is_closed_and_consistently_oriented(gable):
    _, _, model = gable
    uses = edge_uses(model.triangles)
    # Every edge used exactly twice, once in each direction.
    assert all(n == 1 for n in uses.values())
    assert all((b, a) in uses for a, b in uses)
    assert model.vertices.shape == (len(np.unique(model.triangles)), 3)
    assert model.certificate["valid"] is True
    assert model.certificate["report"]["watertight"] and model.certificate["outward"]


def test_polygons_are_rings_on_the_vertices(gable):
    _, _, model = gable
    assert len(model.polygons) == len(model.surfaces) == len(model.components) == 7
    used = {i for polygon in model.polygons for ring in polygon for i in ring}
    assert used == set(range(len(model.vertices)))
    assert all(len(ring) >= 3 for polygon in model.polygons for ring in polygon)
    # Two roofs, four walls and the ground plane added below the open house.
    assert sorted(model.surfaces) == ["GroundSurface"] + ["RoofSurface"] * 2 + ["WallSurface"] * 4
    assert set(model.components) == {0}


def test_counts_and_certificate_are_the_clis(gable, structura_bin, tmp_path):
    _, _, model = gable
    report = tmp_path / "r.json"
    run_cli(structura_bin, "simplify", NOISY_GABLE, "-o", tmp_path / "x.obj", "--report", report)
    cli = json.loads(report.read_text())
    assert model.report["counts"]["output_polygons"] == cli["counts"]["output_polygons"] == 7
    # Every count the model reports is the CLI's (which may report more).
    counts = model.report["counts"]
    assert {name: cli["counts"][name] for name in counts} == counts
    assert model.report["params"] == cli["params"]
    assert {k: v for k, v in model.certificate.items() if k != "valid"} == cli["certificate"]
    assert set(model.report["times_seconds"]) == set(cli["times_seconds"])


def test_array_likes_give_the_same_model(gable):
    vertices, triangles, model = gable
    again = structura.simplify(vertices.tolist(), triangles.astype(np.int32))
    np.testing.assert_array_equal(again.vertices, model.vertices)
    np.testing.assert_array_equal(again.triangles, model.triangles)
    assert again.polygons == model.polygons


def unaligned(a):
    """``a`` copied into a buffer at an address one byte off its item size,
    as an array unpickled from a larger buffer may be."""
    raw = bytearray(a.nbytes + 1)
    b = np.frombuffer(raw, dtype=a.dtype, count=a.size, offset=1).reshape(a.shape)
    b[...] = a
    assert not b.flags.aligned
    return b


def test_unaligned_arrays_give_the_same_model(gable):
    vertices, triangles, model = gable
    again = structura.simplify(unaligned(vertices), unaligned(triangles.astype(np.int64)))
    np.testing.assert_array_equal(again.vertices, model.vertices)
    assert again.polygons == model.polygons
    # Past the wrapper, the extension refuses them rather than read them.
    with pytest.raises(ValueError, match="not aligned"):
        structura._structura.simplify(unaligned(vertices), triangles.astype(np.int64), {})


def test_params_reach_the_pipeline(gable):
    vertices, triangles, _ = gable
    model = structura.simplify(
        vertices, triangles, importance=0.05, distance={"absolute": 0.1}, ground="lowest"
    )
    params = model.report["params"]
    assert params["importance"] == 0.05 and params["distance"] == {"absolute": 0.1}
    assert params["ground"] == "lowest"
    # Fields not given keep their defaults.
    assert params["selection"]["time_limit_seconds"] == 60.0
    with pytest.raises(structura.TimeLimitError, match="time limit"):
        structura.simplify(vertices, triangles, selection={"time_limit_seconds": 1e-9})


def test_a_cityjson_building_is_read_by_its_id(structura_bin, rotterdam, tmp_path):
    ident = "{64A9018E-4F56-47CD-941F-43F6F0C4285B}"
    vertices, triangles = structura.read(rotterdam, id=ident)
    model = structura.simplify(vertices, triangles)
    report = tmp_path / "r.json"
    run_cli(structura_bin, "simplify", rotterdam, "--id", ident, "-o", tmp_path / "x.obj", "--report", report)
    cli = json.loads(report.read_text())
    assert cli["counts"]["input_faces"] == len(triangles)
    assert len(model.polygons) == cli["counts"]["output_polygons"]
    assert model.certificate["valid"]
