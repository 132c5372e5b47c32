#!/usr/bin/env bash
# The main job on a built-in example surface: `rotpatch run` on the C1 canopy (rotational
# patches swept along tangent arcs, paper Section 4.2); writes under out/demo/.
set -euo pipefail
rotpatch=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
out=$2
rm -rf "$out.tmp" && mkdir -p "$out.tmp"
"$rotpatch" example canopy --triangles 6000 --out "$out.tmp/input.obj"
"$rotpatch" run "$out.tmp/input.obj" --out "$out.tmp"
rm -rf "$out" && mv "$out.tmp" "$out"
echo "demo: wrote $out/input.obj (built-in C1 canopy, input units: metres) and the run's output:"
echo "      $out/quadmesh.obj, patches.json, patches_tessellated.obj, layout.json, report.json"
