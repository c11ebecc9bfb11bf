#!/usr/bin/env python3
"""The paper's run from Python against the same run from C++, timed in one session.

C++: bench/bench_jibsim.cpp's BM_PaperRun/record:1/analytic:1/energy:1/measure:1 (simulate() with
the samples kept, the analytic Jacobian, the energy account and the measures), run by the jibsim_bench
binary. Python: jibsim.simulate(Scenario.paper()) with the same options (the module's
defaults), once as the bare call and once with every trajectory column turned into a
numpy array. The two are measured in turns, REPEAT times, so that a change of load on the
machine falls on both; the medians of wall and CPU time and their ratios are printed (on
a shared machine the CPU time is the steadier of the two). This is a measurement, never
a pass/fail test (docs/PERFORMANCE.md, "How to measure").

With --threads it also times the GIL's release: RUNS calls one after the other against
the same calls split over two Python threads (threading.Thread), in turns, and prints the
median wall times and their ratio (about 2 on two idle cores; 1 if the GIL were held).

    .venv/bin/python bench/bench_python.py [--bench build/jibsim_bench] [--repeat 5] [--threads]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CPP_BENCHMARK = "BM_PaperRun/record:1/analytic:1/energy:1/measure:1"


def cpp_run_ms(binary, min_time_s):
    """(wall, CPU) milliseconds per paper run from C++ (Google Benchmark's real and CPU time)."""
    out = subprocess.run([binary, f"--benchmark_filter=^{CPP_BENCHMARK}$", "--benchmark_format=json",
                          f"--benchmark_min_time={min_time_s}"],
                         check=True, capture_output=True, text=True).stdout
    run = next(b for b in json.loads(out)["benchmarks"] if b["name"] == CPP_BENCHMARK)
    assert run["time_unit"] == "ms", run["time_unit"]
    return run["real_time"], run["cpu_time"]


def python_run_ms(jibsim, scenario, runs, arrays):
    """(wall, CPU) milliseconds per jibsim.simulate call (with every column as an array)."""
    start, cpu = time.perf_counter(), time.process_time()
    for _ in range(runs):
        r = jibsim.simulate(scenario)
        if arrays:
            for c in r.columns:
                r[c]
    return 1e3 * (time.perf_counter() - start) / runs, 1e3 * (time.process_time() - cpu) / runs


def serial_and_threaded_s(jibsim, scenario, runs):
    """Wall seconds of RUNS simulate calls in this thread, then split over two threads."""
    start = time.perf_counter()
    for _ in range(runs):
        jibsim.simulate(scenario)
    serial = time.perf_counter() - start
    threads = [threading.Thread(target=lambda n=n: [jibsim.simulate(scenario) for _ in range(n)])
               for n in (runs // 2, runs - runs // 2)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return serial, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", default=os.path.join(HERE, "..", "build", "jibsim_bench"),
                        help="the jibsim_bench binary [build/jibsim_bench]")
    parser.add_argument("--repeat", type=int, default=5, help="turns of each measurement [5]")
    parser.add_argument("--runs", type=int, default=20, help="Python calls per turn [20]")
    parser.add_argument("--min-time", type=float, default=1.0, help="seconds of C++ runs per turn [1]")
    parser.add_argument("--threads", action="store_true",
                        help="also time RUNS calls serially against the same over two threads")
    args = parser.parse_args()
    try:
        import jibsim
    except ImportError:  # not from .venv: the build's module
        sys.path.insert(0, os.path.join(HERE, "..", "build", "python"))
        import jibsim

    scenario = jibsim.Scenario.paper()
    python_run_ms(jibsim, scenario, 2, True)  # warm-up: the first import and allocations
    names = ("C++", "Python", "Python, every column an array")
    times = {name: [] for name in names}  # [(wall, CPU)] per turn
    for turn in range(args.repeat):
        times[names[0]].append(cpp_run_ms(args.bench, args.min_time))
        times[names[1]].append(python_run_ms(jibsim, scenario, args.runs, False))
        times[names[2]].append(python_run_ms(jibsim, scenario, args.runs, True))
        print(f"turn {turn + 1}: " + ", ".join(f"{n} {times[n][-1][0]:.2f} ms ({times[n][-1][1]:.2f} ms CPU)"
                                               for n in names), flush=True)
    wall = {n: statistics.median(t[0] for t in times[n]) for n in names}
    cpu = {n: statistics.median(t[1] for t in times[n]) for n in names}
    print(f"median of {args.repeat} turns, per paper run:")
    for n in names:
        print(f"  {n:<31} wall {wall[n]:6.2f} ms ({wall[n] / wall[names[0]]:.3f} x C++), "
              f"CPU {cpu[n]:6.2f} ms ({cpu[n] / cpu[names[0]]:.3f} x C++)")
    if args.threads:
        pairs = []
        for turn in range(args.repeat):
            pairs.append(serial_and_threaded_s(jibsim, scenario, args.runs))
            print(f"turn {turn + 1}: {args.runs} calls serially {pairs[-1][0]:.3f} s, "
                  f"on two threads {pairs[-1][1]:.3f} s", flush=True)
        serial = statistics.median(p[0] for p in pairs)
        threaded = statistics.median(p[1] for p in pairs)
        print(f"median of {args.repeat} turns: serially {serial:.3f} s, two threads {threaded:.3f} s, "
              f"{serial / threaded:.2f} x faster on two threads (load average {os.getloadavg()[0]:.1f})")

if __name__ == "__main__":
    main()
