#!/usr/bin/env bash
# output_digests.sh - the SHA-256 of what `jibsim run` writes for every shipped scenario
# (trajectory.csv, summary.json without its wall_time_s line and the printed summary
# without its wall time: the one quantity that differs between two runs of the same
# input), one "digest  file" line each.
# tests/output_digests.txt holds them as the tool wrote them; the CTest test
# outputs.shipped_scenarios compares a build's with those, byte for byte.
#
#   bash scripts/output_digests.sh JIBSIM WORK_DIR [EXPECTED]
# With EXPECTED (a file of such lines) it prints the differences instead and exits 1
# when there are any.
set -euo pipefail
jibsim=$(realpath "$1")
work=$2
expected=${3:-}
repo=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work"
mkdir -p "$work"
digests() {
for scenario in "$repo"/scenarios/*.toml; do
  name=$(basename "$scenario" .toml)
  (cd "$work" && "$jibsim" run "$scenario" -o "$name" 2>&1) | sed -E 's/wall time [0-9.e+-]+ s/wall time - s/' >"$work/$name.stdout"
  grep -v '"wall_time_s":' "$work/$name/summary.json" >"$work/$name/summary.json.stable"
  (cd "$work" && sha256sum "$name/trajectory.csv" && sha256sum "$name/summary.json.stable" && sha256sum "$name.stdout")
done
}
if [ -z "$expected" ]; then
  digests
elif diff <(digests) "$expected"; then
  echo "every shipped scenario's outputs as in $expected"
else
  echo "outputs differ from $expected (the lines above: < this build, > expected)" >&2
  exit 1
fi
