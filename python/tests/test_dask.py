"""examples/dask_tile.py on a local cluster of two worker processes gives
what ``structura batch`` gives, building by building."""

from __future__ import annotations

import importlib.util
import json
import sys

import numpy as np
import pytest
from conftest import ROOT, read_json_lines, run_cli

distributed = pytest.importorskip("distributed")


def load_example():
    """The example as a module (it is a script, not part of the package)."""
    spec = importlib.util.spec_from_file_location("dask_tile", ROOT / "python" / "examples" / "dask_tile.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["dask_tile"] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        yield client


@pytest.fixture(scope="module", params=["cityjson", "district"])
def tile(request, structura_bin, tmp_path_factory):
    """A CityJSON tile of 16 buildings, and a generated mesh of three noisy
    houses, split by components."""
    if request.param == "cityjson":
        return request.getfixturevalue("rotterdam")
    path = tmp_path_factory.mktemp("district") / "district.off"
    run_cli(structura_bin, "synth", "--kind", "district", "--count", 3, "--noise", 0.02, "--open-bottom", "-o", path)
    return path


def buildings(doc: dict) -> dict:
    """Each city object's geometry with vertex indices resolved to coordinates."""
    scale, translate = np.array(doc["transform"]["scale"]), np.array(doc["transform"]["translate"])
    vertices = (np.array(doc["vertices"]) * scale + translate).round(3).tolist()

    def resolve(boundaries):
        if isinstance(boundaries, int):
            return tuple(vertices[boundaries])
        return [resolve(b) for b in boundaries]

    return {
        ident: {
            "type": o["type"],
            "children": o.get("children"),
            "geometry": [{**g, "boundaries": resolve(g["boundaries"])} for g in o.get("geometry", [])],
        }
        for ident, o in doc["CityObjects"].items()
    }


def test_dask_gives_what_structura_batch_gives(client, tile, structura_bin, tmp_path):
    example = load_example()
    dask_report = tmp_path / "dask.jsonl"
    lines = example.run(client, str(tile), str(tmp_path / "dask.city.json"), str(dask_report))
    # Exit code 6: some buildings failed, each with its error in the report.
    some_failed = any(line["status"] != "ok" for line in lines)
    cli_output, cli_report = tmp_path / "cli.city.json", tmp_path / "cli.jsonl"
    run_cli(structura_bin, "batch", tile, "-o", cli_output, "--report", cli_report, code=6 if some_failed else 0)

    # A building's last line counts (both append one for a building that
    # is not certified as written); lines come as buildings finish.
    def last_lines(path):
        last = {line["id"]: line for line in read_json_lines(path)}
        return sorted(last.values(), key=lambda line: line["index"])

    cli, ours = last_lines(cli_report), last_lines(dask_report)
    assert ours == lines and [line["index"] for line in ours] == list(range(len(cli)))
    assert [line["id"] for line in ours] == [line["id"] for line in cli]
    assert any(line["status"] == "ok" for line in ours)
    for mine, theirs in zip(ours, cli):
        assert (mine["id"], mine["status"]) == (theirs["id"], theirs["status"])
        for key in ("error", "counts", "certificate", "model", "repairs", "params_sha256", "input"):
            assert mine.get(key) == theirs.get(key), (mine["id"], key)

    dask_doc = json.loads((tmp_path / "dask.city.json").read_text())
    cli_doc = json.loads(cli_output.read_text())
    mine, theirs = buildings(dask_doc), buildings(cli_doc)
    assert list(mine) == list(theirs)
    for ident in theirs:
        assert mine[ident] == theirs[ident], ident
    assert dask_doc == cli_doc

    # batch --resume takes the Dask report's models: only the buildings
    # without one run again, and the output is batch's own.
    before = read_json_lines(dask_report)
    resumed = tmp_path / "resumed.city.json"
    code = 6 if some_failed else 0
    run_cli(structura_bin, "batch", tile, "-o", resumed, "--report", dask_report, "--resume", code=code)
    after = read_json_lines(dask_report)
    assert after[: len(before)] == before
    assert sorted(line["id"] for line in after[len(before) :]) == sorted(
        line["id"] for line in ours if "model" not in line
    )
    assert json.loads(resumed.read_text()) == cli_doc


def test_the_command_line_reports_as_structura_batch_does(client, tile, tmp_path):
    example = load_example()
    output, timing = tmp_path / "out.city.json", tmp_path / "timing.json"
    code = example.main([str(tile), "-o", str(output), "--scheduler", client.scheduler.address, "--timing", str(timing)])
    lines = read_json_lines(tmp_path / "out.city.json.report.jsonl")
    failed = [line for line in lines if line["status"] != "ok"]
    assert code == (6 if failed else 0)
    assert all(line["error"]["kind"] in ("bad_input", "no_model", "time_out", "failed") for line in failed)
    assert len(json.loads(output.read_text())["CityObjects"]) >= len(lines) - len(failed)
    assert json.loads(timing.read_text())["seconds"] > 0
    assert example.main([str(tmp_path / "missing.city.json"), "-o", str(output), "--scheduler", client.scheduler.address]) == 3
