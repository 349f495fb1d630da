#!/usr/bin/env bash
# Install what is missing (Debian packages), configure and build gwflow into build/.
# Usage: ./setup.sh            (as root on a fresh Debian machine; re-running is cheap)
set -euo pipefail
cd "$(dirname "$0")"
packages=(cmake g++ make pkg-config libeigen3-dev libceres-dev libgoogle-glog-dev libsuitesparse-dev libhdf5-dev libtomlplusplus-dev libcli11-dev
          libfmt-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev python3-matplotlib python3-dev pybind11-dev libopenmpi-dev openmpi-bin liblapack-dev libsundials-dev petsc-dev
          liggghts libliggghts-dev openfoam procps time)
missing=()
for p in "${packages[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
