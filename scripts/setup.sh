#!/usr/bin/env bash
# Installs the build dependencies from Debian's archive (when missing and run as
# root) and builds what the first run needs in ./build: the tool build/jibsim and the
# Python module (build/python). The tests and the benchmarks are built by
# scripts/test.sh. Then makes .venv (a virtual environment of Debian's /usr/bin/python3
# that sees the system's numpy; a .pth file points it at build/python) and puts jibsim
# on the PATH: .venv/bin/jibsim always (`. .venv/bin/activate`), and ~/.local/bin/jibsim
# when ~/.local/bin is on the PATH. Says where. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
require_packages setup "${jibsim_build_packages[@]}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=(jibsim)
grep -q '^JIBSIM_BUILD_PYTHON:BOOL=ON$' build/CMakeCache.txt && targets+=(jibsim_python)
cmake --build build -j"$(nproc)" --target "${targets[@]}"

# the virtual environment: the Python module through its path to the build, the tool
[ -x .venv/bin/python ] || /usr/bin/python3 -m venv --system-site-packages .venv
site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')
if [ -e build/python/jibsim.pyi ]; then
  echo "$PWD/build/python" >"$site/jibsim-build.pth"
else
  rm -f "$site/jibsim-build.pth"
fi
ln -sfn "$PWD/build/jibsim" .venv/bin/jibsim
echo "setup: built build/jibsim; '. .venv/bin/activate' puts jibsim and a python that imports jibsim on the PATH"

# ~/.local/bin when the shell looks there; never over a file that is not a link
link="$HOME/.local/bin/jibsim"
case ":$PATH:" in
  *":$HOME/.local/bin:"*)
    mkdir -p "$HOME/.local/bin"
    if [ -e "$link" ] && [ ! -L "$link" ]; then
      echo "setup: $link exists and is not a link; left as it is" >&2
    else
      ln -sfn "$PWD/build/jibsim" "$link"
      echo "setup: $link -> $PWD/build/jibsim (jibsim is on your PATH)"
    fi
    ;;
esac
