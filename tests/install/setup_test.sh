#!/usr/bin/env bash
# setup_test.sh - what scripts/setup.sh builds and where it puts jibsim, without building:
# a copy of scripts/setup.sh and scripts/lib.sh in WORK/repo runs with a stand-in cmake
# (it records its arguments, writes the cache's JIBSIM_BUILD_PYTHON and the files a
# build leaves) and HOME in WORK. Checks that setup builds the targets jibsim and
# jibsim_python only (the tests and benchmarks are scripts/test.sh's), that .venv's python
# imports from build/python and .venv/bin/jibsim is build/jibsim, and that
# ~/.local/bin/jibsim is linked only when ~/.local/bin is on the PATH.
#
#   bash tests/install/setup_test.sh WORK
# (CTest runs it as scripts.setup_builds_the_tool_first.)
set -euo pipefail
work=$1
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work/repo/scripts" "$work/bin" "$work/home"
cp "$source_dir/scripts/setup.sh" "$source_dir/scripts/lib.sh" "$work/repo/scripts/"
repo=$work/repo

cat >"$work/bin/cmake" <<'SH'
#!/usr/bin/env bash
# the stand-in: one line of arguments a call; a configure writes the cache, a build the tool
echo "$*" >>"$STANDIN_LOG"
if [[ $1 == -S ]]; then
  mkdir -p build
  echo "JIBSIM_BUILD_PYTHON:BOOL=$STANDIN_PYTHON" >build/CMakeCache.txt
else
  mkdir -p build/python
  printf '#!/bin/sh\necho stand-in\n' >build/jibsim
  chmod +x build/jibsim
  [[ " $* " == *" jibsim_python "* ]] && : >build/python/jibsim.pyi
fi
exit 0
SH
chmod +x "$work/bin/cmake"
export STANDIN_LOG=$work/cmake.log

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
build_line() { grep -- '--build' "$STANDIN_LOG" | tail -n 1; }

# 1. the Python module on, ~/.local/bin on the PATH
: >"$STANDIN_LOG"
HOME=$work/home PATH="$work/bin:$work/home/.local/bin:$PATH" STANDIN_PYTHON=ON \
  bash "$repo/scripts/setup.sh" >"$work/setup1.out"
[[ $(build_line) =~ ^--build\ build\ -j[0-9]+\ --target\ jibsim\ jibsim_python$ ]] ||
  fail "setup.sh built '$(build_line)', not the targets jibsim and jibsim_python alone"
[[ $(readlink "$repo/.venv/bin/jibsim") == "$repo/build/jibsim" ]] || fail ".venv/bin/jibsim is not a link to build/jibsim"
[[ $(readlink "$work/home/.local/bin/jibsim") == "$repo/build/jibsim" ]] ||
  fail "~/.local/bin is on the PATH and ~/.local/bin/jibsim is not a link to build/jibsim"
pth=$(find "$repo/.venv" -name jibsim-build.pth)
[[ -n $pth && $(cat "$pth") == "$repo/build/python" ]] || fail ".venv's jibsim-build.pth does not point at build/python"
(cd "$work" && HOME=$work/home PATH="$repo/.venv/bin:$PATH" jibsim) | grep -qx stand-in ||
  fail "jibsim on the PATH of the activated .venv is not build/jibsim"
grep -q "$work/home/.local/bin/jibsim" "$work/setup1.out" || fail "setup.sh does not say where it linked jibsim"
echo "ok:   the tool and the module built; jibsim in .venv/bin and ~/.local/bin"

# 2. run again with the module off: only the tool, no path to a module
rm -rf "$repo/build/python"
: >"$STANDIN_LOG"
HOME=$work/home PATH="$work/bin:$work/home/.local/bin:$PATH" STANDIN_PYTHON=OFF \
  bash "$repo/scripts/setup.sh" >"$work/setup2.out"
[[ $(build_line) =~ ^--build\ build\ -j[0-9]+\ --target\ jibsim$ ]] ||
  fail "without the module setup.sh built '$(build_line)', not the target jibsim alone"
[[ -z $(find "$repo/.venv" -name jibsim-build.pth) ]] || fail "without the module .venv still points at build/python"
echo "ok:   run again without the module: the tool alone"

# 3. ~/.local/bin not on the PATH: no link there; a file there is never replaced
mkdir -p "$work/home2/.local/bin"
HOME=$work/home2 PATH="$work/bin:$PATH" STANDIN_PYTHON=ON bash "$repo/scripts/setup.sh" >/dev/null
[[ ! -e $work/home2/.local/bin/jibsim ]] || fail "~/.local/bin is not on the PATH and setup.sh linked jibsim there"
echo mine >"$work/home2/.local/bin/jibsim"
HOME=$work/home2 PATH="$work/bin:$work/home2/.local/bin:$PATH" STANDIN_PYTHON=ON \
  bash "$repo/scripts/setup.sh" >/dev/null 2>"$work/setup3.err"
[[ $(cat "$work/home2/.local/bin/jibsim") == mine ]] || fail "setup.sh replaced a file ~/.local/bin/jibsim"
grep -q "not a link" "$work/setup3.err" || fail "setup.sh does not say it left ~/.local/bin/jibsim"
echo "ok:   ~/.local/bin only when on the PATH, and never over a file"
