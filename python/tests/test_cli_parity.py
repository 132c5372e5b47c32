"""The module against the CLI it wraps, on the built-in canopy: the same quad mesh, report and
configuration as `rotpatch run`, and the example script's schedule totals."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import rotpatch
from conftest import EXAMPLE, cli

sys.path.insert(0, os.path.dirname(EXAMPLE))
from run_and_fabricate import read_obj  # noqa: E402


def read_quads(path):
    """Vertices and faces of quadmesh.obj as the CLI wrote it."""
    v, f = [], []
    for line in open(path):
        if line.startswith("v "):
            v.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            f.append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    width = max(len(x) for x in f)
    return np.array(v), np.array([x + [-1] * (width - len(x)) for x in f])


@pytest.fixture(scope="module")
def canopy(tmp_path_factory):
    """The built-in canopy (metres, 1000 triangles), run by the CLI and by the module."""
    d = tmp_path_factory.mktemp("canopy")
    mesh = str(d / "canopy.obj")
    assert cli("example", "canopy", "--triangles", "1000", "--out", mesh).returncode == 0
    run = cli("-q", "run", mesh, "--out", str(d / "run"), "--units", "m")
    assert run.returncode == 0, run.stderr
    V, F = read_obj(mesh)
    return {"dir": d, "mesh": mesh, "result": rotpatch.run(V, F, units="m", name=mesh)}


def test_run_gives_the_cli_quad_mesh_report_and_config(canopy):
    r, d = canopy["result"], canopy["dir"] / "run"
    qv, qf = read_quads(str(d / "quadmesh.obj"))
    assert r.vertices.shape == qv.shape and np.array_equal(r.faces, qf)
    np.testing.assert_allclose(r.vertices, qv, rtol=0, atol=1e-12 * np.ptp(qv, axis=0).max())
    cli_report = json.load(open(d / "report.json"))
    for key in ("n_p", "n_f", "k_f", "n_t", "r", "eps_s", "max_deviation", "rms_deviation",
                "deviation"):
        assert r.report[key] == cli_report[key], key
    assert r.config == json.load(open(d / "config.json"))
    assert r.patches == json.load(open(d / "patches.json"))["patches"]


def test_fabricate_gives_the_cli_classes(canopy, tmp_path):
    fab = rotpatch.fabricate(canopy["result"])
    c = cli("-q", "fabricate", str(canopy["dir"] / "run"), "--out", str(tmp_path / "fab"),
            "--units", "m")
    assert c.returncode == 0, c.stderr
    parts = json.load(open(tmp_path / "fab" / "parts.json"))
    assert parts["units"] == fab.units == "mm" and fab.input_unit_mm == 1000
    assert {c["id"]: c["count"] for c in parts["classes"]} == {c["id"]: c["count"] for c in fab.classes}


def test_the_example_prints_the_schedule_totals(canopy):
    p = subprocess.run([sys.executable, EXAMPLE, canopy["mesh"], "--units", "m"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    fab = rotpatch.fabricate(canopy["result"])
    t = fab.totals
    assert f"panels {t['panels']} in {t['panel_classes']} classes" in p.stdout
    assert "congruence verified" in p.stdout
