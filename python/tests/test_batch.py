"""structura.read_buildings and structura.write_cityjson."""

from __future__ import annotations

import json

import numpy as np
import pytest
import structura
from conftest import NOISY_GABLE, write_off


@pytest.fixture(scope="module")
def two_houses(tmp_path_factory):
    """An OFF file of two noisy gable houses 50 m apart: two components."""
    vertices, triangles = structura.read(NOISY_GABLE)
    shifted = vertices + [50.0, 0.0, 0.0]
    path = tmp_path_factory.mktemp("mesh") / "pair.off"
    write_off(path, np.vstack([vertices, shifted]), np.vstack([triangles, triangles + len(vertices)]))
    return path


def test_a_cityjson_tile_gives_every_building(rotterdam):
    buildings = structura.read_buildings(rotterdam)
    assert len(buildings) == 16
    assert len({b.id for b in buildings}) == 16
    for b in buildings:
        assert b.error is None and b.origin.endswith(f"building {b.id}")
        assert b.vertices.shape[1] == 3 and b.triangles.shape[1] == 3
        np.testing.assert_array_equal(structura.read(rotterdam, id=b.id)[1], b.triangles)


def test_a_mesh_is_split_by_components(two_houses):
    auto = structura.read_buildings(two_houses)
    assert [b.id for b in auto] == ["pair-1", "pair-2"]
    assert [len(b.triangles) for b in auto] == [2186, 2186]
    np.testing.assert_allclose(auto[1].vertices - auto[0].vertices, [[50.0, 0.0, 0.0]] * 1134)
    assert [b.id for b in structura.read_buildings(two_houses, split="components")] == ["pair-1", "pair-2"]
    whole = structura.read_buildings(two_houses, split="none")
    assert [(b.id, len(b.triangles)) for b in whole] == [("pair", 4372)]


def test_a_directory_gives_a_building_per_mesh(two_houses, tmp_path):
    (tmp_path / "a.off").write_bytes(NOISY_GABLE.read_bytes())
    (tmp_path / "b.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n")
    (tmp_path / "notes.txt").write_text("not a mesh")
    a, b = structura.read_buildings(tmp_path)
    assert (a.id, a.error, len(a.triangles)) == ("a", None, 2186)
    # A building that cannot be loaded says why and has no arrays.
    assert b.id == "b" and b.vertices is None and "b.off" in b.error and "no valid face" in b.error


def test_bad_inputs_and_splits(tmp_path):
    with pytest.raises(structura.InputError, match="missing"):
        structura.read_buildings(tmp_path / "missing.city.json")
    with pytest.raises(structura.InputError, match="no mesh"):
        structura.read_buildings(tmp_path)
    with pytest.raises(structura.ParamsError, match="split takes auto, none or components"):
        structura.read_buildings(NOISY_GABLE, split="planes")


def test_models_are_written_as_one_cityjson_file(two_houses, tmp_path):
    models = [(b.id, structura.simplify(b.vertices, b.triangles)) for b in structura.read_buildings(two_houses)]
    path = tmp_path / "out.city.json"
    assert structura.write_cityjson(path, models, crs="EPSG:7415") == {}
    doc = json.loads(path.read_text())
    assert doc["type"] == "CityJSON" and doc["version"] == "2.0"
    assert doc["metadata"]["referenceSystem"] == "https://www.opengis.net/def/crs/EPSG/0/7415"
    assert [k for k, v in doc["CityObjects"].items() if v["type"] == "Building"] == ["pair-1", "pair-2"]
    scale, translate = np.array(doc["transform"]["scale"]), np.array(doc["transform"]["translate"])
    written = np.array(doc["vertices"]) * scale + translate
    for ident, model in models:
        (solid,) = doc["CityObjects"][ident]["geometry"]
        (shell,) = solid["boundaries"]
        assert len(shell) == len(model.polygons)
        rings = [written[ring] for surface in shell for ring in surface]
        expected = [model.vertices[ring] for polygon in model.polygons for ring in polygon]
        for got, want in zip(rings, expected):
            np.testing.assert_allclose(got, want, atol=0.0005 + 1e-9)
    # Read back, a building is the model it was written from.
    vertices, _ = structura.read(path, id="pair-2")
    assert len(vertices) == len(models[1][1].vertices)


def test_write_errors(tmp_path):
    vertices, triangles = structura.read(NOISY_GABLE)
    model = structura.simplify(vertices, triangles)
    with pytest.raises(structura.ParamsError, match="no reference system"):
        structura.write_cityjson(tmp_path / "x.city.json", [("a", model)], crs="WGS84")
    with pytest.raises(structura.StructuraError, match="missing"):
        structura.write_cityjson(tmp_path / "missing" / "x.city.json", [("a", model)])
    broken = structura.Model(**{**model.__dict__, "polygons": [[[0, 1, 99]]] * len(model.polygons)})
    with pytest.raises(structura.ParamsError, match=r"a ring names vertex 99 of \d+"):
        structura.write_cityjson(tmp_path / "x.city.json", [("a", broken)])
    assert not (tmp_path / "x.city.json").exists()
