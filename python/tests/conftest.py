"""Shared pieces of the Python tests (run under ctest with PYTHONPATH=build/python,
ROTPATCH_CLI=build/cli/rotpatch and ROTPATCH_EXAMPLE=python/examples/run_and_fabricate.py)."""
import os
import subprocess

import numpy as np
import pytest

CLI = os.environ.get("ROTPATCH_CLI", "rotpatch")
EXAMPLE = os.environ.get("ROTPATCH_EXAMPLE", "")


def cli(*args, cwd=None):
    """The CLI's exit code, stdout and stderr."""
    return subprocess.run([CLI, *args], capture_output=True, text=True, cwd=cwd)


def grid_mesh(point, nu, nv):
    """Triangles of the grid point(u, v), u, v in [0, 1] with nu x nv cells: V (n, 3), F (m, 3)."""
    u, v = np.meshgrid(np.linspace(0, 1, nu + 1), np.linspace(0, 1, nv + 1))
    V = point(u.ravel(), v.ravel())
    a = (np.arange(nv)[:, None] * (nu + 1) + np.arange(nu)[None, :]).ravel()
    b, c, d = a + 1, a + nu + 2, a + nu + 1
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return V, F.astype(np.int64)


def cylinder(radius=2.0, height=1.5, angle=2 * np.pi / 3, nu=36, nv=18):
    """A third of a cylinder about the z axis (metres): the exact surface is x^2 + y^2 = R^2."""
    return grid_mesh(lambda u, v: np.stack([radius * np.cos(angle * u),
                                            radius * np.sin(angle * u), height * v], 1), nu, nv)


def sphere_cap(radius=3.0, polar=0.6, n=24):
    """A cap of the sphere |p| = R about the z axis, polar angle up to `polar` (metres), meshed
    as a square grid mapped onto it (so not itself a grid of revolution)."""
    def point(u, v):
        x, y = (2 * u - 1) * np.tan(polar) / np.sqrt(2), (2 * v - 1) * np.tan(polar) / np.sqrt(2)
        p = np.stack([x, y, np.ones_like(x)], 1)
        return radius * p / np.linalg.norm(p, axis=1, keepdims=True)
    return grid_mesh(point, n, n)


def face_shapes(V, faces):
    """Per quad its edge lengths, diagonals and twist (signed volume of its corners): equal for
    faces that are congruent by a rigid motion that keeps the corner order."""
    p = V[faces[:, :4]]
    edges = np.linalg.norm(np.roll(p, -1, axis=1) - p, axis=2)
    diagonals = np.stack([np.linalg.norm(p[:, 2] - p[:, 0], axis=1),
                          np.linalg.norm(p[:, 3] - p[:, 1], axis=1)], 1)
    twist = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0])
    return np.column_stack([edges, diagonals, twist])


@pytest.fixture(scope="session")
def rotpatch_module():
    import rotpatch
    return rotpatch
