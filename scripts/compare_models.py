#!/usr/bin/env python3
"""compare_models.py - the numbers of docs/MODEL.md section 13: the paper's model and the
compressible one on the paper's case, from `jibsim run` outputs.

Usage: python3 scripts/compare_models.py [JIBSIM] [WORKDIR]
(default the repository's build/jibsim and a fresh temporary directory), from any
directory: the shipped scenario is found beside this script. Standard library only.

Ripple: the pressure minus its centred 0.1 s moving mean over 0.5-2.5 s (after the
start transients), its strongest line between 3 and 60 Hz on a 0.25 Hz grid (a direct
Fourier sum) and the rms of that residual.
"""
import cmath
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

# the repository: this script is its scripts/
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CASES = [
    ("paper", []),
    ("compressible", ["--set", 'hydraulics.model="compressible"']),
    ("compressible, calibrated, 0.5 % air", [os.path.join(ROOT, "scenarios", "paper2020_compressible.toml")]),
]


def run(jibsim, out, args):
    subprocess.run([jibsim, "run", *args, "-o", out], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "trajectory.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    # headers are name[unit] (docs/MEASURES.md), all SI; an empty field is absent
    cols = {k.split("[")[0]: [float(r[k]) if r[k] else math.nan for r in rows] for k in rows[0]}
    with open(os.path.join(out, "summary.json")) as f:
        return cols, json.load(f)


def ripple(t, p, t_a=0.5, t_b=2.5, window=0.1):
    dt = t[1] - t[0]
    half = int(round(window / dt)) // 2
    idx = [k for k in range(len(t)) if t_a <= t[k] <= t_b]
    x = []
    for k in idx:
        lo, hi = max(0, k - half), min(len(p), k + half + 1)
        x.append(p[k] - sum(p[lo:hi]) / (hi - lo))
    rms = math.sqrt(sum(v * v for v in x) / len(x))
    best, f_best, f = 0.0, 0.0, 3.0
    while f <= 60.0:
        s = abs(sum(v * cmath.exp(-2j * math.pi * f * t[k]) for v, k in zip(x, idx)))
        if s > best:
            best, f_best = s, f
        f += 0.25
    return f_best, rms


def main():
    jibsim = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "jibsim")
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="jibsim-compare-")
    for k, (name, args) in enumerate(CASES):
        c, j = run(jibsim, os.path.join(work, str(k)), args)
        t = c["time"]
        print(f"== {name}")
        for col in ["pA1", "pB1", "pA2", "pB2", "pA3", "pB3"]:
            i = max((i for i in range(len(t)) if t[i] > 0), key=lambda i: c[col][i])
            print(f"  peak {col}: {c[col][i] * 1e-6:.2f} MPa at {t[i]:.3f} s")
        m = j["measures"]
        for i in range(1, 4):
            print(f"  least pA{i} {m[f'min_pA{i}'] * 1e-6:.3f} MPa at {m[f't_min_pA{i}']} s, "
                  f"least pB{i} {m[f'min_pB{i}'] * 1e-6:.3f} MPa at {m[f't_min_pB{i}']} s")
        for col in ["p1", "p2", "p3"]:
            f, rms = ripple(t, c[col])
            print(f"  ripple {col}: {f:.2f} Hz, rms {rms * 1e-6:.3f} MPa")
        nu = c["nu"]
        i = max(range(len(t)), key=lambda i: abs(nu[i]))
        print(f"  largest |nu| {abs(nu[i]):.4f} rad at {t[i]:.3f} s")
        print(f"  final alpha {c['alpha'][-1]:.3f} rad, beta {c['beta'][-1]:.3f} rad, u3 {c['u3'][-1]:.3f} m")
        print(f"  largest relief flow {max(max(c['relief1']), max(c['relief2']), max(c['relief3']))} m^3/s")
        e = j["energy"]
        print(f"  energy in {e['hydraulic_input_J'] * 1e-3:.1f} kJ, dissipated {e['dissipated_J'] * 1e-3:.1f} kJ "
              f"({100 * e['dissipated_J'] / e['hydraulic_input_J']:.0f} %), stored {e['stored_in_oil_J'] * 1e-3:.1f} kJ, "
              f"work {e['work_J'] * 1e-3:.1f} kJ")
        s = j["solver"]
        print(f"  steps {s['steps']}, wall time {s['wall_time_s']:.2f} s")
        for w in j["warnings"]:
            print(f"  warning: {w}")


if __name__ == "__main__":
    main()
