#!/usr/bin/env bash
# The main job on a built-in example surface: the C1 canopy (rotational patches swept along
# tangent arcs, paper Section 4.2, in metres) through `rotpatch run --fabricate` (quad mesh,
# congruent parts, STEP, DXF sheets, schedules) and `rotpatch report`; writes under out/demo/.
set -euo pipefail
rotpatch=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
out=$2
rm -rf "$out.tmp" && mkdir -p "$out.tmp"
# Inside the staging directory with relative names, so that messages, input.json and
# report.html name input.obj and run/, never the staging directory.
(
  cd "$out.tmp"
  "$rotpatch" example canopy --triangles 6000 --out input.obj
  # The default run: the tolerance search for the largest repetition within 1% of the diagonal,
  # both ways, with the boundary kept (it settles on the canopy's three arcs, eps_s 1.7e-5).
  "$rotpatch" run input.obj --out run --fabricate --units m
  "$rotpatch" report run
)
rm -rf "$out" && mv "$out.tmp" "$out"
echo "demo: wrote $out/input.obj (built-in C1 canopy, input units: metres) and the run:"
echo "      $out/run/quadmesh.obj, patches.json, layout.json, report.json, pictures/ (input units)"
echo "      $out/run/fab/: assembly.step, step/, sheets/*.dxf, schedule.{csv,json,md} (mm)"
echo "      $out/run/report.html: the report to open in a browser"
