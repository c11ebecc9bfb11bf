"""A small sweep into pandas: the paper's case with the cargo mass m4 from 200 to 800 kg
through jibsim.sweep (the library's sweep, as `jibsim sweep --grid crane.m4=200:800:7`),
its results.csv as a DataFrame, and a plot of the largest and the residual sway against
the mass.

    .venv/bin/python examples/python/sweep_pandas.py [out.png]

Needs pandas (python3-pandas); the plot needs matplotlib (python3-matplotlib).
"""
import sys

import pandas as pd  # noqa: F401  (jibsim.sweep returns a DataFrame when pandas is there)

import jibsim


def main(out="sweep_m4.png"):
    # seven cases on two threads, one row each (SI units)
    df = jibsim.sweep(jibsim.Scenario.paper(), grid=["crane.m4=200:800:7"], threads=2)
    wanted = ["crane.m4[SI]", "status[text]", "largest_sway[rad]", "t_largest_sway[s]",
              "mean_pressure1[Pa]", "residual_sway_peak[rad]"]
    table = df[[c for c in wanted if c in df.columns]]
    print(table.to_string(index=False))

    # the plot, when matplotlib is there
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (python3-matplotlib): no figure written")
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(df["crane.m4[SI]"], df["largest_sway[rad]"], "o-", label="largest |nu| [rad]")
    ax.set_xlabel("cargo mass m4 [kg]")
    ax.set_ylabel("largest |nu| [rad]")
    if "residual_sway_peak[rad]" in df.columns:
        ax.plot(df["crane.m4[SI]"], df["residual_sway_peak[rad]"], "s--", label="residual sway [rad]")
    ax.grid(True, alpha=0.4)
    ax.legend()
    ax.set_title("The paper's case over the cargo mass")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
