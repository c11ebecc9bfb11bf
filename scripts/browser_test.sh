#!/usr/bin/env bash
# Runs the headless-Chromium test of report.html (tests/browser/report_test.mjs)
# through CTest: installs Debian's chromium when missing (as root), installs
# playwright-core from the npm registry with `npm ci` (tests/browser/package-lock.json),
# and configures ./build with -DJIBSIM_BROWSER_TESTS=ON. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

# Chromium from Debian's archive
if ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "browser_test: chromium is missing (run as root, or apt-get install chromium)" >&2
    exit 1
  fi
  echo "browser_test: installing chromium"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends chromium >/dev/null
fi

# playwright-core, driving that Chromium (it never downloads a browser of its own)
(cd tests/browser && npm ci --no-audit --no-fund)

# the test, registered with CTest under the label "browser"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DJIBSIM_BROWSER_TESTS=ON >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build -L browser --output-on-failure
