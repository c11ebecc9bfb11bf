#!/usr/bin/env python3
"""compare_outputs.py - compares the outputs of two jibsim versions value by value.

Usage: python3 scripts/compare_outputs.py OLD_DIR NEW_DIR

OLD_DIR and NEW_DIR are output directories of the same command (`jibsim run`: trajectory.csv
and summary.json; `jibsim study`: study.csv and study.json), OLD from the jibsim before the
measures module (docs/MEASURES.md) or from this one, NEW from this one. Every old field is mapped to its new
name (RENAMES), and the two values compared with a relative tolerance of 1e-12; a null or
"nan" or empty old value matches an absent or null new one. Fields whose definition changed
on purpose (CHANGED, by new name) are listed with both values; any other difference is a
regression. Timing fields (wall_time_s) are skipped. Exit code 0 when there is no regression,
1 otherwise. Standard library only.
"""
import csv
import json
import math
import os
import re
import sys

RTOL = 1e-12  # both sides print the same double when its definition did not change

# the measures whose definition changed on purpose, with the reason
CHANGED = {
    r"peak_pressure[123]|t_peak_pressure[123]|largest_peak_pressure":
        "peak pressure is the largest |p_i| (was the largest signed p_i)",
    r"cycle_time":
        "the one valve-closing time: the end of the closing ramp from the samples (summary: the first "
        "sample after it; study: the stage bookkeeping's time)",
    r"extremes\.(f[123]|p[123]|alpha_ddot|beta_ddot|u3_ddot|nu_ddot|reaction_[OE]_[xy]|rope_tension"
    r"|p[AB][123]|Q[AB][123]|relief[123])\..*":
        "column extremes of quantities that jump at valve instants leave those samples out",
    r"study\..*\.(peak_force[123]|t_peak_force[123]|peak_reaction_[OE]|max_rope_tension"
    r"|dynamic_coefficient[123]|dynamic_coefficient_larger_holding[123])":
        "the study's peaks follow the valve-instant rule of measures.hpp (was a 1 us guard around "
        "its own open and close times)",
}


def changed_reason(name):
    for pattern, why in CHANGED.items():
        if re.fullmatch(pattern, name) or re.fullmatch(pattern, name.split(".")[-1]):
            return why
    return None


# ---------------------------------------------------------------------------------------
# reading

def number(x):
    """A float, or None for null / nan / empty / text."""
    if x is None or isinstance(x, bool):
        return None
    if isinstance(x, (int, float)):
        return None if math.isnan(x) else float(x)
    try:
        v = float(x)
        return None if math.isnan(v) else v
    except ValueError:
        return None


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    # the new headers are name[unit]: the name is the vocabulary name
    head = [h.split("[")[0] for h in rows[0]]
    return head, rows[1:]


def flatten(j, prefix=""):
    out = {}
    if isinstance(j, dict):
        for k, v in j.items():
            out.update(flatten(v, f"{prefix}{k}."))
    elif isinstance(j, list):
        for i, v in enumerate(j):
            out.update(flatten(v, f"{prefix}{i}."))
    else:
        out[prefix[:-1]] = j
    return out


# ---------------------------------------------------------------------------------------
# old -> new names

def summary_renames(old):
    """old flattened summary.json key -> new flattened key"""
    ren = {}
    for i in range(3):
        n = str(i + 1)
        for o, m in [("peak_force_N", "peak_force"), ("t_peak_force_s", "t_peak_force"),
                     ("peak_pressure_Pa", "peak_pressure"), ("t_peak_pressure_s", "t_peak_pressure"),
                     ("holding_force_before_N", "holding_force_before"),
                     ("holding_force_after_N", "holding_force_after"),
                     ("dynamic_coefficient", "dynamic_coefficient")]:
            ren[f"loads.cylinders.{i}.{o}"] = f"measures.{m}{n}"
        for o, m in [("peak_pA_Pa", "max_pA"), ("t_peak_pA_s", "t_max_pA"), ("peak_pB_Pa", "max_pB"),
                     ("t_peak_pB_s", "t_max_pB"), ("min_pA_Pa", "min_pA"), ("t_min_pA_s", "t_min_pA"),
                     ("min_pB_Pa", "min_pB"), ("t_min_pB_s", "t_min_pB"),
                     ("peak_relief_flow_m3_s", "peak_relief_flow"), ("t_first_relief_s", "t_first_relief")]:
            ren[f"hydraulics.cylinders.{i}.{o}"] = f"measures.{m}{n}"
    for joint, J in [("pivot_O", "O"), ("knuckle_E", "E")]:
        ren[f"loads.{joint}.peak_reaction_N"] = f"measures.peak_reaction_{J}"
        ren[f"loads.{joint}.t_peak_s"] = f"measures.t_peak_reaction_{J}"
        ren[f"loads.{joint}.static_reaction_N"] = f"measures.static_reaction_{J}"
        ren[f"loads.{joint}.dynamic_coefficient"] = f"measures.dynamic_coefficient_{J}"
    for o, m in [("rope.min_tension_N", "min_rope_tension"), ("rope.max_tension_N", "max_rope_tension"),
                 ("rope.t_first_slack_s", "t_rope_slack"), ("cargo.largest_sway_rad", "largest_sway"),
                 ("cargo.t_largest_sway_s", "t_largest_sway"), ("cargo.t_all_valves_closed_s", "cycle_time"),
                 ("cargo.residual_sway_rad", "residual_sway_peak"),
                 ("cargo.residual_amplitude_rad", "residual_sway_amplitude"),
                 ("cargo.max_outreach_m", "max_outreach"), ("cargo.final_outreach_m", "final_outreach"),
                 ("cargo.max_height_m", "max_height"), ("cargo.final_height_m", "final_height")]:
        ren[f"loads.{o}"] = f"measures.{m}"
    for key in old:  # everything else keeps its name (scenario, status, solver, extremes, energy, ...)
        ren.setdefault(key, key)
    return ren


# the energy totals and the paper's table also appear as measures: same numbers, checked too
SUMMARY_ALSO = {
    "energy.hydraulic_input_J": "measures.hydraulic_energy",
    "energy.dissipated_J": "measures.dissipated_energy",
    "energy.stored_in_oil_J": "measures.stored_energy",
    "energy.work_J": "measures.cylinder_work",
    "energy.lock_loss_J": "measures.lock_loss",
    "energy.mechanical_change_J": "measures.mechanical_energy_change",
    "energy.hydraulic_balance_residual_J": "measures.hydraulic_balance_residual",
    "energy.mechanical_balance_residual_J": "measures.mechanical_balance_residual",
}
PAPER_MEASURES = ["mean_u3_dot", "mean_alpha_dot", "mean_beta_dot", "start_pressure1", "start_pressure2",
                  "start_pressure3", "mean_p1", "mean_p2", "largest_sway"]

STUDY_CSV_RENAMES = {
    "cycle_time_s": "cycle_time", "largest_sway_rad": "largest_sway", "residual_sway_rad": "residual_sway_peak",
    "residual_amplitude_rad": "residual_sway_amplitude", "reaction_O_peak_N": "peak_reaction_O",
    "reaction_E_peak_N": "peak_reaction_E", "reaction_O_static_N": "static_reaction_O",
    "reaction_E_static_N": "static_reaction_E", "rope_tension_max_N": "max_rope_tension",
    "alpha_error_rad": "alpha_error", "beta_error_rad": "beta_error", "u3_error_m": "u3_error",
    "alpha_tolerance_rad": "alpha_tolerance", "beta_tolerance_rad": "beta_tolerance",
    "u3_tolerance_m": "u3_tolerance", "final_outreach_m": "final_outreach", "final_height_m": "final_height",
    "hydraulic_energy_J": "hydraulic_energy", "dissipated_energy_J": "dissipated_energy", "t_end_s": "t_end",
}
for _i in "123":
    STUDY_CSV_RENAMES.update({f"open{_i}_s": f"open_time{_i}", f"close{_i}_s": f"close_time{_i}",
                              f"p{_i}_peak_Pa": f"peak_pressure{_i}", f"f{_i}_peak_N": f"peak_force{_i}",
                              f"kd{_i}": f"dynamic_coefficient{_i}",
                              f"kd{_i}_larger_holding": f"dynamic_coefficient_larger_holding{_i}"})

STUDY_JSON_RENAMES = {
    "cycle_time_s": "measures.cycle_time", "largest_sway_rad": "measures.largest_sway",
    "residual_sway_rad": "measures.residual_sway_peak", "residual_amplitude_rad": "measures.residual_sway_amplitude",
    "peak_reaction_O_N": "measures.peak_reaction_O", "peak_reaction_E_N": "measures.peak_reaction_E",
    "static_reaction_O_N": "measures.static_reaction_O", "static_reaction_E_N": "measures.static_reaction_E",
    "max_rope_tension_N": "measures.max_rope_tension", "final_outreach_m": "measures.final_outreach",
    "final_height_m": "measures.final_height", "hydraulic_energy_J": "measures.hydraulic_energy",
    "dissipated_energy_J": "measures.dissipated_energy",
}
for _i in range(3):
    for _o, _m in [("peak_pressure_Pa", "peak_pressure"), ("peak_force_N", "peak_force"),
                   ("dynamic_coefficient", "dynamic_coefficient"),
                   ("dynamic_coefficient_larger_holding", "dynamic_coefficient_larger_holding")]:
        STUDY_JSON_RENAMES[f"{_o}.{_i}"] = f"measures.{_m}{_i + 1}"


# ---------------------------------------------------------------------------------------
# comparing

class Report:
    def __init__(self):
        self.same = 0
        self.changed = []     # (field, old, new, reason)
        self.regressions = []  # (field, old, new, what)

    def compare(self, field, old, new, new_name=None, absent_ok=False):
        name = new_name or field
        a, b = number(old), number(new)
        if a is None and b is None:
            if isinstance(old, str) and isinstance(new, str) and old != new and old != "nan" and new != "":
                self.add(name, old, new)
            else:
                self.same += 1
            return
        if a is not None and b is not None and abs(a - b) <= RTOL * max(abs(a), abs(b)):
            self.same += 1
            return
        self.add(name, old, new)

    def add(self, name, old, new):
        why = changed_reason(name)
        (self.changed if why else self.regressions).append((name, old, new, why or "differs"))


def compare_run(old_dir, new_dir, rep):
    # trajectory.csv: every column by name, every row
    oh, orows = read_csv(os.path.join(old_dir, "trajectory.csv"))
    nh, nrows = read_csv(os.path.join(new_dir, "trajectory.csv"))
    if len(orows) != len(nrows):
        rep.regressions.append(("trajectory.csv rows", len(orows), len(nrows), "row count"))
    for c, name in enumerate(oh):
        if name not in nh:
            rep.regressions.append((f"trajectory.csv:{name}", "column", "missing", "column gone"))
            continue
        k = nh.index(name)
        before = len(rep.regressions)
        for r in range(min(len(orows), len(nrows))):
            rep.compare(f"trajectory.csv:{name}", orows[r][c], nrows[r][k])
            if len(rep.regressions) > before + 3:
                break  # a few examples of a column are enough

    # summary.json: every old field under its new name
    old = json.load(open(os.path.join(old_dir, "summary.json")))
    new = json.load(open(os.path.join(new_dir, "summary.json")))
    fo, fn = flatten(old), flatten(new)
    absent = new.get("measures_absent", {})
    renames = summary_renames(fo)
    for key in fo:  # the fields OLD has (an OLD of this version has the new names)
        new_key = renames[key]
        if key.endswith("wall_time_s"):
            continue
        if new_key in fn:
            rep.compare(key, fo[key], fn[new_key], new_key)
        elif new_key.startswith("measures.") and new_key[len("measures."):] in absent:
            rep.compare(key, fo[key], None, new_key)
        else:
            rep.regressions.append((key, fo[key], "missing", f"no {new_key} in the new summary"))
    for key, new_key in SUMMARY_ALSO.items():
        if key in fo:
            rep.compare(key, fo[key], fn.get(new_key), new_key)
    for k, m in enumerate(PAPER_MEASURES):
        if f"paper_table.{k}.computed" in fo:
            rep.compare(f"paper_table.{k}.computed", fo[f"paper_table.{k}.computed"], fn.get(f"measures.{m}"),
                        f"measures.{m}")


def compare_study(old_dir, new_dir, rep):
    # study.csv, row by strategy, column by new name (10 significant digits on both sides)
    oh, orows = read_csv(os.path.join(old_dir, "study.csv"))
    nh, nrows = read_csv(os.path.join(new_dir, "study.csv"))
    new_by_name = {r[0]: r for r in nrows}
    for row in orows:
        nrow = new_by_name.get(row[0])
        if nrow is None:
            rep.regressions.append((f"study.csv:{row[0]}", "row", "missing", "strategy gone"))
            continue
        for c, name in enumerate(oh):
            new_name = STUDY_CSV_RENAMES.get(name, name)
            if new_name not in nh:
                rep.regressions.append((f"study.csv:{name}", "column", "missing", f"no {new_name}"))
                continue
            # the old study.csv had 10 significant digits, the new one every digit: compare at
            # the old precision (study.json below compares the full doubles)
            old_value, new_value = row[c], nrow[nh.index(new_name)]
            if number(new_value) is not None and number(old_value) is not None:
                old_value, new_value = f"{float(old_value):.10g}", f"{float(new_value):.10g}"
            rep.compare(f"study.csv.{row[0]}.{name}", old_value, new_value, f"study.{row[0]}.{new_name}")

    # study.json, full precision
    old = json.load(open(os.path.join(old_dir, "study.json")))
    new = json.load(open(os.path.join(new_dir, "study.json")))
    for key in ("options", "start", "target"):
        fo, fn = flatten(old[key]), flatten(new[key])
        for k in fo:
            rep.compare(f"study.json:{key}.{k}", fo[k], fn.get(k), f"study.json.{key}.{k}")
    new_rows = {r["strategy"]: r for r in new["strategies"]}
    for r in old["strategies"]:
        n = new_rows[r["strategy"]]
        fo, fn = flatten(r), flatten(n)
        for k in fo:
            nk = STUDY_JSON_RENAMES.get(k, k)
            if nk.startswith("measures.") and nk not in fn:
                rep.compare(k, fo[k], None, f"study.{r['strategy']}.{nk[len('measures.'):]}")
            else:
                rep.compare(k, fo[k], fn.get(nk), f"study.{r['strategy']}.{nk.replace('measures.', '')}")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    old_dir, new_dir = sys.argv[1], sys.argv[2]
    rep = Report()
    if os.path.exists(os.path.join(old_dir, "summary.json")):
        compare_run(old_dir, new_dir, rep)
    if os.path.exists(os.path.join(old_dir, "study.csv")):
        compare_study(old_dir, new_dir, rep)
    print(f"{old_dir} -> {new_dir}: {rep.same} values equal (relative {RTOL})")
    if rep.changed:
        print(f"{len(rep.changed)} values changed on purpose:")
        for name, old, new, why in rep.changed:
            print(f"  {name}: {old} -> {new}  ({why})")
    if rep.regressions:
        print(f"{len(rep.regressions)} REGRESSIONS:")
        for name, old, new, why in rep.regressions:
            print(f"  {name}: {old} -> {new}  ({why})")
    return 1 if rep.regressions else 0


if __name__ == "__main__":
    sys.exit(main())
