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
# The Python module, where built: installed where Debian's python3 looks under /usr/local (the
# same relative directory under the prefix), and importable from there alone.
if [ -d "$build/python/rotpatch" ]; then
  module=$(find "$work/prefix" -name '_rotpatch*.so' -print -quit)
  [ -n "$module" ] || { echo "not installed: the Python module"; exit 1; }
  site=$(dirname "$(dirname "$module")")
  [ -e "$site/rotpatch/__init__.py" ] || { echo "not installed: rotpatch/__init__.py"; exit 1; }
  (cd "$work" && env -u PYTHONHOME PYTHONPATH="$site" /usr/bin/python3 -c "
import sys, rotpatch
assert rotpatch.__file__.startswith('$site/'), rotpatch.__file__
assert '/usr/local/${site#"$work/prefix/"}' in sys.path, 'not on Debian python3 path: ${site#"$work/prefix/"}'
print('python3: rotpatch', rotpatch.__version__, 'from', '${site#"$work/prefix/"}')")
fi
"$cmake" -S "$here/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/consumer"
