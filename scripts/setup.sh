#!/usr/bin/env bash
# Installs the Debian packages softgrains needs (only those missing), then configures and builds
# it in Release under build/. Safe to run again: it does only what is left to do.
#   scripts/setup.sh            install + build
#   BUILD_DIR=... scripts/setup.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"

packages=(cmake make g++ libdeal.ii-dev libcgal-dev libeigen3-dev libgtest-dev libboost-dev
          python3-matplotlib python3-numpy python3-scipy python3-h5py python3-meshio nlohmann-json3-dev
          libsuitesparse-dev libmetis-dev
          libopenblas0-openmp) # optimised BLAS for MUMPS (one large grain): 2x the reference BLAS
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  # An earlier install that was interrupted (Ctrl-C, a killed job) leaves dpkg half-configured,
  # and apt-get then refuses to install anything; finishing it first is harmless otherwise.
  $sudo dpkg --configure -a
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$jobs"
echo "setup: built $build/softgrains"
