#!/usr/bin/env python3
"""The whole `jibsim run` process of the paper's case, timed from outside.

Each BINARY is started as `BINARY run -o DIR` (the embedded paper scenario: 10 s, 10 001
rows of trajectory.csv, summary.json, both flushed to disk and renamed into place), RUNS
times, the binaries in turns so that a change of load on the shared machine falls on all
of them. For every run the wall time (start to exit) and the CPU time of the process (user +
system, all its threads, from wait4's rusage) are taken; the medians and minima are printed
with the load average before and after. The first run of each binary is a warm-up and not
counted (page cache, dynamic loader). With two binaries, the files they write are compared
byte for byte (summary.json without its wall_time_s). This is a measurement, never a
pass/fail test (docs/PERFORMANCE.md, "How to measure").

    python3 bench/bench_run.py [--runs 20] [BINARY ...]      (default: build/jibsim)
"""
import argparse
import filecmp
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def one_run(binary, out_dir):
    """(wall, CPU) milliseconds of one `binary run -o out_dir` process."""
    start = time.perf_counter()
    proc = subprocess.Popen([binary, "run", "-o", out_dir], stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.exit(f"{binary} run -o {out_dir}: exit {proc.returncode}")
    return 1e3 * wall, 1e3 * (usage.ru_utime + usage.ru_stime)


def summary_without_wall_time(path):
    with open(path) as f:
        summary = json.load(f)
    summary["solver"].pop("wall_time_s", None)
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binaries", nargs="*", default=[os.path.join(HERE, "..", "build", "jibsim")])
    parser.add_argument("--runs", type=int, default=20, help="counted runs of each binary")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="jibsim_bench_run_") as tmp:
        dirs = [os.path.join(tmp, str(k)) for k in range(len(args.binaries))]
        for d in dirs:
            os.mkdir(d)
        times = [[] for _ in args.binaries]
        load_before = os.getloadavg()
        for binary, d in zip(args.binaries, dirs):
            one_run(binary, d)  # warm-up
        for _ in range(args.runs):
            for k, (binary, d) in enumerate(zip(args.binaries, dirs)):
                times[k].append(one_run(binary, d))
        load_after = os.getloadavg()

        print(f"load average (1, 5, 15 min): before {load_before[0]:.2f} {load_before[1]:.2f} "
              f"{load_before[2]:.2f}, after {load_after[0]:.2f} {load_after[1]:.2f} {load_after[2]:.2f}; "
              f"{os.cpu_count()} CPUs; {args.runs} runs each, in turns")
        print(f"{'binary':40} {'wall median':>12} {'wall min':>9} {'CPU median':>11} {'CPU min':>8}  [ms]")
        for binary, t in zip(args.binaries, times):
            wall, cpu = [x[0] for x in t], [x[1] for x in t]
            print(f"{binary:40} {statistics.median(wall):12.1f} {min(wall):9.1f} "
                  f"{statistics.median(cpu):11.1f} {min(cpu):8.1f}")
        for binary, d in zip(args.binaries[1:], dirs[1:]):
            same_csv = filecmp.cmp(os.path.join(dirs[0], "trajectory.csv"), os.path.join(d, "trajectory.csv"),
                                   shallow=False)
            same_summary = (summary_without_wall_time(os.path.join(dirs[0], "summary.json"))
                            == summary_without_wall_time(os.path.join(d, "summary.json")))
            print(f"{binary} against {args.binaries[0]}: trajectory.csv "
                  f"{'byte-identical' if same_csv else 'DIFFERENT'}, summary.json "
                  f"{'equal' if same_summary else 'DIFFERENT'} (wall_time_s aside)")


if __name__ == "__main__":
    main()
