#!/usr/bin/env python3
"""check_doc_numbers.py - the numbers the docs quote from the tool's output are its output.

Runs `jibsim study combinations -o study`, `jibsim run -o out`, `jibsim run
scenarios/paper2020_compressible.toml -o compressible` and `jibsim chart load -o chart` in
WORK and checks:

- docs/STUDIES.md §2.1: every row of its copy of the study table is the row of
  study/study.md for that strategy, character for character, and so is the header;
- README.md's study table: each cell from study/study.csv, a group of strategies as
  "min-max" of its values (one value when they round alike), rounded as the table shows
  them: the cycle time to 3 significant digits, the residual sway amplitude in degrees to
  0.1, k1 to 0.01, R_O and R_E peaks in kN to 0.1;
- README.md's prose: the load chart's capacity at the start pose (`jibsim chart load`'s
  line), and the compressible run's largest sway with its time (summary.json, 4 digits);
- docs/MODEL.md's solver line of the paper's run ("takes N steps, N right-hand sides, N
  Jacobians, N error-test and N convergence failures and N CVODE (re)starts") and the
  steps of its comparison table and of docs/PERFORMANCE.md's BM_PaperRun row: summary.json
  `solver` of the run.

Prints one line a check, exits 1 if any fails.

    python3 scripts/check_doc_numbers.py JIBSIM_BINARY REPOSITORY WORK
"""
import csv
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

# README.md's rows: label -> the strategies of study.csv they summarise
README_GROUPS = {
    "all three at once (the paper's case)": lambda s: s == "all-at-once",
    "staggered starts, 0.5 s": lambda s: s == "stagger-0.5",
    "two at once, then the third": lambda s: s.startswith("pair-"),
    "one after another (6 orders)": lambda s: s.startswith("seq-"),
}
# README.md's columns after the label: (study.csv column, factor, format)
README_COLUMNS = [
    ("cycle_time[s]", 1.0, "#.3g"),
    ("residual_sway_amplitude[rad]", 180.0 / math.pi, ".1f"),
    ("dynamic_coefficient1[1]", 1.0, ".2f"),
    ("peak_reaction_O[N]", 1e-3, ".1f"),
    ("peak_reaction_E[N]", 1e-3, ".1f"),
]

failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)


def table_rows(text):
    """The lines of Markdown tables, by their first cell."""
    rows = {}
    for line in text.splitlines():
        if line.startswith("| ") and line.rstrip().endswith("|"):
            rows.setdefault(line.split("|")[1].strip(), line.rstrip())
    return rows


def cell_range(values, factor, spec):
    texts = [format(v * factor, spec) for v in (min(values), max(values))]
    return texts[0] if texts[0] == texts[1] else f"{texts[0]}-{texts[1]}"


def check_study(repo, study):
    md = table_rows((study / "study.md").read_text())
    docs = table_rows((repo / "docs" / "STUDIES.md").read_text())
    strategies = [k for k in md if k not in ("strategy", "---")]
    check(docs.get("strategy") == md["strategy"], "docs/STUDIES.md: the study table's header is study.md's")
    for s in strategies:
        check(docs.get(s) == md[s], f"docs/STUDIES.md: the row {s} is study.md's"
              + ("" if docs.get(s) == md[s] else f"\n  docs:     {docs.get(s)}\n  study.md: {md[s]}"))

    with open(study / "study.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    readme = table_rows((repo / "README.md").read_text())
    for label, member in README_GROUPS.items():
        group = [r for r in rows if member(r["strategy[text]"])]
        cells = [cell_range([float(r[col]) for r in group], factor, spec) for col, factor, spec in README_COLUMNS]
        want = "| " + " | ".join([label] + cells) + " |"
        have = readme.get(label)
        check(have == want, f"README.md: the study row '{label}'"
              + ("" if have == want else f"\n  README:    {have}\n  study.csv: {want}"))


def words(text):
    return " ".join(text.split())


def check_solver(repo, out):
    solver = json.loads((out / "summary.json").read_text())["solver"]
    model = words((repo / "docs" / "MODEL.md").read_text())
    m = re.search(r"The paper's run \(rtol 10⁻⁸, atol 10⁻¹⁰\) takes (\d+) steps, (\d+) right-hand sides, (\d+) "
                  r"Jacobians, (\d+) error-test and (\d+) convergence failures and (\d+) CVODE \(re\)starts", model)
    check(m is not None, "docs/MODEL.md: the paper's run's solver line is found")
    if m:
        names = ["steps", "rhs_evals", "jac_evals", "error_test_failures", "convergence_failures", "restarts"]
        quoted = dict(zip(names, (int(g) for g in m.groups())))
        actual = {n: solver[n] for n in names}
        check(quoted == actual, f"docs/MODEL.md: the solver line {quoted} is the run's {actual}")
    m = re.search(r"\| steps \(analytic Jacobian, energy account\) \| (\d+) \|", model)
    check(m is not None and int(m.group(1)) == solver["steps"],
          f"docs/MODEL.md: the comparison table's steps of the paper's run ({m and m.group(1)}) are {solver['steps']}")
    perf = words((repo / "docs" / "PERFORMANCE.md").read_text())
    m = re.search(r"`BM_PaperRun/record:0/analytic:1/energy:1/measure:1`\) \| [^|]* \| (\d+) steps \|", perf)
    check(m is not None and int(m.group(1)) == solver["steps"],
          f"docs/PERFORMANCE.md: BM_PaperRun's steps ({m and m.group(1)}) are {solver['steps']}")


def check_readme_prose(repo, work, chart_stdout):
    readme = words((repo / "README.md").read_text())
    m = re.search(r"at the paper's start pose the crane holds (\d+) kg, limited by cylinder (\d)", readme)
    c = re.search(r"at the start pose: capacity (\d+) kg at outreach \S+ m, limited by cylinder (\d)", chart_stdout)
    check(m is not None and c is not None and m.groups() == c.groups(),
          f"README.md: the start pose's capacity {m and m.groups()} is chart load's {c and c.groups()}")
    measures = json.loads((work / "compressible" / "summary.json").read_text())["measures"]
    want = f"{measures['largest_sway']:.4g} rad at {measures['t_largest_sway']:.4g} s"
    m = re.search(r"the sway peaks earlier, (\S+ rad at \S+ s)", readme)
    check(m is not None and m.group(1) == want,
          f"README.md: the compressible run's largest sway '{m and m.group(1)}' is '{want}'")


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    binary, repo, work = str(Path(argv[1]).resolve()), Path(argv[2]).resolve(), Path(argv[3]).resolve()
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    for args in (["study", "combinations", "-o", "study"], ["run", "-o", "out"],
                 ["run", str(repo / "scenarios" / "paper2020_compressible.toml"), "-o", "compressible"]):
        subprocess.run([binary, *args], cwd=work, check=True, stdout=subprocess.DEVNULL)
    chart = subprocess.run([binary, "chart", "load", "-o", "chart"], cwd=work, check=True,
                           capture_output=True, text=True).stdout
    check_study(repo, work / "study")
    check_solver(repo, work / "out")
    check_readme_prose(repo, work, chart)
    print(f"{len(failures)} of the checks failed" if failures else "every quoted number is the tool's")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
