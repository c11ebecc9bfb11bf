#!/usr/bin/env bash
# parallel_test.sh - the GNU parallel path of docs/STUDIES.md §1.2: four shards of one
# sweep as four local processes under Debian's `parallel` (installed when missing, as
# root), then `jibsim sweep-merge`; the merged results.csv must equal a local
# `jibsim sweep` of the same definition cell for cell (wall_time aside).
# Needs a built ./build/jibsim. Usage: bash scripts/parallel_test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
require_packages parallel-test "${jibsim_cluster_packages[@]}"

jibsim=${JIBSIM:-$PWD/build/jibsim}
[ -x "$jibsim" ] || { echo "parallel-test: $jibsim not built (run scripts/setup.sh)" >&2; exit 1; }
work=$(mktemp -d /tmp/jibsim-parallel.XXXXXX)
trap 'rm -rf "$work"' EXIT
args=(--set solver.t_end=0.3 --grid crane.m4=300:700:4 --grid crane.l3=0.6:1.0:2 --random 'initial.nu=uniform(0,0.1)'
      --samples 2 --seed 7)

"$jibsim" sweep "${args[@]}" --threads 2 -o "$work/local" >/dev/null
parallel --will-cite -q -j 2 --halt now,fail=1 \
  "$jibsim" sweep "${args[@]}" --threads 1 --shard {}/4 -o "$work/shard-{}" ::: 0 1 2 3 >/dev/null
"$jibsim" sweep-merge "$work"/shard-{0,1,2,3} -o "$work/merged" >/dev/null

python3 - "$work/local/results.csv" "$work/merged/results.csv" <<'PY'
import csv, sys
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:3])
keep = [i for i, h in enumerate(a[0]) if h != "wall_time[s]"]
assert len(a) == len(b) == 17, (len(a), len(b))
for ra, rb in zip(a, b):
    assert [ra[i] for i in keep] == [rb[i] for i in keep], (ra, rb)
PY
echo "parallel-test: 4 shards under GNU parallel, merged: results equal the local run"
