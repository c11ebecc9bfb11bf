#!/usr/bin/env bash
# Installs the build dependencies from Debian's archive (when missing and run as
# root) and builds jibsim in ./build. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(g++ cmake make libeigen3-dev libsundials-dev libtomlplusplus-dev nlohmann-json3-dev
          libcli11-dev libfmt-dev libgtest-dev libbenchmark-dev libnlopt-cxx-dev
          gnuplot-nox fonts-dejavu-core zlib1g-dev)  # reports: figures, their font, PNG checks
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages: ${missing[*]} (run as root, or install them)" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
