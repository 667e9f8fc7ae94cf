"""Shared fixtures of the Python tests: paths, the CLI binary, small meshes."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "fixtures"
LOD2 = ROOT.parent / "shared" / "data" / "lod2"
NOISY_GABLE = FIXTURES / "noisy-gable.off"
ROTTERDAM = LOD2 / "cjio-rotterdam_subset.city.json"


@pytest.fixture(scope="session")
def rotterdam() -> pathlib.Path:
    """The Rotterdam tile of ../shared/data/lod2 (16 row houses); its tests
    are skipped when the shared data is absent, as the Rust tests are."""
    if not ROTTERDAM.is_file():
        pytest.skip(f"{ROTTERDAM} is absent")
    return ROTTERDAM


@pytest.fixture(scope="session")
def structura_bin() -> str:
    """The structura binary to compare with, from STRUCTURA_BIN (which
    ``make python-test`` sets): a hard failure when missing, never a skip."""
    path = os.environ.get("STRUCTURA_BIN")
    if not path:
        pytest.fail("STRUCTURA_BIN is not set: point it at the structura binary (make python-test does)")
    if not os.access(path, os.X_OK):
        pytest.fail(f"STRUCTURA_BIN={path} is not an executable")
    return path


def run_cli(binary: str, *args: object, code: int = 0) -> subprocess.CompletedProcess:
    """Runs the CLI, failing the test with its stderr unless it exits with ``code``."""
    done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == code, f"structura {args} exited with {done.returncode}: {done.stderr}"
    return done


def read_json_lines(path: pathlib.Path) -> list:
    """The records of a JSON-lines file."""
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def write_off(path: pathlib.Path, vertices: np.ndarray, triangles: np.ndarray) -> None:
    """Writes a triangle mesh as an OFF file."""
    lines = ["OFF", f"{len(vertices)} {len(triangles)} 0"]
    lines += [" ".join(repr(float(x)) for x in v) for v in vertices]
    lines += ["3 " + " ".join(str(int(i)) for i in t) for t in triangles]
    path.write_text("\n".join(lines) + "\n")


def edge_uses(triangles: np.ndarray) -> dict:
    """How many triangles use each directed edge."""
    uses: dict = {}
    for t in triangles.tolist():
        for a, b in zip(t, t[1:] + t[:1]):
            uses[(a, b)] = uses.get((a, b), 0) + 1
    return uses
