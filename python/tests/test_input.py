"""Bad input and options: rotpatch.InputError (a ValueError) with one line, as the CLI says it,
raised before any work is done."""
import numpy as np
import pytest

import rotpatch
from conftest import cli, cylinder


@pytest.fixture(scope="module")
def mesh():
    return cylinder(nu=8, nv=4)


def raises_one_line(pattern, call, *args, **kwargs):
    with pytest.raises(rotpatch.InputError, match=pattern) as e:
        call(*args, **kwargs)
    message = str(e.value)
    assert message and "\n" not in message, message
    return message


def test_the_classes_of_the_errors():
    assert issubclass(rotpatch.InputError, rotpatch.Error)
    assert issubclass(rotpatch.InputError, ValueError)
    assert issubclass(rotpatch.Error, RuntimeError)
    assert not issubclass(rotpatch.Error, ValueError)


def test_the_version_is_the_cli_version():
    assert cli("--version").stdout.strip() == "rotpatch " + rotpatch.__version__


@pytest.mark.parametrize("call", [rotpatch.run, rotpatch.fit])
def test_arrays_of_the_wrong_shape_or_type(mesh, call):
    V, F = mesh
    raises_one_line(r"^V: expected an array of shape \(n, 3\), got shape \(\d+, 2\)$", call, V[:, :2], F)
    raises_one_line(r"^V: expected an array of shape \(n, 3\), got shape \(\d+,\)$", call, V.ravel(), F)
    raises_one_line(r"^F: expected an array of shape \(m, 3\) or \(m, 4\), got shape \(\d+, 2\)$",
                    call, V, F[:, :2])
    raises_one_line(r"^F: expected integer vertex indices, got dtype float64$", call, V, F.astype(float))
    raises_one_line(r"^V: expected numbers, got dtype <U", call, V.astype(str), F)


@pytest.mark.parametrize("call", [rotpatch.run, rotpatch.fit])
def test_empty_arrays(mesh, call):
    V, F = mesh
    raises_one_line(r"^V: no vertices$", call, np.zeros((0, 3)), F)
    raises_one_line(r"^F: no faces$", call, V, np.zeros((0, 3), dtype=np.int64))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_vertex_that_is_not_finite(mesh, bad):
    V, F = mesh
    V = V.copy()
    V[7, 1] = bad
    raises_one_line(r"^V: vertex 7 is not finite \((nan|inf|-inf)\)$", rotpatch.run, V, F)


def test_indices_out_of_range(mesh):
    V, F = mesh
    raises_one_line(rf"^F: face 0 names vertex {len(V)} of {len(V)}$", rotpatch.run, V,
                    np.array([[0, 1, len(V)]]))
    raises_one_line(r"^F: face 1 names vertex -2 of", rotpatch.run, V, np.array([[0, 1, 2], [0, -2, 1]]))
    raises_one_line(r"^F: face 0 has fewer than 3 vertices$", rotpatch.run, V, np.array([[0, 1, -1]]))


def test_unknown_options_and_bad_values(mesh):
    V, F = mesh
    m = raises_one_line(r"^unknown option 'eps_z'", rotpatch.run, V, F, eps_z=1e-4)
    assert "did you mean eps_s" in m
    raises_one_line(r"^eps_s: must be above 0 and at most 1, got -1$", rotpatch.run, V, F, eps_s=-1)
    raises_one_line(r"^eps_s: must be finite, got nan$", rotpatch.run, V, F, eps_s=float("nan"))
    raises_one_line(r"^target_faces: expected an integer, got 10.5$", rotpatch.run, V, F, target_faces=10.5)
    raises_one_line(r"^symmetry: expected one of none, auto, x, y, z", rotpatch.run, V, F, symmetry="w")
    raises_one_line(r"^tolerance: tolerance 'ten': expected", rotpatch.run, V, F, tolerance="ten")
    raises_one_line(r"^tolerance: .*must be below 100%", rotpatch.run, V, F, tolerance="100%")
    raises_one_line(r"^tolerance: given twice$", rotpatch.run, V, F,
                    tolerance="1%", options={"tolerance": "2%"})
    raises_one_line(r"^pictures.enabled: an option of the CLI only", rotpatch.run, V, F,
                    options={"pictures.enabled": False})


def test_a_tolerance_as_large_as_the_surface_is_refused(mesh):
    V, F = mesh  # diagonal about 3.6
    raises_one_line(r"^cyl: tolerance '5' is not below the input's diagonal \(3\.", rotpatch.run, V, F,
                    tolerance=5, name="cyl")


def test_options_of_the_wrong_function(mesh):
    V, F = mesh
    raises_one_line(r"^eps_s: an option of rotpatch.run \(segmentation.eps_s\), not of rotpatch.fabricate$",
                    rotpatch.fabricate, (V, F), eps_s=1e-4)
    raises_one_line(r"^units: expected m, cm or mm, got \"furlong\"$", rotpatch.fabricate, (V, F),
                    units="furlong")
    raises_one_line(r"^fabricate: expected a run result, \(V, F\), \(V, F, rows\) or a path, got <class 'int'>$",
                    rotpatch.fabricate, 3)
    raises_one_line(r"^rows: expected an integer array of shape \(%d, 2\)" % len(F), rotpatch.fabricate,
                    (V, F, np.zeros((3, 2), dtype=int)))
    raises_one_line(r"^verify: expected a Fabrication or a FABDIR path", rotpatch.verify, 3)


def test_a_missing_directory_is_the_cli_message(tmp_path):
    missing = str(tmp_path / "nothing")
    c = cli("verify", missing)
    assert c.returncode == 2
    with pytest.raises(rotpatch.InputError) as e:
        rotpatch.verify(missing)
    assert "rotpatch: " + str(e.value) == c.stderr.strip()


def test_every_option_has_a_key_default_and_help():
    table = rotpatch.options()
    keys = [o["key"] for o in table]
    assert len(keys) == len(set(keys)) > 100
    byname = {o["name"]: o for o in table if o["name"]}
    assert byname["eps_s"]["key"] == "segmentation.eps_s"
    assert byname["tolerance"]["default"] == "1%"
    assert byname["units"]["default"] == "mm"
    assert all(o["help"] for o in table)


def test_a_mesh_in_two_pieces_is_refused_with_the_cli_message(mesh, tmp_path):
    V, F = mesh
    V2, F2 = np.vstack([V, V + [10.0, 0, 0]]), np.vstack([F, F + len(V)])
    path = str(tmp_path / "two.obj")
    with open(path, "w") as f:
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V2)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in F2)
    c = cli("run", path, "--out", str(tmp_path / "out"))
    assert c.returncode == 2
    message = raises_one_line(r"component", rotpatch.run, V2, F2, name=path)
    assert "rotpatch: " + message == c.stderr.strip()
