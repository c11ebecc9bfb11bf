#!/usr/bin/env bash
# slurm_sweep.sh - a jibsim parameter sweep split over a Slurm cluster as a job array,
# then joined by a dependent merge job.
#
# Each array task runs one shard of the same sweep into its own directory, on all the
# cores Slurm gives it; shards are 0-based (shard I/N holds the cases k with
# k mod N == I), which matches --array=0-(N-1) and $SLURM_ARRAY_TASK_ID. The shard
# count N is SHARDS (default 8), never the size of the submitted array: a task that
# failed or was killed (time limit, preemption) is resumed by resubmitting just that
# task, `sbatch --array=3 examples/slurm_sweep.sh`, and still runs shard 3/8; the
# journal in its directory keeps every case it had finished.
#
# The lowest task of each submission submits the merge, to run after every task of
# that submission has ended (afterany): it joins all N shard directories, or, when one
# is not complete, fails at once naming it (it never waits on a task that failed).
# After resubmitting the failed tasks, their submission's merge joins the whole sweep.
#
# Submit from the directory that should hold the results:
#   sbatch examples/slurm_sweep.sh                     # 8 shards, then the merge
#   SHARDS=16 sbatch --array=0-15 examples/slurm_sweep.sh
# or run one shard by hand, outside Slurm (no merge is submitted; join the shards with
# `jibsim sweep-merge` once every one has run):
#   SLURM_ARRAY_TASK_ID=0 SHARDS=2 JIBSIM=build/jibsim bash examples/slurm_sweep.sh
# Environment: JIBSIM (the binary), OUT (results directory, default ./sweep), SHARDS,
# SWEEP_ARGS (replaces the sweep definition below, split on spaces).
#
#SBATCH --job-name=jibsim-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
#SBATCH --output=sweep-%A_%a.log
set -euo pipefail

JIBSIM=${JIBSIM:-jibsim}
OUT=${OUT:-sweep}
SHARDS=${SHARDS:-8}

# the sweep definition: every shard must run exactly this command (same hash)
if [[ -n "${SWEEP_ARGS:-}" ]]; then
  read -r -a sweep_args <<<"sweep $SWEEP_ARGS"
else
  sweep_args=(
    sweep                                 # base: the embedded paper scenario
    --set solver.t_end=10
    --grid crane.m4=200:800:100           # cargo mass [kg]
    --grid crane.l3=0.5:1.2:100           # rope length [m]
  )
fi

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  echo "run this script with sbatch (it is a job array), or one shard by hand: SLURM_ARRAY_TASK_ID=I bash $0" >&2
  exit 2
fi
if ((SLURM_ARRAY_TASK_ID >= SHARDS)); then
  echo "array task ${SLURM_ARRAY_TASK_ID} is not a shard of SHARDS=${SHARDS} (0-based); set SHARDS" >&2
  exit 2
fi

# the lowest task of this submission submits the merge first, so that it runs whatever
# becomes of the tasks; run by hand (no job), the merge is left to the user
dirs=()
for ((i = 0; i < SHARDS; ++i)); do dirs+=("$OUT/shard-$i"); done
if [[ -z "${SLURM_ARRAY_JOB_ID:-}" ]]; then
  echo "not a Slurm job: no merge submitted; after every shard: $JIBSIM sweep-merge ${dirs[*]} -o $OUT/merged" >&2
elif [[ "${SLURM_ARRAY_TASK_ID}" == "${SLURM_ARRAY_TASK_MIN:-0}" ]]; then
  sbatch --dependency="afterany:${SLURM_ARRAY_JOB_ID}" --job-name=jibsim-merge \
    --output=merge-%j.log --wrap="$JIBSIM sweep-merge ${dirs[*]} -o $OUT/merged"
fi

# one shard of the array
"$JIBSIM" "${sweep_args[@]}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" \
  -o "$OUT/shard-${SLURM_ARRAY_TASK_ID}"
