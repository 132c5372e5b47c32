#!/usr/bin/env bash
# The main job on a built-in example surface; writes under out/demo/.
# Until the later stages exist, the main job is `rotpatch fit`: the similarity metrics delta_g
# and delta_b of the paper's Section 3.1 with the fitted axis and the best-fit rotational patch.
set -euo pipefail
rotpatch=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
out=$2
rm -rf "$out.tmp" && mkdir -p "$out.tmp"
(
  cd "$out.tmp"
  "$rotpatch" example revolution --out input.obj
  "$rotpatch" info input.obj --json > info.json
  "$rotpatch" fit input.obj --json > fit.json
  "$rotpatch" fit input.obj > fit.txt
)
rm -rf "$out" && mv "$out.tmp" "$out"
cat "$out/fit.txt"
echo "demo: wrote $out/input.obj (built-in surface of revolution, input units: metres),"
echo "      $out/fit.json and $out/fit.txt (rotpatch fit: delta_g, axis, u, delta_b, patch), $out/info.json"
