#!/usr/bin/env bash
# Installs the build dependencies from Debian's archive (when missing and run as
# root) and builds jibsim in ./build. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
require_packages setup "${jibsim_build_packages[@]}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
