#!/usr/bin/env bash
# Installs the Debian 12 packages rotpatch needs, skipping those already present.
# Usage: scripts/install_deps.sh [--with-browser]   (run as root, or with sudo available)
set -euo pipefail

packages=(
  g++ cmake ninja-build make pkg-config
  libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev libboost-dev
  libopenmesh-dev
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-ocaf-dev libocct-data-exchange-dev libocct-visualization-dev
  libceres-dev libgtest-dev libtbb-dev libcli11-dev nlohmann-json3-dev
  libnest2d-dev libpolyclipping-dev libnlopt-cxx-dev
  libcairo2-dev libtinygltf-dev
  python3 python3-ezdxf
)
if [[ "${1:-}" == "--with-browser" ]]; then
  packages+=(chromium nodejs npm)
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
