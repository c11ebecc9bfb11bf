#!/usr/bin/env bash
# slurm_sweep_by_hand.sh - examples/slurm_sweep.sh run by hand, outside Slurm, as its
# header shows (SLURM_ARRAY_TASK_ID=I SHARDS=2 JIBSIM=build/jibsim bash ...), on a small
# sweep (SWEEP_ARGS): each shard runs, no merge is submitted, and the sweep-merge command
# the script prints joins the two shards into the whole sweep.
#
#   bash tests/install/slurm_sweep_by_hand.sh JIBSIM_BINARY WORK
# (CTest runs it as examples.slurm_sweep_by_hand.)
set -euo pipefail
binary=$1
work=$2
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work/build"
ln -s "$binary" "$work/build/jibsim"
cd "$work"
unset SLURM_ARRAY_JOB_ID SLURM_ARRAY_TASK_MIN SLURM_CPUS_PER_TASK
export SWEEP_ARGS="--set solver.t_end=1 --grid crane.m4=300:700:4"
for shard in 0 1; do
  SLURM_ARRAY_TASK_ID=$shard SHARDS=2 JIBSIM=build/jibsim bash "$source_dir/examples/slurm_sweep.sh" \
    >"shard-$shard.out" 2>"shard-$shard.err" ||
    { cat "shard-$shard.err" >&2; echo "FAIL: shard $shard by hand" >&2; exit 1; }
done
merge=$(sed -n 's/.*after every shard: //p' shard-0.err)
[[ -n $merge ]] || { cat shard-0.err >&2; echo "FAIL: the script does not say how to merge" >&2; exit 1; }
$merge >/dev/null
rows=$(($(wc -l <sweep/merged/results.csv) - 1))
((rows == 4)) || { echo "FAIL: the merged sweep has $rows rows, not 4" >&2; exit 1; }
echo "ok:   two shards by hand, then the printed merge: 4 cases"
