#!/usr/bin/env bash
# Runs the headless-Chromium tests of the pages jibsim writes through CTest:
# tests/browser/report_test.mjs (report.html works: tables, figures, crane, slider,
# Play) and tests/browser/layout_test.mjs (report.html and study.html at 900, 1400
# and 1920 px wide: no text clipped, no labels overlapping) and tests/browser/
# view3d_test.mjs (the slewing crane's 3-D view against its trajectory). Installs the build
# dependencies (scripts/lib.sh), Debian's chromium
# and npm when missing (as root), installs playwright-core from the npm registry with
# `npm ci` (tests/browser/package-lock.json), and configures ./build with
# -DJIBSIM_BROWSER_TESTS=ON. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh

# the build dependencies, and Chromium and npm from Debian's archive (a chromium or an
# npm found on PATH will do, however it came)
extra=()
command -v chromium >/dev/null 2>&1 || extra+=(chromium)
command -v npm >/dev/null 2>&1 || extra+=(npm)
require_packages browser_test "${jibsim_build_packages[@]}" "${extra[@]}"

# playwright-core, driving that Chromium (it never downloads a browser of its own)
(cd tests/browser && npm ci --no-audit --no-fund)

# the tests, registered with CTest under the label "browser"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DJIBSIM_BROWSER_TESTS=ON >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build -L browser --output-on-failure
