#!/usr/bin/env bash
# The installed package: `cmake --install` of the build into a temporary prefix, then a small
# project of its own (tests/package/consumer) configured with find_package(rotpatch), built and
# run. Usage: check_package.sh BUILD_DIR CMAKE CXX_COMPILER [COMPILER_LAUNCHER]
set -euo pipefail
build=$1 cmake=$2 cxx=$3 launcher=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cmake" --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/rotpatch include/rotpatch/geometry/pipeline/pipeline.h \
         include/rotpatch/geometry/core/version.h include/rotpatch/fabrication/fabricate.h \
         include/rotpatch/exporters/schedule.h lib/cmake/rotpatch/rotpatchConfig.cmake \
         lib/cmake/rotpatch/rotpatchConfigVersion.cmake lib/cmake/rotpatch/rotpatchTargets.cmake; do
  [ -e "$work/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
# No header of the package includes CGAL or OpenCASCADE outside geometry/input/cad.
if grep -rlE '#include *[<"](CGAL/|Standard_|TopoDS)' "$work/prefix/include/rotpatch" |
   grep -v '/geometry/input/cad/'; then
  echo "public headers include CGAL or OpenCASCADE"; exit 1
fi
"$work/prefix/bin/rotpatch" --version
"$cmake" -S "$here/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/consumer"
