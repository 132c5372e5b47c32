#!/usr/bin/env bash
# The demo's quadmesh.obj, parts.json and assembly.step, byte for byte (tests/golden/demo.sha256).
# A change that moves code must leave them as they are; a change that means to change the
# results updates demo.sha256 in the same commit and says why in its message.
# Usage: check_demo.sh ROTPATCH_EXECUTABLE
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash "$here/../../scripts/demo.sh" "$1" "$work/demo" > /dev/null 2>&1
cd "$work/demo/run"
sha256sum -c --quiet "$here/demo.sha256"
# The connection model (issue 20): the demo's assembly has no clashes at the default tolerance.
grep -q '"clashes": 0,' fab/checks.json || { echo "demo: fab/checks.json reports clashes" >&2; exit 1; }
