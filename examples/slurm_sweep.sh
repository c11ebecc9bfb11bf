#!/usr/bin/env bash
# slurm_sweep.sh - a jibsim parameter sweep split over a Slurm cluster as a job array,
# then joined by a dependent merge job.
#
# Each array task runs one shard of the same sweep into its own directory, on all the
# cores Slurm gives it; shards are 0-based (shard I/N holds the cases k with
# k mod N == I), which matches --array=0-(N-1) and $SLURM_ARRAY_TASK_ID. A task that
# is killed (time limit, preemption) is resumed by resubmitting the same task: the
# journal in its directory keeps every finished case.
#
# Submit from the directory that should hold the results:
#   sbatch examples/slurm_sweep.sh            # 8 shards, then the merge
# Override the shard count with: SHARDS=16 sbatch --array=0-15 examples/slurm_sweep.sh
#
#SBATCH --job-name=jibsim-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
#SBATCH --output=sweep-%A_%a.log
set -euo pipefail

JIBSIM=${JIBSIM:-jibsim}
OUT=${OUT:-sweep}
SHARDS=${SLURM_ARRAY_TASK_COUNT:-${SHARDS:-8}}

# the sweep definition: every shard must run exactly this command (same hash)
sweep_args=(
  sweep                                 # base: the embedded paper scenario
  --set solver.t_end=10
  --grid crane.m4=200:800:100           # cargo mass [kg]
  --grid crane.l3=0.5:1.2:100           # rope length [m]
)

if [[ -n "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  # one shard of the array
  "$JIBSIM" "${sweep_args[@]}" \
    --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    -o "$OUT/shard-${SLURM_ARRAY_TASK_ID}"

  # the first task submits the merge, to run once every task of the array has succeeded
  if [[ "${SLURM_ARRAY_TASK_ID}" == 0 ]]; then
    sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=jibsim-merge \
      --output=merge-%j.log --wrap="$JIBSIM sweep-merge $OUT/shard-* -o $OUT/merged"
  fi
else
  echo "run this script with sbatch (it is a job array), or set SLURM_ARRAY_TASK_ID" >&2
  exit 2
fi
