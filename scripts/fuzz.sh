#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang (ASan + UBSan) and runs each for
# FUZZ_SECONDS (default 60). Seeds: tests/fuzz/corpus/<corpus>/ (read only); what libFuzzer adds
# goes to $FUZZ_DIR/grown/<target>/, crashes to $FUZZ_DIR/artifacts/<target>/.
# Usage: scripts/fuzz.sh [target...]   (default: all; FUZZ_SECONDS, FUZZ_DIR=build-fuzz)
# Exit 0 when no target found anything, 1 otherwise; the summary is $FUZZ_DIR/summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
FUZZ_DIR=${FUZZ_DIR:-build-fuzz}
CXX_FUZZ=${CXX_FUZZ:-clang++-14}

cmake -S tests/fuzz -B "$FUZZ_DIR" -G Ninja -DCMAKE_CXX_COMPILER="$CXX_FUZZ" \
  -DCMAKE_BUILD_TYPE= >/dev/null
cmake --build "$FUZZ_DIR" -j "${JOBS:-$(nproc)}"

# target:corpus:max_len (bytes)
all=(mesh_obj:mesh_obj:4096 mesh_ply:mesh_ply:4096 mesh_off:mesh_off:4096 mesh_stl:mesh_stl:4096
     config_toml:config_toml:4096 config_json:config_json:4096
     fabrication:fabrication:65536 cli:cli:1024)
wanted=("$@")
summary="$FUZZ_DIR/summary.txt"
: >"$summary"
found=0
for entry in "${all[@]}"; do
  IFS=: read -r target corpus maxlen <<<"$entry"
  if [[ ${#wanted[@]} -gt 0 && ! " ${wanted[*]} " =~ " $target " ]]; then continue; fi
  work="$FUZZ_DIR/grown/$target" art="$FUZZ_DIR/artifacts/$target"
  mkdir -p "$work" "$art"
  log="$FUZZ_DIR/$target.log"
  echo "fuzz: $target for ${FUZZ_SECONDS} s"
  set +e
  "$FUZZ_DIR/fuzz_$target" -max_total_time="$FUZZ_SECONDS" -max_len="$maxlen" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$art/" \
    "$work" "tests/fuzz/corpus/$corpus" >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  crashes=$(find "$art" -type f | wc -l)
  line="$target: ${runs:-?} executions in ${FUZZ_SECONDS} s, exit $rc, $crashes artifact(s) in $art"
  echo "$line" | tee -a "$summary"
  if [[ $rc -ne 0 || $crashes -gt 0 ]]; then
    found=1
    grep -m3 -E 'ERROR|SUMMARY|contract broken|runtime error' "$log" || true
  fi
done
exit $found
