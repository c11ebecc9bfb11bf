#!/usr/bin/env bash
# run.sh - the installed-package test: installs the build into a temporary prefix and
# builds against that prefix only (never the build tree):
#   1. one translation unit per public header (tests/install/headers);
#   2. examples/cpp, which it runs on the paper's case and on a scenario file, and whose
#      printed sways jibsim_check_example compares with simulate() of the same schedule;
#      what it prints for the paper's case is the output block of examples/cpp/README.md.
# Also checks that include/jibsim/jibsim.hpp names every public header.
#
#   bash tests/install/run.sh BUILD_DIR CHECKER [CXX_COMPILER_LAUNCHER]
# (CTest runs it as install.example; the work goes to BUILD_DIR/install-test.)
set -euo pipefail
build=$(cd "$1" && pwd)
checker=$2
launcher=${3:-}
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
work=$build/install-test
prefix=$work/prefix
rm -rf "$work"
mkdir -p "$work"

# install into the temporary prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log"

# the umbrella header names every installed header
missing=0
while IFS= read -r header; do
  name=${header#"$prefix/include/"}
  [[ $name == jibsim/jibsim.hpp ]] && continue
  if ! grep -q "^#include \"$name\"" "$prefix/include/jibsim/jibsim.hpp"; then
    echo "FAIL: include/jibsim/jibsim.hpp does not include $name" >&2
    missing=1
  fi
done < <(find "$prefix/include/jibsim" -name '*.hpp' | sort)
((missing == 0)) || exit 1
echo "ok:   jibsim.hpp includes every public header"

# configure a project against the prefix alone: no package registry, no jibsim_DIR
configure() {
  local src=$1 bin=$2
  cmake -S "$src" -B "$bin" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
        -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON -DCMAKE_FIND_PACKAGE_NO_SYSTEM_PACKAGE_REGISTRY=ON \
        ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} >"$bin.configure.log"
  local found
  found=$(sed -n 's/^jibsim_DIR:PATH=//p' "$bin/CMakeCache.txt")
  if [[ $found != "$prefix"/* ]]; then
    echo "FAIL: $src found jibsim in $found, not in $prefix" >&2
    exit 1
  fi
}
jobs=$(nproc)

# every public header compiles alone against the install
configure "$source_dir/tests/install/headers" "$work/headers"
cmake --build "$work/headers" -j"$jobs" >"$work/headers.build.log" ||
  { cat "$work/headers.build.log" >&2; exit 1; }
echo "ok:   every public header compiles alone against the installed package"

# the example: build, run, check
configure "$source_dir/examples/cpp" "$work/example"
cmake --build "$work/example" -j"$jobs" >"$work/example.build.log" ||
  { cat "$work/example.build.log" >&2; exit 1; }
"$work/example/jibsim_example" | tee "$work/paper.out"
"$checker" "$work/paper.out"
scenario=$source_dir/scenarios/paper2020_compressible.toml
"$work/example/jibsim_example" "$scenario" | tee "$work/compressible.out"
"$checker" "$work/compressible.out" "$scenario"

# examples/cpp/README.md quotes what the paper's case prints, line for line
sed -n '/^The paper.s case prints/,/^(without/p' "$source_dir/examples/cpp/README.md" |
  sed -n '/^```$/,/^```$/p' | sed '1d;$d' >"$work/readme.out"
[[ -s $work/readme.out ]] || { echo "FAIL: examples/cpp/README.md has no output block after 'The paper's case prints'" >&2; exit 1; }
if ! diff -u "$work/readme.out" "$work/paper.out" >&2; then
  echo "FAIL: examples/cpp/README.md's output block (-) is not what the example prints (+)" >&2
  exit 1
fi
echo "ok:   examples/cpp/README.md quotes the example's output"
