#!/usr/bin/env bash
# Runs every benchmark executable in BUILD/bench (not part of the tests).
set -euo pipefail
build=$1
for b in "$build"/bench/bench_*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b"
done
