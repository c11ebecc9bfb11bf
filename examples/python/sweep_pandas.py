"""A small sweep into pandas: the paper's case with the cargo mass m4 from 200 to 800 kg
through jibsim.sweep (the library's sweep, as `jibsim sweep --grid crane.m4=200:800:7`),
its results.csv as a DataFrame, and a plot of the largest sway and the largest working
pressure against the mass. (The paper's valves never close, so its runs have no residual
sway: that column is empty, docs/MEASURES.md.)

    .venv/bin/python examples/python/sweep_pandas.py [out.png]

Needs pandas (python3-pandas); the plot needs matplotlib (python3-matplotlib).
"""
import sys

import pandas as pd  # noqa: F401  (jibsim.sweep returns a DataFrame when pandas is there)

import jibsim


def main(out="sweep_m4.png"):
    # seven cases on two threads, one row each (SI units)
    df = jibsim.sweep(jibsim.Scenario.paper(), grid=["crane.m4=200:800:7"], threads=2)
    # columns by their results.csv headers, name[unit] (docs/MEASURES.md)
    table = df[["crane.m4[kg]", "status[text]", "largest_sway[rad]", "t_largest_sway[s]",
                "mean_p1[Pa]", "largest_peak_pressure[Pa]"]]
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
    ax.plot(df["crane.m4[kg]"], df["largest_sway[rad]"], "o-", color="C0", label="largest |nu|")
    ax.set_xlabel("cargo mass m4 [kg]")
    ax.set_ylabel("largest |nu| [rad]")
    ax.grid(True, alpha=0.4)
    # the pressure on a second axis, in MPa for the reader
    ax2 = ax.twinx()
    ax2.plot(df["crane.m4[kg]"], df["largest_peak_pressure[Pa]"] / 1e6, "s--", color="C1",
             label="largest peak |p|")
    ax2.set_ylabel("largest peak |p| [MPa]")
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="upper center")
    ax.set_title("The paper's case over the cargo mass")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
