#!/usr/bin/env bash
# Installs the Debian 12 packages rotpatch needs, skipping those already present.
# Usage: scripts/install_deps.sh [--fuzz]   (run as root, or with sudo available)
#   --fuzz  also clang and libFuzzer, for `make fuzz` only (make demo and make test need neither)
set -euo pipefail

packages=(
  g++ cmake ninja-build make pkg-config
  libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev libboost-dev
  libopenmesh-dev
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-ocaf-dev libocct-data-exchange-dev libocct-visualization-dev
  libceres-dev libgtest-dev libtbb-dev libcli11-dev nlohmann-json3-dev
  libnest2d-dev libpolyclipping-dev libnlopt-cxx-dev
  libcairo2-dev libtoml11-dev libtinygltf-dev
  python3 python3-ezdxf
  pybind11-dev python3-dev python3-numpy python3-pytest python3-jsonschema
)
# The HTML report inlines three.js from the npm registry at build time (needs node and npm) and
# is tested in headless Chromium. node/npm count as present when the commands exist (they may
# come from elsewhere than Debian); otherwise Debian's nodejs and npm are installed.
packages+=(chromium)
if ! command -v node >/dev/null 2>&1; then packages+=(nodejs); fi
if ! command -v npm >/dev/null 2>&1; then packages+=(npm); fi

if [[ ${1:-} == --fuzz ]]; then
  packages+=(clang-14 lld libclang-rt-14-dev libfuzzer-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install_deps: done"
