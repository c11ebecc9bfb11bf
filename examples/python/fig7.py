"""Fig. 7 of the paper: the cargo's deviation nu from the vertical over time, for the
paper's case (all three drives moving at once), from jibsim's Python module.

    .venv/bin/python examples/python/fig7.py [out.png]

Prints the largest |nu| and its time (README: 0.2421 rad at 1.381 s) and, when
matplotlib is installed (Debian: python3-matplotlib), writes the figure as a PNG
(default fig7_nu.png in the current directory).
"""
import sys

import numpy as np

import jibsim


def main(out="fig7_nu.png"):
    # the paper's run: 10 s, a sample every millisecond, numpy arrays in SI units
    result = jibsim.simulate(jibsim.Scenario.paper())
    t, nu = result.time, result["nu"]
    k = int(np.argmax(np.abs(nu)))
    print(f"{result.status.reason} at t = {result.status.t} s, {len(result)} samples")
    print(f"largest |nu| = {abs(nu[k]):.4f} rad ({np.degrees(abs(nu[k])):.1f} deg) at t = {t[k]:.3f} s")

    # the figure, when matplotlib is there
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (python3-matplotlib): no figure written")
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, nu, lw=1.2, label="nu (jibsim)")
    ax.plot([t[k]], [nu[k]], "o", label=f"largest |nu| {abs(nu[k]):.4f} rad at {t[k]:.3f} s")
    ax.set_xlabel(f"time t [{result.units['time']}]")
    ax.set_ylabel(f"cargo deviation nu [{result.units['nu']}]")
    ax.set_title("Fig. 7: cargo deviation, the paper's case")
    ax.grid(True, alpha=0.4)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
