"""A small sweep into pandas: the paper's case with the cargo mass m4 from 200 to 800 kg
through jibsim.sweep (the library's sweep, as `jibsim sweep --grid crane.m4=200:800:7`),
its results.csv as a DataFrame, and a plot of the largest sway and the peak pressure of
steady pressure of cylinder 1 against the mass.

    .venv/bin/python examples/python/sweep_pandas.py [out.png]

Needs pandas (python3-pandas); the plot needs matplotlib (python3-matplotlib).
"""
import sys

import pandas as pd  # noqa: F401  (jibsim.sweep returns a DataFrame when pandas is there)

import jibsim


def main(out="sweep_m4.png"):
    # seven cases on two threads, one row each (SI units)
    df = jibsim.sweep(jibsim.Scenario.paper(), grid=["crane.m4=200:800:7"], threads=2)
    table = df[["crane.m4", "status", "nu_abs_max", "t_nu_abs_max", "p1_steady", "residual_sway"]]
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
    ax.plot(df["crane.m4"], df["nu_abs_max"], "o-", label="largest |nu| [rad]")
    ax.set_xlabel("cargo mass m4 [kg]")
    ax.set_ylabel("largest |nu| [rad]")
    ax2 = ax.twinx()
    ax2.plot(df["crane.m4"], df["p1_steady"] * 1e-6, "s--", color="tab:red", label="steady p1 [MPa]")
    ax2.set_ylabel("steady p1 (mean over 0.2-0.4 s) [MPa]")
    ax.grid(True, alpha=0.4)
    fig.legend(loc="upper left", bbox_to_anchor=(0.12, 0.88))
    ax.set_title("The paper's case over the cargo mass")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
