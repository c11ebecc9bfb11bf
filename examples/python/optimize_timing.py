"""Valve timing against the cargo's sway: jibsim.optimize (the library's optimiser, as
`jibsim optimize --vary cylinder1.start=0:2 --vary cylinder2.start=0:2 --max-evals 40`)
moves the paper's crane to where its own motion is at 5 s, choosing when the first two
valves open so that the cargo swings least after the last valve has closed. Prints the
comparison table `jibsim optimize` writes (comparison.md) and plots nu(t) of the paper's
simultaneous opening against the optimum.

    .venv/bin/python examples/python/optimize_timing.py [out.png]

The plot needs matplotlib (python3-matplotlib).
"""
import sys

import jibsim


def main(out="optimize_sway.png"):
    # two decision variables, two starts, a small budget (a few seconds)
    sc = jibsim.Scenario.paper()
    o = jibsim.optimize(sc, vary=["cylinder1.start=0:2", "cylinder2.start=0:2"], starts=2, max_evals=40)
    print(o.files["comparison.md"])
    print("best timings:", ", ".join(f"{name} = {value:.3f} s" for name, value in o.x.items()))

    # the two runs again, for their trajectories
    baseline, best = jibsim.simulate(o.baseline), jibsim.simulate(o.best)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (python3-matplotlib): no figure written")
        return
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(baseline.time, baseline["nu"], label="simultaneous opening (the paper)")
    ax.plot(best.time, best["nu"], label="optimised valve starts")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("nu [rad]")
    ax.grid(True, alpha=0.4)
    ax.legend()
    ax.set_title("Cargo sway: the paper's timing against the optimum")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
