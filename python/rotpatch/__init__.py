"""rotpatch: free-form surfaces approximated by untrimmed rotational patches (Liu, Xie, Lee,
Wang, Pietroni, ACM TOG 2025), carried to congruent fabrication parts. numpy in, numpy out.

    import numpy as np, rotpatch
    result = rotpatch.run(V, F, tolerance="1%", units="m")  # V: (n, 3) float, F: (m, 3|4) int
    result.vertices, result.faces, result.rows     # the seamless quad mesh, patch and row per face
    fab = rotpatch.fabricate(result)               # parts in mm, congruence classes
    ok, report = rotpatch.verify(fab)
    rotpatch.export(fab, "fab")                    # STEP, DXF sheets, schedules (mm)

Options are those of `rotpatch run` (`rotpatch.options()` lists them, as `rotpatch config
--print` does): as a keyword, an option's flag name (`eps_s` for --eps-s, `target_faces`,
`units`, `tol`, `frame`) or the last part of its key when that is unique; in `options=`, its key
(`{"segmentation.eps_s": 1e-4}`). Lengths are in the input's units, fabrication in millimetres,
the thresholds of the method normalised (longest bounding-box edge 1), as in the CLI
(docs/python.md).

Errors raise rotpatch.InputError (also a ValueError) for bad input or options and
rotpatch.Error (a RuntimeError) when the method fails, with the messages of the CLI; Ctrl-C
raises KeyboardInterrupt. The work runs without the GIL.
"""

import warnings as _warnings

from . import _rotpatch
from ._rotpatch import Error, Fabrication, InputError, RunResult, __version__

__all__ = ["run", "fit", "fabricate", "verify", "export", "options", "Error", "InputError",
           "RunResult", "Fabrication", "__version__"]


def _merge(options, kwargs):
    merged = dict(options or {})
    for key, value in kwargs.items():
        if key in merged:
            raise InputError(f"{key}: given twice")
        merged[key] = value
    return merged


def run(V, F, tolerance=None, *, options=None, progress=None, name="mesh", **kwargs):
    """The whole method on a surface mesh, as `rotpatch run` (paper Sections 3-4).

    V: (n, 3) vertices in the input's units (any real dtype). F: (m, 3) triangles or (m, 4)
    quads, 0-based (wider polygons padded with -1). tolerance: as the CLI's --tolerance, the
    closeness wanted both ways: "1%" of the bounding-box diagonal (the default, also for None),
    a length with a unit ("20mm", "0.02m"; the input's unit is `units`, default mm), a bare
    number (a length in the input's unit), or 0 for none. With a tolerance, eps_s is searched
    for the most repetition within it; an explicit eps_s runs once at that value, as in the CLI.
    progress: optional callable(stage, fraction), called with the GIL from the run's threads;
    returning False stops the run (KeyboardInterrupt). name: the mesh's name in messages.
    Other keywords and `options`: options of `rotpatch run`.

    Returns a RunResult: vertices (k, 3) float64 and faces (f, 4) int64 of the quad mesh in the
    input's units (faces with fewer corners padded with -1); rows (f, 2) int64, per face its
    patch id and row (-1, -1 for transition faces); patches (patches.json's list), report
    (report.json as a dict), config (config.json: every option as used), converged (every patch
    within eps_s), tolerance_met, and warnings (also issued as Python warnings).
    """
    result = _rotpatch.run(V, F, tolerance, _merge(options, kwargs), progress, name)
    for w in result.warnings:
        _warnings.warn(w, stacklevel=2)
    return result


def fit(V, F, *, corners=None, name="mesh"):
    """The similarity metrics of paper Section 3.1, as `rotpatch fit --json`: a dict with
    delta_g (normalised units; None when the face normals determine no axis), axis_point and
    axis_direction (input units) and uniqueness; for a disk with four corners (corners: four
    vertex indices of V in order along the boundary, or by default the four sharpest boundary
    turns) also delta_b (mean squared distance of the patch samples, normalised), corners,
    delta_b_samples, delta_b_other_orientation and the patch (axis, angles, profile control
    points in input units); otherwise patch_note says why there is no delta_b."""
    return _rotpatch.fit(V, F, corners, name)


def fabricate(source, *, options=None, name="mesh", **kwargs):
    """Congruent parts of a quad mesh, as `rotpatch fabricate`: source is a RunResult (its
    units and fabrication options come with it), (V, F), (V, F, rows) or a path (a run
    directory or a mesh file). Keywords: the [fabrication] options, e.g. units ("m", "cm",
    "mm"), scale, tol (mm), frame ("none", "square", "diagonal"), depth (mm), panels
    ("bilinear", "rotational"), allow_mirror. Returns a Fabrication with classes, parts and
    totals (the schedule's) and units."""
    return _rotpatch.fabricate(source, _merge(options, kwargs), name)


def verify(fabrication):
    """Re-checks every class member against its prototype, as `rotpatch verify`: fabrication
    is a Fabrication or a FABDIR written by rotpatch.export or `rotpatch fabricate`. Returns
    (True or False, report) with classes_checked, members_checked, max_residual_mm and
    violations (one line each)."""
    return _rotpatch.verify(fabrication)


def export(fabrication, dir, *, options=None, **kwargs):
    """Writes the fabrication files (parts.json, schedule.csv, frame.obj, model.json) and the
    exports (STEP, DXF sheets, schedules, assembly view) into dir (created), as `rotpatch
    fabricate` and `rotpatch export` do. Keywords: the [export] options (step, dxf, view,
    sheet_width_mm, material, thickness, ...). Returns what was written: files (relative to
    dir), totals, sheets, sheet_yield, unplaced_parts, step_prototypes, step_instances,
    failed_parts and clashes (the CLI exits 1 when failed_parts is not 0)."""
    result = _rotpatch.export(fabrication, str(dir), _merge(options, kwargs))
    if result["failed_parts"]:
        _warnings.warn(f"{dir}: {result['failed_parts']} parts could not be built "
                       "(listed in checks.json)", stacklevel=2)
    return result


def options():
    """Every option: key, flag, name (the keyword), default, paper section and help, as
    `rotpatch config --print` lists them."""
    return _rotpatch.options()
