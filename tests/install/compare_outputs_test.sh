#!/usr/bin/env bash
# compare_outputs_test.sh - scripts/compare_outputs.py on two output directories of this
# version (jibsim run twice, jibsim study combinations twice): no error, no regression.
#
#   bash tests/install/compare_outputs_test.sh JIBSIM_BINARY WORK
# (CTest runs it as scripts.compare_outputs_of_this_version.)
set -euo pipefail
binary=$1
work=$2
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
for k in 1 2; do
  "$binary" run -o "run$k" >/dev/null
  "$binary" study combinations -o "study$k" >/dev/null
done
for what in run study; do
  python3 "$source_dir/scripts/compare_outputs.py" "${what}1" "${what}2" >"$what.out" 2>&1 ||
    { cat "$what.out" >&2; echo "FAIL: compare_outputs.py ${what}1 ${what}2" >&2; exit 1; }
  grep -q "values equal" "$what.out" || { cat "$what.out" >&2; echo "FAIL: no comparison of $what" >&2; exit 1; }
  echo "ok:   $(head -n 1 "$what.out")"
done
