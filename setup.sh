#!/usr/bin/env bash
# Installs segflow's Debian dependencies (when missing), configures and builds Release in ./build.
# Usage: ./setup.sh                (as root on Debian 12; uses sudo when not root)
#        ./setup.sh --validation   also the tools the validation/ scripts use (h5dump, matplotlib)
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake pkg-config
  libsundials-dev libsuitesparse-dev libeigen3-dev libhdf5-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libomp-dev
  libcairo2-dev fonts-dejavu-core
  libopenmpi-dev openmpi-bin lammps
  clang libclang-rt-dev  # .ci/fuzz: libFuzzer (the sanitizer build uses g++)
)

if [ "${1:-}" = "--validation" ]; then
  packages+=(hdf5-tools python3-numpy python3-matplotlib)  # validation/matrix, validation/baffle scripts
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get install -y -q "${missing[@]}" || { $SUDO apt-get update -q && $SUDO apt-get install -y -q "${missing[@]}"; }
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
