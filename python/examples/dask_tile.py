"""Models every building of a tile on a Dask cluster, as ``structura batch`` does.

    python dask_tile.py TILE -o OUT.city.json [--report REPORT.jsonl]
        [--scheduler ADDRESS | --workers N] [--split auto|none|components]
        [--params PARAMS.json] [--crs EPSG:CODE] [--timing TIMING.json]

TILE is what ``structura batch`` takes: a CityJSON or CityJSONSeq file, a
directory of meshes, or a mesh of many buildings. The buildings are read
here (:func:`structura.read_buildings`), each one is simplified in a task
on the cluster (``Client(ADDRESS)`` with ``--scheduler``, else a local
cluster of N worker processes of one thread each). Every building's line
goes into the JSON-lines report as its task finishes, the lines
``structura batch --report`` writes (``index``, ``id``, ``origin``,
``status``, ``error`` with ``kind`` and ``message``, ``seconds``,
``times_seconds``, ``counts``, ``certificate``, ``model``, ``repairs``,
``params_sha256``, ``input``), so ``structura batch --resume`` takes the
models from it; a line per building on stderr says how far it is. Then
the certified models go into one CityJSON file in input order
(:func:`structura.write_cityjson`), with the buildings' attributes, the
input's reference system and the parameters, as ``structura batch``
writes it. A building that fails is reported and left out; one whose
certificate the file's grid breaks gets a second line saying so, as in
``structura batch``. The report is OUT.city.json.report.jsonl unless
named. ``--timing`` writes ``{"seconds": ...}``, the time of reading,
mapping, gathering and writing, the cluster's start-up left out (for
``structura bench --python``).

The workers need ``structura`` installed, not this file: it is sent to
them (as a script's functions, or by ``Client.upload_file`` when imported).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from typing import Any, Optional

import structura
from distributed import Client, LocalCluster, as_completed

# The kinds of ``structura batch``'s report (its exit codes' meanings).
FAILURE_KINDS = {
    structura.InputError: "bad_input",
    structura.ParamsError: "bad_input",
    structura.NoModelError: "no_model",
    structura.TimeLimitError: "time_out",
}


def model_building(index: int, building: structura.Building, params: dict) -> tuple:
    """Simplifies one building (a task on a worker).

    Returns its report line and its :class:`structura.Model`, or None in
    place of the model when it failed (the line says why)."""
    line: dict[str, Any] = {
        "index": index,
        "id": building.id,
        "origin": building.origin,
        "status": "error",
    }
    # What batch's lines record of the run: the parameters and the input.
    manifest = {"params_sha256": structura.params_sha256(**params), "input": building.input}
    if building.repairs is not None:
        manifest["repairs"] = building.repairs
    start = time.perf_counter()
    if building.error is not None:
        line["error"] = {"kind": "bad_input", "message": building.error}
        line["seconds"] = 0.0
        return {**line, **manifest}, None
    try:
        model = structura.simplify(building.vertices, building.triangles, **params)
    except structura.StructuraError as e:
        kind = next((k for c, k in FAILURE_KINDS.items() if isinstance(e, c)), "failed")
        line["error"] = {"kind": kind, "message": str(e)}
        line["seconds"] = time.perf_counter() - start
        return {**line, **manifest}, None
    line["status"] = "ok"
    line["seconds"] = time.perf_counter() - start
    line.update(figures(model))
    line["model"] = model.building_model()
    return {**line, **manifest}, model


def figures(model: structura.Model) -> dict:
    """A model's times, counts and certificate as ``structura batch`` reports them."""
    counts = model.report["counts"]
    times = model.report["times_seconds"]
    stages = ["analysis", "scaffold", "arrangement", "coverage", "selection", "assembly"]
    certificate = {k: v for k, v in model.certificate.items() if k != "valid"}
    return {
        "times_seconds": [times[s] for s in stages],
        "counts": {
            "input_faces": counts["input_faces"],
            "supporting_planes": counts["supporting_planes"],
            "candidates": counts["candidates"],
            "output_polygons": counts["output_polygons"],
            "output_triangles": counts["output_triangles"],
            "components": max(model.components, default=-1) + 1,
            "volume": model.certificate["report"]["volume"],
            "selection_proven_optimal": counts["selection_proven_optimal"],
            "selection_answer": model.report["selection"]["answer"],
        },
        "certificate": certificate,
    }


def run(
    client: Client,
    tile: str,
    output: str,
    report: str,
    split: str = "auto",
    params: Optional[dict] = None,
    crs: Optional[str] = None,
) -> list:
    """Models the buildings of ``tile`` on ``client``'s cluster, writes the
    CityJSON ``output`` and the JSON-lines ``report``, and returns the
    report's lines in input order."""
    if __name__ != "__main__":
        # Imported (not run as a script, whose functions travel by value):
        # the workers import model_building from this file.
        client.upload_file(__file__)
    buildings = structura.read_buildings(tile, split=split)
    futures = client.map(
        model_building,
        range(len(buildings)),
        buildings,
        params=params or {},
        pure=False,
    )
    results: list = [None] * len(buildings)
    failed = 0
    with open(report, "w", encoding="utf-8") as out:
        for done, future in enumerate(as_completed(futures), start=1):
            line, model = future.result()
            results[line["index"]] = (line, model)
            out.write(json.dumps(line) + "\n")
            out.flush()
            failed += line["status"] != "ok"
            failure = f", {line['id']} failed" if line["status"] != "ok" else ""
            print(f"{done}/{len(buildings)} buildings, {failed} failed{failure}", file=sys.stderr)
        models = [(line["id"], model) for line, model in results if model is not None]
        # The input's reference system where the buildings that name one
        # share it (as structura batch carries it over).
        systems = {b.reference_system for b in buildings if b.reference_system}
        crs = crs or (systems.pop() if len(systems) == 1 else None)
        attributes = {b.id: b.attributes for b in buildings if b.attributes}
        left_out = structura.write_cityjson(output, models, crs=crs, attributes=attributes, params=params or {})
        lines = [line for line, _ in results]
        for i, line in enumerate(lines):
            if line["id"] in left_out:
                # Certified, but not as written (exit code 7 of structura
                # simplify): a second line, as batch appends it.
                error = {"kind": "not_certified_as_written", "message": left_out[line["id"]]}
                keep = ("index", "id", "origin", "input", "repairs")
                lines[i] = {
                    **{k: line[k] for k in keep if k in line},
                    "status": "error",
                    "error": error,
                    "seconds": 0.0,
                }
                out.write(json.dumps(lines[i]) + "\n")
    return lines


def main(argv: Optional[list] = None) -> int:
    """The command line (see the module documentation), with the exit codes
    of ``structura batch``: 0 every building modelled, 6 some failed, 3 the
    input cannot be read, 1 any other failure."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tile", help="CityJSON(Seq) file, directory of meshes, or mesh")
    parser.add_argument("-o", "--output", required=True, help="the CityJSON file to write")
    parser.add_argument("--report", help="the JSON-lines report (default: OUTPUT.report.jsonl)")
    parser.add_argument("--scheduler", help="a running Dask scheduler's address")
    parser.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    parser.add_argument("--split", default="auto", choices=["auto", "none", "components"])
    parser.add_argument("--params", help="a JSON file of parameters (structura's Params)")
    parser.add_argument("--crs", help="EPSG:CODE or an OGC URL, written into the CityJSON")
    parser.add_argument("--timing", help="a JSON file to write the run's seconds into")
    args = parser.parse_args(argv)
    report = args.report or args.output + ".report.jsonl"
    params = {}
    if args.params:
        with open(args.params, encoding="utf-8") as f:
            params = json.load(f)
    if args.scheduler:
        cluster = contextlib.nullcontext(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, processes=True, threads_per_worker=1)
    with cluster as address, Client(address) as client:
        start = time.perf_counter()
        try:
            lines = run(client, args.tile, args.output, report, args.split, params, args.crs)
        except structura.StructuraError as e:
            print(f"error: {e}", file=sys.stderr)
            return 3 if isinstance(e, structura.InputError) else 1
        seconds = time.perf_counter() - start
    if args.timing:
        with open(args.timing, "w", encoding="utf-8") as f:
            json.dump({"seconds": seconds}, f)
    failed = [line for line in lines if line["status"] != "ok"]
    print(f"{len(lines) - len(failed)} of {len(lines)} buildings modelled -> {args.output}")
    for line in failed:
        print(f"  {line['id']}: {line['error']['message']}", file=sys.stderr)
    return 6 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
