#!/usr/bin/env bash
# pip_install.sh - `pip install .` as a Python user does it, offline: a fresh virtual
# environment (--system-site-packages: Debian's numpy, setuptools and wheel) in WORK,
# `pip install --no-build-isolation --no-index` of the repository into it, then, from
# WORK, the import of jibsim from that environment, its version (pyproject.toml's,
# CMake's), its declared dependency numpy, its type stub, and a short simulate().
#
#   bash tests/install/pip_install.sh WORK [BUILD_DIR]
# (CTest runs it as python.pip_install with its build directory.) With BUILD_DIR,
# setup.py builds the module in that configured build (JIBSIM_CMAKE_BUILD_DIR: nothing
# is compiled when it is up to date); without, in build/pip/ of the repository,
# configured there (a whole build of the library and the module: minutes on 2 cores).
set -euo pipefail
work=$1
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"

/usr/bin/python3 -m venv --system-site-packages "$work/venv"
if [[ -n ${2:-} ]]; then
  JIBSIM_CMAKE_BUILD_DIR=$(cd "$2" && pwd)
  export JIBSIM_CMAKE_BUILD_DIR
fi
start=$SECONDS
if ! "$work/venv/bin/pip" install --no-build-isolation --no-index "$source_dir" >"$work/pip.log" 2>&1; then
  tail -n 60 "$work/pip.log" >&2
  echo "FAIL: pip install --no-build-isolation --no-index $source_dir (log: $work/pip.log)" >&2
  exit 1
fi
echo "ok:   pip install . into $work/venv ($((SECONDS - start)) s)"

cd "$work"
"$work/venv/bin/python" - "$source_dir" "$work/venv" <<'PY'
import importlib.metadata
import re
import sys
import tomllib
from pathlib import Path

source, venv = Path(sys.argv[1]), Path(sys.argv[2]).resolve()
import jibsim

module = Path(jibsim.__file__).resolve()
assert venv in module.parents, f"jibsim imported from {module}, not from {venv}"
assert (module.parent / "jibsim.pyi").is_file(), "the type stub jibsim.pyi is not installed beside the module"
declared = tomllib.loads((source / "pyproject.toml").read_text())["project"]["version"]
cmake = re.search(r"project\(jibsim VERSION (\S+)", (source / "CMakeLists.txt").read_text()).group(1)
installed = importlib.metadata.version("jibsim")
assert declared == cmake == installed == jibsim.__version__, (declared, cmake, installed, jibsim.__version__)
requires = importlib.metadata.requires("jibsim") or []
assert any(r.split(";")[0].strip() == "numpy" for r in requires), requires

sc = jibsim.Scenario.paper()
sc["solver.t_end"] = 0.5
r = jibsim.simulate(sc)
assert r.summary["status"]["reason"] == "completed", r.summary["status"]
assert abs(r.time[-1] - 0.5) < 1e-12 and len(r["nu"]) == len(r.time)
print(f"ok:   import jibsim {installed} from {module.parent}; simulate() to t = {r.time[-1]} s")
PY
