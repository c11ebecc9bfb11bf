#!/usr/bin/env bash
# Installs the build dependencies from Debian's archive (when missing and run as
# root), builds jibsim in ./build, and makes the Python module importable from
# .venv/bin/python (a virtual environment of Debian's /usr/bin/python3 that sees the
# system's numpy; a .pth file points it at build/python). Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
require_packages setup "${jibsim_build_packages[@]}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"

# the Python module (python/): the virtual environment and its path to the build
if [ -e build/python/jibsim.pyi ]; then
  [ -x .venv/bin/python ] || /usr/bin/python3 -m venv --system-site-packages .venv
  site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')
  echo "$PWD/build/python" >"$site/jibsim-build.pth"
fi
