#!/usr/bin/env bash
# Builds jibsim (scripts/setup.sh: the tool and the Python module), then the rest of the
# build (the test suite, the benchmarks), and runs the whole test suite through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
