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
  # eps_s 2e-5 (an RMS of 0.45% of the model size) separates the canopy's three arcs; the paper's
  # default 0.0025 (an RMS of 5%) fits the whole canopy by one patch, 4% of its diagonal away.
  "$rotpatch" run input.obj --out run --eps-s 0.00002 --fabricate --units m
  "$rotpatch" report run
)
rm -rf "$out" && mv "$out.tmp" "$out"
echo "demo: wrote $out/input.obj (built-in C1 canopy, input units: metres) and the run:"
echo "      $out/run/quadmesh.obj, patches.json, layout.json, report.json, pictures/ (input units)"
echo "      $out/run/fab/: assembly.step, step/, sheets/*.dxf, schedule.{csv,json,md} (mm)"
echo "      $out/run/report.html: the report to open in a browser"
