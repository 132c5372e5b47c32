"""run, fit, fabricate, verify and export on surfaces of revolution made with numpy: the quads
lie on the exact surface within the tolerance, the rows are congruent, the report describes the
arrays returned."""
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import rotpatch
from conftest import cli, cylinder, face_shapes, sphere_cap


def diagonal(V):
    return np.linalg.norm(V.max(axis=0) - V.min(axis=0))


@pytest.fixture(scope="module")
def cyl():
    V, F = cylinder()
    t0 = time.perf_counter()
    result = rotpatch.run(V, F, tolerance="0.5%", units="m", target_faces=600, name="cylinder")
    return {"V": V, "F": F, "result": result, "seconds": time.perf_counter() - t0}


def check_result(V, F, r, distance, fraction):
    """The checks every run passes: arrays, report and rows agree; quads on the exact surface."""
    faces, rows, report = r.faces, r.rows, r.report
    assert r.vertices.dtype == np.float64 and r.vertices.shape[1] == 3
    assert faces.dtype == np.int64 and faces.shape[1] == 4 and faces.min() >= 0
    assert faces.max() < len(r.vertices)
    assert report["n_f"] == len(faces) and rows.shape == (len(faces), 2)
    assert report["n_p"] == len(r.patches) >= 1
    transition = rows[:, 0] < 0
    assert np.all(rows[transition] == -1) and np.all(rows[~transition] >= 0)
    assert report["n_t"] == transition.sum()
    assert report["k_f"] == len({tuple(x) for x in rows[~transition]})
    assert {int(p) for p in rows[~transition, 0]} <= {p["id"] for p in r.patches}
    # Every vertex on the exact surface, within the tolerance asked for (of the diagonal).
    d = diagonal(V)
    off = np.abs(distance(r.vertices))
    assert r.tolerance_met and report["deviation"]["hausdorff"] <= fraction
    assert off.max() <= fraction * d, (off.max(), fraction * d)
    # Congruent rows: each row's faces have the same edges, diagonals and twist.
    shapes = face_shapes(r.vertices, faces)
    scale = np.array([d] * 6 + [d ** 3])
    for key in {tuple(x) for x in rows[~transition]}:
        same = shapes[np.all(rows == key, axis=1)]
        assert np.all(np.abs(same - same[0]) <= 1e-9 * scale), key
    return off.max() / d


def test_a_cylinder_gives_congruent_quads_on_the_cylinder(cyl):
    r = cyl["result"]
    worst = check_result(cyl["V"], cyl["F"], r, lambda p: np.hypot(p[:, 0], p[:, 1]) - 2.0, 0.005)
    # A cylinder is one rotational patch, most of it in congruent rows (with the boundary
    # kept, the faces along its straight sides become transition faces).
    assert r.report["n_p"] == 1 and r.report["r"] > 0.7
    assert worst < 0.005 and r.converged and not r.warnings
    assert r.config["fabrication"]["units"] == "m" and r.config["options"]["tolerance"] == "0.5%"


def test_a_sphere_cap_gives_congruent_quads_on_the_sphere():
    V, F = sphere_cap()
    r = rotpatch.run(V, F, tolerance="1%", units="m")
    check_result(V, F, r, lambda p: np.linalg.norm(p, axis=1) - 3.0, 0.01)
    assert r.report["r"] > 0.5


def test_a_tolerance_as_a_length_in_the_input_unit():
    V, F = cylinder(nu=24, nv=12)
    r = rotpatch.run(V, F, tolerance=0.01)  # 10 mm on a surface in metres (bare number: its unit)
    assert r.config["options"]["tolerance"] == "0.01"
    assert r.report["deviation"]["hausdorff"] * diagonal(V) <= 0.01


def test_fit_of_a_cylinder_in_any_position():
    V, F = cylinder()
    q, _ = np.linalg.qr(np.random.default_rng(4).normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    fit = rotpatch.fit(V @ q.T + [5.0, -2.0, 1.0], F)
    assert fit["delta_g"] < 1e-6
    assert abs(abs(np.dot(fit["axis_direction"], q[:, 2])) - 1) < 1e-5
    # The axis goes through the moved origin.
    p = np.array(fit["axis_point"]) - [5.0, -2.0, 1.0]
    assert np.linalg.norm(p - np.dot(p, q[:, 2]) * q[:, 2]) < 1e-3


def test_fabricate_verify_and_export(cyl, tmp_path):
    r = cyl["result"]
    fab = rotpatch.fabricate(r)  # the run's units (m) come with it
    assert fab.units == "mm" and fab.input_unit_mm == 1000
    t = fab.totals
    assert t["panels"] == r.report["n_f"] == sum(c["count"] for c in fab.classes if c["kind"] == "panel")
    # A class per row at most, and one per transition face at most.
    assert t["panel_classes"] <= r.report["k_f"] + r.report["n_t"]
    assert len(fab.parts) == len({p["id"] for p in fab.parts})
    assert {p["class"] for p in fab.parts} == {c["id"] for c in fab.classes}
    ok, report = rotpatch.verify(fab)
    assert ok and not report["violations"] and report["members_checked"] >= t["panels"]
    out = tmp_path / "fab"
    written = rotpatch.export(fab, out, step=False, view=False)
    assert "schedule.json" in written["files"] and (out / "parts.json").exists()
    assert written["failed_parts"] == 0 and written["totals"]["panels"] == t["panels"]
    assert cli("verify", str(out)).returncode == 0
    assert rotpatch.verify(out)[0]
    # The same quad mesh as (V, F, rows) gives the same classes, and so do cm scaled by 100.
    again = rotpatch.fabricate((r.vertices, r.faces, r.rows), units="m")
    assert again.totals == t
    scaled = rotpatch.fabricate(r, units="cm", scale=100)
    assert scaled.input_unit_mm == 10 and scaled.totals == t


def test_progress_is_reported_and_false_stops_the_run():
    V, F = cylinder(nu=24, nv=12)
    seen = []
    rotpatch.run(V, F, eps_s=1e-4, progress=lambda stage, fraction: seen.append((stage, fraction)))
    assert len({s for s, _ in seen}) >= 3, seen
    assert all(0.0 <= f <= 1.0 for _, f in seen)
    with pytest.raises(KeyboardInterrupt, match="interrupted"):
        rotpatch.run(V, F, eps_s=1e-4, progress=lambda s, f: False)

    def fails(stage, fraction):
        raise ZeroDivisionError("from the callback")
    with pytest.raises(ZeroDivisionError, match="from the callback"):
        rotpatch.run(V, F, eps_s=1e-4, progress=fails)


def test_ctrl_c_stops_the_run():
    V, F = cylinder(nu=24, nv=12)
    sent = []

    def ctrl_c_once(stage, fraction):
        if not sent:
            sent.append(stage)
            os.kill(os.getpid(), signal.SIGINT)  # seen at the run's next report on this thread
    with pytest.raises(KeyboardInterrupt, match="interrupted"):
        rotpatch.run(V, F, eps_s=1e-4, progress=ctrl_c_once)
    assert sent


def test_the_gil_is_released_while_it_runs(cyl):
    V, F = cyl["V"], cyl["F"]
    done = threading.Event()
    worker = threading.Thread(
        target=lambda: (rotpatch.run(V, F, eps_s=1e-4, threads=1), done.set()))
    worker.start()
    t0 = last = time.perf_counter()
    gap = 0.0
    while not done.is_set() and worker.is_alive():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    seconds = time.perf_counter() - t0
    worker.join()
    assert done.is_set()
    # Held by the run, the GIL would stop this loop for the whole run: one gap as long as it.
    assert seconds > 0.2 and gap < 0.5 * seconds, (gap, seconds)


def test_runs_in_threads_at_once_give_the_results_of_runs_one_after_the_other():
    meshes = [cylinder(nu=24, nv=12), sphere_cap(n=16)]
    alone = [rotpatch.run(V, F, 0, eps_s=1e-4) for V, F in meshes]
    together = [None] * len(meshes)

    def go(i):
        together[i] = rotpatch.run(*meshes[i], 0, eps_s=1e-4)
    threads = [threading.Thread(target=go, args=(i,)) for i in range(len(meshes))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
        assert np.array_equal(a.rows, b.rows) and a.report["n_f"] == b.report["n_f"]


def test_fit_is_the_cli_fit_and_a_cylinder_patch_fits_exactly(tmp_path):
    V, F = cylinder()
    path = tmp_path / "cylinder.obj"
    path.write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V) +
                    "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in F))
    c = cli("fit", str(path), "--json")
    assert c.returncode == 0, c.stderr
    j = json.loads(c.stdout)
    fit = rotpatch.fit(V, F)
    for key in ("delta_g", "uniqueness", "corners", "delta_b", "delta_b_samples",
                "delta_b_other_orientation"):
        assert fit[key] == j[key], key
    assert list(fit["axis_direction"]) == j["axis"]["direction"]
    assert fit["patch"]["angle1"] == j["patch"]["angle1"]
    # The four corners of the grid, detected; the patch is the cylinder itself.
    n = len(V)
    assert sorted(fit["corners"]) == [0, 36, n - 37, n - 1]
    assert fit["delta_b"] < 1e-12
    assert rotpatch.fit(V, F, corners=[0, 36, n - 1, n - 37])["delta_b"] == fit["delta_b"]
    with pytest.raises(rotpatch.InputError, match=r"^mesh: corner 99999 is not a vertex index"):
        rotpatch.fit(V, F, corners=[0, 36, n - 1, 99999])
    with pytest.raises(rotpatch.InputError, match=r"^corners: expected four vertex indices, got 3$"):
        rotpatch.fit(V, F, corners=[0, 1, 2])
