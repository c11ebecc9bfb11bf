#!/usr/bin/env bash
# slurm_test.sh - examples/slurm_sweep.sh on a real one-host Slurm cluster: installs
# Debian's slurm-wlm and munge when missing (as root), starts munged, slurmctld and
# slurmd for this host with a private slurm.conf, and checks that
#   1. the job array and its dependent merge give results.csv equal, cell for cell, to
#      a local `jibsim sweep` of the same definition (wall_time aside);
#   2. after a task that fails, the merge ends (failed, naming the shard) instead of
#      waiting forever, and resubmitting only that task (`sbatch --array=2`) runs shard
#      2/N and its merge joins the whole sweep, again equal to the local run.
# The daemons are stopped at the end, whatever happens. Needs a built ./build/jibsim.
# Usage: bash scripts/slurm_test.sh   (from anywhere; exit 0 when every check passes)
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
require_packages slurm-test "${jibsim_cluster_packages[@]}"

repo=$PWD
jibsim=${JIBSIM:-$repo/build/jibsim}
[ -x "$jibsim" ] || { echo "slurm-test: $jibsim not built (run scripts/setup.sh)" >&2; exit 1; }
work=$(mktemp -d /tmp/jibsim-slurm.XXXXXX)
host=$(hostname -s)
pids=()
munged_started=0

cleanup() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if ((munged_started)) && [ -s /run/munge/munged.pid ]; then kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "slurm-test: FAIL: $*" >&2
  for f in "$work"/*.log "$work"/run*/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}

# munge: a key, and the daemon unless one answers already
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -s /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  install -d -o munge -g munge -m 0755 /run/munge
  install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
  runuser -u munge -- /usr/sbin/munged
  munged_started=1
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
  munge -n | unmunge >/dev/null || fail "munged does not answer"
fi

# slurm.conf for this one host: no cgroups, no systemd, no accounting, daemons as root
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<EOF
ClusterName=jibsim-ci
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
  sleep 0.2
done
sinfo -h -o %T | grep -qE '^(idle|mixed|allocated)' || fail "the node did not come up: $(sinfo -h 2>&1)"

# the sweep: 4 shards of 8 short cases
export SHARDS=4 JIBSIM="$jibsim"
export SWEEP_ARGS="--set solver.t_end=0.3 --grid crane.m4=300:700:4 --grid crane.l3=0.6:1.0:2"
# shellcheck disable=SC2086
"$jibsim" sweep $SWEEP_ARGS --threads 2 -o "$work/local" >/dev/null

# waits until no job is left in the queue (a merge stuck on its dependency fails here)
wait_for_queue() {
  local i
  for ((i = 0; i < 600; ++i)); do
    [ -z "$(squeue -h -o %i)" ] && return 0
    sleep 0.5
  done
  fail "jobs still queued after 300 s: $(squeue -h -o '%i %j %T %r')"
}
# the merged results equal the local run, cell for cell, wall_time aside
same_as_local() {
  python3 - "$work/local/results.csv" "$1/merged/results.csv" <<'PY' || fail "$1/merged/results.csv differs from the local run"
import csv, sys
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:3])
keep = [i for i, h in enumerate(a[0]) if h != "wall_time[s]"]
assert len(a) == len(b) and len(a) > 1, (len(a), len(b))
for ra, rb in zip(a, b):
    assert [ra[i] for i in keep] == [rb[i] for i in keep], (ra, rb)
PY
}

# 1. the array and its merge
mkdir -p "$work/run1" && cd "$work/run1"
OUT="$work/run1" sbatch --array=0-3 --cpus-per-task=1 "$repo/examples/slurm_sweep.sh" >/dev/null
wait_for_queue
[ -f merged/results.csv ] || fail "run 1: no merged results"
same_as_local "$work/run1"
echo "slurm-test: array of 4 shards and its merge: results equal the local run"

# 2. a failed task (its directory cannot be created), the merge ends, the task resubmitted
mkdir -p "$work/run2" && cd "$work/run2"
touch "$work/run2/shard-2"
OUT="$work/run2" sbatch --array=0-3 --cpus-per-task=1 "$repo/examples/slurm_sweep.sh" >/dev/null
wait_for_queue
[ ! -e merged/results.csv ] || fail "run 2: merged although shard 2 failed"
grep -q "shard-2" merge-*.log || fail "run 2: the failed merge does not name shard-2"
rm "$work/run2/shard-2"
rm merge-*.log
OUT="$work/run2" sbatch --array=2 --cpus-per-task=1 "$repo/examples/slurm_sweep.sh" >/dev/null
wait_for_queue
python3 -c 'import json, sys; sys.exit(json.load(open("shard-2/sweep.json"))["shard"] != {"index": 2, "count": 4})' ||
  fail "run 2: the resubmitted task did not run shard 2/4"
[ -f merged/results.csv ] || fail "run 2: no merged results after the resubmission"
same_as_local "$work/run2"
echo "slurm-test: failed task, merge ended, task resubmitted alone, merged: results equal the local run"
