#!/usr/bin/env bash
# The main job on a built-in example surface; writes under out/demo/.
set -euo pipefail
rotpatch=$1
out=$2
rm -rf "$out.tmp" && mkdir -p "$out.tmp"
"$rotpatch" example revolution --out "$out.tmp/input.obj"
"$rotpatch" info "$out.tmp/input.obj" --json > "$out.tmp/info.json"
rm -rf "$out" && mv "$out.tmp" "$out"
echo "demo: wrote $out/input.obj (built-in surface of revolution) and $out/info.json"
