"""Tests of the Python module jibsim with the real interpreter (run by CTest as
python.jibsim; needs PYTHONPATH at the built module and JIBSIM_BINARY at the CLI).

The paper's case through Python is checked against the command-line tool's own files
(an independent path through the library: file writers, not the bindings), item access
against the scenario parser's checks, stepping against simulate(), a Python controller
against the trajectory it commands, and Ctrl-C against a run that would take minutes.
"""
import csv
import io
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
import unittest

import numpy as np

import jibsim

# CSV cells carry 10 significant digits ("{:.10g}", io/writers.cpp): relative error
# of a CSV value against the double it was written from
CSV_REL = 1e-9
# the README's numbers for the paper's case are rounded to 4 digits
README_NU = 0.2421  # largest |nu| [rad]
README_T = 1.381  # its time [s]
# the measures locate extremes in continuous time (docs/MEASURES.md): the largest |nu|
# of the 1 ms samples is below it by at most the crest missed between two samples,
# (omega dt)^2 / 8 of it for the cargo's swing (omega about 2 rad/s): 5e-7
BETWEEN_SAMPLES_REL = 1e-6


def cli_run(scenario_path=None, overrides=()):
    """Runs `jibsim run` into a temporary directory; returns (summary, csv rows)."""
    binary = os.environ["JIBSIM_BINARY"]
    with tempfile.TemporaryDirectory() as out:
        cmd = [binary, "run", "-o", out]
        if scenario_path:
            cmd.insert(2, scenario_path)
        for o in overrides:
            cmd += ["--set", o]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(out, "trajectory.csv")) as f:
            rows = list(csv.reader(f))
    return summary, rows


def largest_sway_row(summary):
    """The paper-table row of the largest |nu|."""
    rows = [r for r in summary["paper_table"] if "|nu|" in r["quantity"]]
    assert len(rows) == 1, rows
    return rows[0]


class PaperCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.result = jibsim.simulate(jibsim.Scenario.paper())
        cls.cli_summary, cls.cli_rows = cli_run()

    def test_completes(self):
        self.assertEqual(self.result.status.reason, "completed")
        self.assertTrue(self.result.status.ok)

    def test_largest_sway_equals_cli(self):
        nu = self.result["nu"]
        k = int(np.argmax(np.abs(nu)))
        row = largest_sway_row(self.cli_summary)
        # the same library run, written by the CLI through JSON; its measure is the crest
        # in continuous time, the samples' largest a little below it, within a sample
        self.assertLessEqual(abs(nu[k]), row["computed"])
        self.assertAlmostEqual(abs(nu[k]), row["computed"], delta=BETWEEN_SAMPLES_REL * row["computed"])
        self.assertAlmostEqual(self.result.time[k], row["at_time"], delta=1e-3)
        # and the README's rounded numbers
        self.assertAlmostEqual(abs(nu[k]), README_NU, delta=0.5e-4)
        self.assertAlmostEqual(self.result.time[k], README_T, delta=0.5e-3)

    def test_arrays_have_the_trajectory_length(self):
        header, data = self.cli_rows[0], self.cli_rows[1:]
        # trajectory.csv names its columns name[unit] (docs/MEASURES.md)
        units = self.result.units
        self.assertEqual(header, [f"{c}[{units[c]}]" for c in self.result.columns])
        self.assertEqual(len(self.result), len(data))
        for name in self.result.columns:
            a = self.result[name]
            self.assertIsInstance(a, np.ndarray)
            self.assertEqual(a.dtype, np.float64)
            self.assertEqual(a.shape, (len(data),))
        # nu against the CSV's 10 digits
        col = header.index("nu[rad]")
        cli_nu = np.array([float(r[col]) for r in data])
        np.testing.assert_allclose(self.result["nu"], cli_nu, rtol=CSV_REL, atol=1e-300)

    def test_units_and_summary(self):
        self.assertEqual(self.result.units["nu"], "rad")
        self.assertEqual(self.result.units["time"], "s")
        self.assertEqual(self.result.summary["status"], self.cli_summary["status"])
        self.assertEqual(self.result.summary["paper_table"], self.cli_summary["paper_table"])

    def test_measures(self):
        measures = self.result.measures
        self.assertEqual(measures, self.cli_summary["measures"])
        sampled = np.max(np.abs(self.result["nu"]))
        self.assertGreaterEqual(measures["largest_sway"], sampled)
        self.assertAlmostEqual(measures["largest_sway"], sampled, delta=BETWEEN_SAMPLES_REL * sampled)

    def test_to_pandas(self):
        import pandas  # python3-pandas, installed with the build packages (scripts/lib.sh)

        df = self.result.to_pandas()
        self.assertIsInstance(df, pandas.DataFrame)
        self.assertEqual(list(df.columns), self.result.columns)
        self.assertEqual(len(df), len(self.result))
        for name in self.result.columns:
            np.testing.assert_array_equal(df[name].to_numpy(), self.result[name])

    def test_without_pandas(self):
        # a user without pandas: the import fails (a None entry in sys.modules makes
        # `import pandas` raise ImportError), to_pandas says what to install and sweep
        # returns the columns of results.csv as text
        script = textwrap.dedent("""
            import json, sys
            sys.modules["pandas"] = None
            import jibsim
            sc = jibsim.Scenario.paper()
            sc["solver.t_end"] = 0.5
            r = jibsim.simulate(sc)
            try:
                r.to_pandas()
                message = None
            except ImportError as e:
                message = str(e)
            rows = jibsim.sweep(sc, grid=["crane.m4=300:700:2"])
            print(json.dumps({"message": message, "type": type(rows).__name__,
                              "m4": rows["crane.m4[kg]"], "sway": rows["largest_sway[rad]"]}))
        """)
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
        got = json.loads(done.stdout)
        self.assertIn("python3-pandas", got["message"])
        self.assertEqual(got["type"], "dict")
        self.assertEqual([float(v) for v in got["m4"]], [300.0, 700.0])
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 0.5
        sc["crane.m4"] = 700.0
        self.assertEqual(float(got["sway"][1]), jibsim.simulate(sc).measures["largest_sway"])

    def test_bad_column(self):
        with self.assertRaises(KeyError):
            self.result["no_such_column"]


class ScenarioItems(unittest.TestCase):
    def test_read_and_set(self):
        sc = jibsim.Scenario.paper()
        self.assertEqual(sc["crane.m4"], 500.0)
        sc["crane.m4"] = 700
        self.assertEqual(sc["crane.m4"], 700.0)
        self.assertEqual(sc.overrides, ["crane.m4=700"])

    def test_inertia_follows_mass_like_set(self):
        # the paper file gives no J1: it follows m1 l1^2 / 3 under --set, and here
        sc = jibsim.Scenario.paper()
        sc["crane.m1"] = 400.0
        self.assertAlmostEqual(sc["crane.J1"], 400.0 * 4.0**2 / 3.0, delta=1e-9)

    def test_negative_mass_is_an_input_error(self):
        sc = jibsim.Scenario.paper()
        with self.assertRaises(jibsim.InputError) as caught:
            sc["crane.m1"] = -5.0
        e = caught.exception
        self.assertIsInstance(e, ValueError)
        self.assertEqual(e.key, "crane.m1")
        self.assertEqual(e.source, "override")
        self.assertIn("-5", e.value)
        self.assertTrue(e.reason)
        # refused: the scenario is unchanged
        self.assertEqual(sc["crane.m1"], 350.0)
        self.assertEqual(sc.overrides, [])

    def test_unknown_key(self):
        sc = jibsim.Scenario.paper()
        with self.assertRaises(jibsim.InputError) as caught:
            sc["crane.mass"] = 1.0
        self.assertEqual(caught.exception.key, "crane.mass")
        with self.assertRaises(KeyError):
            sc["crane.mass"]

    def test_the_simulator_integrates_the_slewing_crane(self):
        # the state holds phi, psi and their rates after the planar nine; the slew, opened
        # and shut again by ramps, turns the crane and stays where it was shut
        sc = jibsim.Scenario.paper()
        sc["slewing.spool"] = [[0.0, 0.0], [0.5, 0.6], [3.0, 0.6], [3.5, 0.0]]
        sim = jibsim.Simulator(sc)
        self.assertEqual(len(sim.state), 13)
        sim.advance_to(4.0)
        phi = sim.state[9]
        self.assertGreater(phi, 0.1)
        self.assertEqual(sim.state[11], 0.0)
        self.assertEqual(sim.advance_to(sc["solver.t_end"]).reason, "completed")
        self.assertEqual(sim.state[9], phi)

    def test_the_slewing_crane_s_columns_reach_python(self):
        # a slewing run's Result and Simulator.sample have the slewing columns, a planar
        # run's none; the world tip is the planar tip moved out by the offset, turned by phi
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 1.0
        self.assertNotIn("phi", jibsim.simulate(sc))
        sc["slewing.spool"] = [[0.0, 0.0], [0.2, 0.6]]
        r = jibsim.simulate(sc)
        self.assertEqual(r.status.reason, "completed")
        self.assertTrue(r.summary["physical"])
        for column in ("phi", "psi", "torque_slew", "rope_angle", "tip_world_x", "bearing_tilting_moment"):
            self.assertIn(column, r.columns)
            self.assertTrue(np.all(np.isfinite(r[column])), column)
        self.assertEqual(r.units["bearing_tilting_moment"], "N m")
        radius = sc["slewing.offset"] + r["tip_x"]
        np.testing.assert_allclose(r["tip_world_x"], radius * np.cos(r["phi"]), rtol=0, atol=1e-12)
        np.testing.assert_allclose(r["tip_world_y"], radius * np.sin(r["phi"]), rtol=0, atol=1e-12)
        self.assertGreater(r["phi"][-1], 0.01)
        self.assertIn("rope_angle", r.summary["extremes"])
        self.assertGreater(r.measures["largest_rope_angle"], 0.0)
        self.assertGreaterEqual(r.measures["largest_rope_angle"], float(np.max(r["rope_angle"])))
        self.assertNotIn("largest_rope_angle", jibsim.simulate(jibsim.Scenario.paper()).measures)
        sim = jibsim.Simulator(sc)
        sim.advance_to(0.5)
        self.assertAlmostEqual(sim.sample["phi"], sim.state[9], places=15)

    def test_a_slewing_key_makes_the_slewing_crane(self):
        # the planar crane holds no slewing key; setting one enables the [slewing] table
        sc = jibsim.Scenario.paper()
        self.assertNotIn("slewing.j0", sc)
        self.assertNotIn("initial.psi", sc.keys())
        sc["slewing.j0"] = 250.0
        self.assertEqual(sc["slewing.j0"], 250.0)
        self.assertEqual(sc["slewing.direction"], "positive")
        self.assertEqual(sc["initial.psi"], 0.0)
        self.assertEqual(jibsim.Scenario.from_toml(sc.to_toml()).to_dict(), sc.to_dict())
        with self.assertRaises(jibsim.InputError) as caught:
            sc["initial.psi"] = 1.6
        self.assertEqual(caught.exception.key, "initial.psi")

    def test_schedule_and_toml_round_trip(self):
        sc = jibsim.Scenario.paper()
        sc["cylinder1.spool"] = [[0.0, 0.0], [0.2, 1.0], [1.0, 1.0], [1.1, 0.0]]
        self.assertEqual(sc["cylinder1.spool"], [[0.0, 0.0], [0.2, 1.0], [1.0, 1.0], [1.1, 0.0]])
        back = jibsim.Scenario.from_toml(sc.to_toml())
        self.assertEqual(back.to_dict(), sc.to_dict())

    def test_load_and_bad_file(self):
        path = os.path.join(os.environ["JIBSIM_SOURCE_DIR"], "scenarios", "paper2020.toml")
        self.assertEqual(jibsim.Scenario.load(path).to_dict(), jibsim.Scenario.paper().to_dict())
        with self.assertRaises(jibsim.InputError) as caught:
            jibsim.Scenario.from_toml("[crane]\nm1 = -1.0\n", "bad.toml")
        self.assertEqual(caught.exception.source, "bad.toml")
        self.assertEqual(caught.exception.key, "crane.m1")

    def test_set_equals_cli_set(self):
        sc = jibsim.Scenario.paper()
        sc["crane.m4"] = 700
        sc["solver.t_end"] = 2.0
        summary, _ = cli_run(overrides=["crane.m4=700", "solver.t_end=2.0"])
        r = jibsim.simulate(sc)
        self.assertEqual(largest_sway_row(r.summary), largest_sway_row(summary))


class Sweep(unittest.TestCase):
    def test_cases_equal_simulate(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 2.0
        rows = jibsim.sweep(sc, grid=["crane.m4=300:700:3"], threads=2)
        if not isinstance(rows, dict):  # a DataFrame
            rows = {c: [str(v) for v in rows[c]] for c in rows.columns}
        # results.csv names its columns name[unit] (docs/MEASURES.md)
        self.assertEqual(len(rows["status[text]"]), 3)
        for m4, nu_max in zip(rows["crane.m4[kg]"], rows["largest_sway[rad]"]):
            case = sc.copy()
            case["crane.m4"] = float(m4)
            nu = jibsim.simulate(case).measures["largest_sway"]
            self.assertAlmostEqual(float(nu_max), nu, delta=CSV_REL * nu)

    def test_bad_axis(self):
        with self.assertRaises(jibsim.InputError):
            jibsim.sweep(jibsim.Scenario.paper(), grid=["crane.m4=1:2"])


class Stepping(unittest.TestCase):
    def short_paper(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 3.0
        return sc

    def test_pieces_give_simulate(self):
        sc = self.short_paper()
        whole = jibsim.simulate(sc)
        sim = jibsim.Simulator(sc)
        t = 0.0
        while not sim.finished:
            t = min(t + 0.137, 3.0)
            sim.advance_to(t)
        self.assertEqual(sim.status.reason, "completed")
        pieces = sim.result()
        for name in ("time", "nu", "p1", "f2", "u3"):
            np.testing.assert_array_equal(pieces[name], whole[name])

    def test_state_sample_time(self):
        sim = jibsim.Simulator(self.short_paper())
        self.assertEqual(sim.advance_to(0.5).reason, "running")
        self.assertEqual(sim.time, 0.5)
        self.assertEqual(sim.sample["time"], 0.5)
        self.assertEqual(sim.state[3], sim.sample["nu"])
        sim.reset()
        self.assertEqual(sim.time, 0.0)

    def test_bad_time(self):
        sim = jibsim.Simulator(self.short_paper())
        sim.advance_to(1.0)
        with self.assertRaises(jibsim.InputError) as caught:
            sim.advance_to(0.5)
        self.assertEqual(caught.exception.key, "t")

    def test_set_valve(self):
        sim = jibsim.Simulator(self.short_paper())
        sim.advance_to(1.0)
        sim.set_valve(3, 0.0)
        sim.advance_to(2.0)
        self.assertEqual(sim.opening(3), 0.0)
        # the telescope's valve (cylinder 3) closed at 1 s: its rod stands still after
        self.assertEqual(sim.sample["u3_dot"], 0.0)
        for wrong in (0, 4):
            with self.assertRaises(jibsim.InputError):
                sim.set_valve(wrong, 0.5)


class Controller(unittest.TestCase):
    PERIOD = 0.05  # [s]
    # a held rod's coordinate and rate are constant up to round-off of the constraint
    # solution (about 1e-22 rad/s seen), far below any motion of an open valve
    HELD = 1e-12  # [rad, rad/s]

    def test_called_at_its_period_and_changes_the_run(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 2.0
        calls = []

        # close the first section's valve once it has turned by 0.1 rad
        def controller(t, sample):
            calls.append(t)
            if sample["alpha"] > -0.3 + 0.1:
                return {1: 0.0}
            return None

        sim = jibsim.Simulator(sc)
        r = sim.run(controller, self.PERIOD)
        self.assertEqual(r.status.reason, "completed")
        # at 0, 0.05, ..., 1.95 s
        expected = [k * self.PERIOD for k in range(40)]
        np.testing.assert_allclose(calls, expected, rtol=0, atol=1e-12)
        # the command is in the trajectory from its control instant on
        t_close = next(t for t in calls if t > 0 and r["opening1"][r.time <= t + 1e-12][-1] == 0.0)
        after = r.time > t_close + 1e-9
        self.assertTrue(np.all(r["opening1"][after] == 0.0))
        # the closed valve holds the section: alpha stays where it was
        alpha = r["alpha"][after]
        np.testing.assert_allclose(alpha, alpha[0], rtol=0, atol=self.HELD)
        self.assertLess(np.max(np.abs(r["alpha_dot"][after])), self.HELD)
        # and the run differs from the open-loop one, where the section goes on turning
        # at about its steady rate (0.077 rad/s, the README's table): at least half of
        # that over the time after the close
        open_loop = jibsim.simulate(sc)
        self.assertGreater(open_loop["alpha"][-1] - r["alpha"][-1], 0.5 * 0.077 * (2.0 - t_close))

    def test_a_controller_slews_the_crane(self):
        # the slew valve answers to "slew" in a dict and to a fourth opening in a sequence,
        # and both answers give one run; a command ramp gives the run of the same ramp
        # written in the scenario's slew schedule
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 3.0
        sc["slewing.spool"] = [[0.0, 0.0]]
        sim = jibsim.Simulator(sc)
        self.assertEqual(sim.opening("slew"), 0.0)
        by_dict = sim.run(lambda t, s: {"slew": 0.5} if t >= 1.0 - 1e-12 else None, self.PERIOD)
        self.assertEqual(sim.opening("slew"), 0.5)
        sim.reset()
        by_sequence = sim.run(lambda t, s: [None, None, None, 0.5] if t >= 1.0 - 1e-12 else None, self.PERIOD)
        for r in (by_dict, by_sequence):
            self.assertEqual(r.status.reason, "completed")
            self.assertTrue(r.summary["physical"])
        np.testing.assert_array_equal(by_sequence["phi"], by_dict["phi"])
        # the crane turned after the command, and not before it
        before = by_dict.time <= 1.0
        self.assertEqual(float(np.max(np.abs(by_dict["phi"][before]))), 0.0)
        self.assertTrue(np.all(by_dict["opening_slew"][~before] == 0.5))
        self.assertGreater(by_dict["phi"][-1], 0.05)

        sim.reset()
        sim.advance_to(1.0)
        sim.set_valve("slew", 0.5, ramp=0.5)
        sim.advance_to(3.0)
        commanded = sim.result()
        scheduled = sc.copy()
        scheduled["slewing.spool"] = [[0.0, 0.0], [1.0, 0.0], [1.5, 0.5]]
        written = jibsim.simulate(scheduled)
        np.testing.assert_allclose(commanded["opening_slew"], written["opening_slew"], rtol=0, atol=1e-15)
        # two integrations of one model, one of them going on across the ramp's start
        # (ramp continuation) where the other restarts at a corner: equal to the solver's
        # tolerance, 100 times its rtol of each column's range
        for column in ("phi", "phi_dot", "alpha", "nu", "psi"):
            scale = max(float(np.max(np.abs(written[column]))), 1e-3)
            np.testing.assert_allclose(commanded[column], written[column], rtol=0,
                                       atol=100 * sc["solver.rtol"] * scale, err_msg=column)

    def test_the_planar_crane_has_no_slew_valve(self):
        sim = jibsim.Simulator(jibsim.Scenario.paper())
        with self.assertRaises(jibsim.InputError) as caught:
            sim.opening("slew")
        self.assertEqual(caught.exception.key, "valve")
        with self.assertRaises(jibsim.InputError) as caught:
            sim.set_valve("slew", 0.5)
        self.assertEqual(caught.exception.key, "opening")
        self.assertIn("slewing crane", str(caught.exception))
        with self.assertRaises(jibsim.InputError) as caught:
            sim.run(lambda t, s: {"slew": 0.5}, self.PERIOD)
        self.assertIn("slewing crane", str(caught.exception))
        # four openings on the planar crane: the answer's forms named as everywhere else
        with self.assertRaises(jibsim.InputError) as caught:
            sim.run(lambda t, s: (0.0, 0.0, 0.0, 0.5), self.PERIOD)
        self.assertEqual(caught.exception.key, "openings")
        self.assertIn("4 values", str(caught.exception))
        self.assertIn("{valve: opening}", str(caught.exception))
        for wrong in ("Slew", 4, 0, 1.0):
            with self.assertRaises(jibsim.InputError) as caught:
                sim.set_valve(wrong, 0.0)
            self.assertEqual(caught.exception.key, "valve")

    def test_bad_answer(self):
        sim = jibsim.Simulator(jibsim.Scenario.paper())
        with self.assertRaises(jibsim.InputError):
            sim.run(lambda t, s: [0.5], 0.1)
        with self.assertRaises(ZeroDivisionError):
            sim.run(lambda t, s: 1 / 0, 0.1)


class Interrupt(unittest.TestCase):
    DELAY = 0.3  # [s] until SIGINT
    # time from SIGINT to KeyboardInterrupt: pieces last 10-50 ms of wall time
    # (python/src/simulator.cpp); the rest is slack for a loaded machine
    REACTION = 1.0  # [s]

    def test_ctrl_c_interrupts_simulate(self):
        # a run of many minutes: the valves stay closed and the cargo swings on, with
        # tight tolerances
        sc = jibsim.Scenario.paper()
        for c in (1, 2, 3):
            sc[f"cylinder{c}.spool"] = [[0.0, 0.0]]
        sc["initial.nu"] = 0.3
        sc["solver.output_dt"] = 1.0
        sc["solver.t_end"] = 1.0e5
        sc["solver.rtol"] = 1e-12
        timer = threading.Timer(self.DELAY, os.kill, (os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                jibsim.simulate(sc)
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - start, self.DELAY + self.REACTION)


def cli_optimize(args):
    """Runs `jibsim optimize` with `args`; returns {file name: text} of its output."""
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([os.environ["JIBSIM_BINARY"], "optimize", "-o", out] + args, check=True,
                       stdout=subprocess.DEVNULL)
        files = {}
        for name in os.listdir(out):
            with open(os.path.join(out, name)) as f:
                files[name] = f.read()
    return files


def without_wall_time(name, text):
    """A file of the optimiser with its wall time (which differs between runs) taken out."""
    if name == "result.json":
        doc = json.loads(text)
        doc.pop("wall_time_s")
        return doc
    return re.sub(r"Wall time [0-9.]+ s", "Wall time - s", text)


def csv_float(cell):
    """A CSV cell of round-trip digits as the double it was written from (empty: NaN)."""
    return float(cell) if cell else math.nan


class Optimize(unittest.TestCase):
    # a small problem: two variables, two starts, a few evaluations of 3 s runs
    VARY = ["cylinder1.start=0:0.5", "cylinder2.start=0:0.5:0.1"]
    KEYWORDS = dict(fix=["cylinder3.level=0.8"], target_time=1.0, starts=2, max_evals=6, t_end=3.0,
                    threads=1, seed=3)
    CLI = ["--vary", VARY[0], "--vary", VARY[1], "--fix", "cylinder3.level=0.8", "--target-time", "1",
           "--starts", "2", "--max-evals", "6", "--t-end", "3", "--threads", "1", "--seed", "3"]

    @classmethod
    def setUpClass(cls):
        cls.result = jibsim.optimize(jibsim.Scenario.paper(), vary=cls.VARY, **cls.KEYWORDS)
        cls.cli_files = cli_optimize(cls.CLI)

    def test_files_equal_the_cli(self):
        self.assertEqual(sorted(self.result.files), sorted(self.cli_files))
        for name, text in self.cli_files.items():
            self.assertEqual(without_wall_time(name, self.result.files[name]), without_wall_time(name, text), name)

    def test_values_equal_the_cli_files(self):
        # result.json through Python's json (round-trip digits) and the values behind it
        cli = json.loads(self.cli_files["result.json"])
        summary = self.result.summary
        self.assertEqual(summary["objective"], cli["objective"])
        self.assertEqual(self.result.objective, cli["objective"])
        self.assertEqual(self.result.status, cli["status"])
        self.assertEqual(self.result.x, {v["name"]: v["best"] for v in cli["variables"]})
        self.assertEqual(self.result.evaluations, cli["evaluations"])
        # convergence.csv as arrays, to the last bit
        rows = list(csv.reader(io.StringIO(self.cli_files["convergence.csv"])))
        header, data = rows[0], rows[1:]
        history = self.result.history
        self.assertEqual(list(history), header)
        for k, name in enumerate(header):
            np.testing.assert_array_equal(history[name], [csv_float(r[k]) for r in data], name)
        self.assertEqual(len(data), self.result.evaluations)

    def test_best_scenario_gives_its_measures(self):
        # the optimum's scenario run again through simulate gives the measures it was chosen by
        best = self.result.best
        self.assertEqual(best.to_toml(), self.cli_files["best.toml"])
        for scenario, which in ((best, "best"), (self.result.baseline, "baseline")):
            r = jibsim.simulate(scenario, sample_loads=False, energy_account=False)
            expected = self.result.summary[which]["measures"]["residual_sway_amplitude"]
            self.assertEqual(r.measures["residual_sway_amplitude"], expected, which)

    def test_write(self):
        with tempfile.TemporaryDirectory() as out:
            self.result.write(out)
            with open(os.path.join(out, "convergence.csv")) as f:
                self.assertEqual(f.read(), self.result.files["convergence.csv"])

    def test_bad_options_are_input_errors(self):
        sc = jibsim.Scenario.paper()
        for kwargs, key, value in (
                (dict(vary=["cylinder1.start=1:0"]), "vary", "cylinder1.start=1:0"),
                (dict(vary=self.VARY, method="newton"), "method", "newton"),
                (dict(vary=self.VARY, objective="no_such_measure"), "objective", "no_such_measure"),
                (dict(vary=self.VARY, fix=["cylinder1.start=0.2"]), "fix", "cylinder1.start=0.2")):
            with self.assertRaises(jibsim.InputError) as caught:
                jibsim.optimize(sc, **kwargs)
            self.assertIsInstance(caught.exception, ValueError)
            self.assertEqual(caught.exception.key, key, kwargs)
            self.assertEqual(caught.exception.value, value, kwargs)


class OptimizeProblem(unittest.TestCase):
    """A problem file through problem= against `jibsim optimize --problem`, with options
    laid over it the same way on both sides."""
    PROBLEM = textwrap.dedent("""\
        format_version = 1

        [crane]
        m4 = 450.0

        [optimize]
        vary = ["cylinder1.start=0:0.5", "cylinder2.start=0:0.5:0.1"]
        fix = ["cylinder3.level=0.8"]
        target_time = 1.0
        starts = 2
        max_evals = 8
        t_end = 3.0
        seed = 3
        """)

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)
        self.path = os.path.join(self.dir.name, "problem.toml")
        with open(self.path, "w") as f:
            f.write(self.PROBLEM)

    def assert_files_equal(self, result, cli_files):
        self.assertEqual(sorted(result.files), sorted(cli_files))
        for name, text in cli_files.items():
            self.assertEqual(without_wall_time(name, result.files[name]), without_wall_time(name, text), name)

    def test_the_file_alone_equals_the_cli(self):
        result = jibsim.optimize(problem=self.path, threads=1)
        self.assert_files_equal(result, cli_optimize(["--problem", self.path, "--threads", "1"]))
        # the file's scenario is the base: its cargo mass, not the paper's
        self.assertEqual(result.baseline["crane.m4"], 450.0)
        self.assertEqual(result.evaluations, 8)

    def test_keywords_over_the_file_equal_the_cli_options_over_it(self):
        # a variable replaced by name, one added, a budget and the seed changed
        result = jibsim.optimize(problem=self.path, vary=["cylinder2.start=0:0.4", "cylinder3.start=0:0.3"],
                                 max_evals=9, seed=5, threads=1)
        cli = cli_optimize(["--problem", self.path, "--vary", "cylinder2.start=0:0.4", "--vary",
                            "cylinder3.start=0:0.3", "--max-evals", "9", "--seed", "5", "--threads", "1"])
        self.assert_files_equal(result, cli)
        self.assertEqual(list(result.x), ["cylinder1.start", "cylinder2.start", "cylinder3.start"])
        self.assertEqual(result.evaluations, 9)

    def test_a_design_optimisation_equals_the_cli(self):
        # a linkage dimension for the capacity at full outreach on a coarse chart grid
        args = dict(vary=["linkage.OB=0.4:0.6"], objective="-1e-3*full_outreach_capacity", starts=1,
                    max_evals=6, chart_grid=(11, 11, 3), threads=1)
        result = jibsim.optimize(jibsim.Scenario.paper(), **args)
        cli = cli_optimize(["--vary", "linkage.OB=0.4:0.6", "--objective", "-1e-3*full_outreach_capacity",
                            "--starts", "1", "--max-evals", "6", "--chart-grid", "11:11:3", "--threads", "1"])
        self.assert_files_equal(result, cli)
        self.assertIn("chart_grid = [11, 11, 3]", result.files["problem.toml"])
        # the capacity grows with OB (docs/STUDIES.md §3.3): the optimum is at the upper bound
        self.assertGreater(result.x["linkage.OB"], 0.55)

    def test_a_given_scenario_replaces_the_files(self):
        result = jibsim.optimize(jibsim.Scenario.paper(), problem=self.path, threads=1)
        self.assertEqual(result.baseline["crane.m4"], jibsim.Scenario.paper()["crane.m4"])

    def test_bad_problems_are_input_errors(self):
        with self.assertRaises(jibsim.InputError) as caught:
            jibsim.optimize()
        self.assertEqual(caught.exception.key, "scenario")
        with open(self.path, "a") as f:
            f.write('method = "newton"\n')
        with self.assertRaises(jibsim.InputError) as caught:
            jibsim.optimize(problem=self.path)
        self.assertEqual(caught.exception.value, "newton")
        self.assertIn("problem.toml", str(caught.exception))


class Calibrate(unittest.TestCase):
    TARGET = 0.08  # mean alpha_dot over the window [rad/s], near the paper's 0.077
    WINDOW = (0.2, 0.4)  # [s]

    @classmethod
    def setUpClass(cls):
        cls.result = jibsim.calibrate(jibsim.Scenario.paper(), targets={"alpha_dot": cls.TARGET})

    def test_equals_the_cli(self):
        out = subprocess.run([os.environ["JIBSIM_BINARY"], "calibrate", "--target", f"alpha_dot={self.TARGET}"],
                             check=True, capture_output=True, text=True).stdout
        # the command prints every flow with round-trip digits ("{:.17g}")
        printed = [float(m) for m in re.findall(r"^\s+cylinder[123]\s+(\S+)", out, re.M)]
        self.assertEqual(printed, [c["qmax_m3_per_s"] for c in self.result["cylinders"]])
        self.assertEqual([c["calibrated"] for c in self.result["cylinders"]], [True, False, False])
        self.assertTrue(self.result["converged"])
        self.assertIn(f"after {self.result['iterations']} iterations ({self.result['simulations']} runs)", out)

    def test_is_the_clis_calibration_json(self):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([os.environ["JIBSIM_BINARY"], "calibrate", "--target", f"alpha_dot={self.TARGET}",
                            "-o", d], check=True, capture_output=True)
            with open(os.path.join(d, "calibration.json")) as f:
                written = json.load(f)
        self.assertEqual(self.result, written)
        target, = self.result["targets"]
        self.assertEqual((target["rate"], target["unit"], target["cylinder"]), ("alpha_dot", "rad/s", 1))

    def test_flow_gives_the_rate(self):
        # the calibrated flow in a scenario, run by simulate: its mean rate over the window
        sc = jibsim.Scenario.paper()
        qmax = [c["qmax_m3_per_s"] for c in self.result["cylinders"]]
        sc["cylinder1.qmax"] = qmax[0]
        sc["solver.t_end"] = self.WINDOW[1]
        r = jibsim.simulate(sc)
        alpha = np.interp(self.WINDOW, r.time, r["alpha"])
        rate = (alpha[1] - alpha[0]) / (self.WINDOW[1] - self.WINDOW[0])
        # Newton stops within rel_tol = 1e-9; samples on the window's ends (output_dt 1 ms)
        self.assertAlmostEqual(rate, self.TARGET, delta=1e-8 * self.TARGET)
        self.assertAlmostEqual(self.result["targets"][0]["achieved"], self.TARGET, delta=1e-9 * self.TARGET)
        # the other cylinders keep the paper's flows
        self.assertEqual(qmax[1:], [sc["cylinder2.qmax"], sc["cylinder3.qmax"]])

    def test_bad_input_is_an_input_error(self):
        sc = jibsim.Scenario.paper()
        for kwargs, key in ((dict(targets={"gamma_dot": 0.1}), "target"),
                            (dict(targets={"alpha_dot": 0.1}, window=(0.4, 0.2)), "window")):
            with self.assertRaises(jibsim.InputError) as caught:
                jibsim.calibrate(sc, **kwargs)
            self.assertEqual(caught.exception.key, key, kwargs)


class SolverFailure(unittest.TestCase):
    def test_too_much_work_is_a_status(self):
        sc = jibsim.Scenario.paper()
        sc["solver.max_steps"] = 1  # CVODE steps allowed between two outputs
        r = jibsim.simulate(sc)
        self.assertEqual(r.status.reason, "solver_failure")
        self.assertEqual(r.status.cvode_flag, "CV_TOO_MUCH_WORK")
        self.assertIn("max_steps", r.status.message)
        self.assertFalse(r.status)
        # the samples up to the failure are kept
        self.assertLessEqual(r.time[-1], r.status.t)
        self.assertEqual(r.summary["status"]["reason"], "solver_failure")
        self.assertEqual(r.summary["status"]["cvode_flag"], "CV_TOO_MUCH_WORK")


class Threads(unittest.TestCase):
    """A second Python thread keeps running while the first is inside simulate: the GIL
    is released while C++ integrates. (Two threads against one after the other would say
    the same on an idle machine; on a shared 2-core one the library's own scaling is lost
    in the load, so the other thread's progress is measured instead.)"""
    WORK = 3000000  # loop iterations of the Python thread, about 0.2 s alone
    REPEAT = 3  # measurements of each kind; the fastest counts (the machine is shared)
    # with a switch interval of 0.1 ms, a thread that held the GIL through its integration
    # pieces (10-50 ms of wall time each) would leave the other a small fraction of its
    # speed; released, the GIL still changes hands between pieces and runs, so the loop
    # is slowed, by far less than SLOWDOWN
    SWITCH_INTERVAL = 1e-4  # [s]
    SLOWDOWN = 5.0

    def counting(self):
        start = time.perf_counter()
        n = 0
        for _ in range(self.WORK):
            n += 1
        return time.perf_counter() - start

    def test_other_thread_runs_during_simulate(self):
        sc = jibsim.Scenario.paper()
        done = threading.Event()
        inside = threading.Event()

        def simulating():
            while not done.is_set():
                inside.set()
                jibsim.simulate(sc)

        old = sys.getswitchinterval()
        sys.setswitchinterval(self.SWITCH_INTERVAL)
        try:
            alone, beside = [], []
            for _ in range(self.REPEAT):
                alone.append(self.counting())
                done.clear()
                inside.clear()
                worker = threading.Thread(target=simulating)
                worker.start()
                inside.wait()
                beside.append(self.counting())
                done.set()
                worker.join()
        finally:
            sys.setswitchinterval(old)
        self.assertLess(min(beside), self.SLOWDOWN * min(alone), (alone, beside))


class Memory(unittest.TestCase):
    CALLS = 10000
    WARM_UP = 500
    GROWTH = 20 * 1024  # [kB]

    @staticmethod
    def resident_kb():
        with open("/proc/self/status") as f:
            return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))

    def test_many_runs_do_not_grow(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 0.01

        def call():
            r = jibsim.simulate(sc)
            return r["nu"][-1] + r.measures["largest_sway"]

        for _ in range(self.WARM_UP):
            call()
        before = self.resident_kb()
        for _ in range(self.CALLS):
            call()
        self.assertLess(self.resident_kb() - before, self.GROWTH)


# a child that starts a long call and says which way it ended
INTERRUPTED_CHILD = """
import sys, jibsim
sc = jibsim.Scenario.paper()
print("started", flush=True)
try:
    if sys.argv[1] == "sweep":
        jibsim.sweep(sc, grid=["crane.m4=300:700:100000"], threads=1)
    else:
        jibsim.optimize(sc, vary=["cylinder1.start=0:2", "cylinder2.start=0:2"], method="isres",
                        starts=1, threads=1, max_evals=1000000)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(1)
"""


class InterruptChild(unittest.TestCase):
    DELAY = 1.0  # [s] after the child has started the call
    # SIGINT to exit: the signal is seen within 30 ms, then the cases or evaluations under
    # way finish (a paper run is about 0.1 s); the rest is slack for a loaded machine
    REACTION = 5.0  # [s]

    def interrupt(self, call):
        child = subprocess.Popen([sys.executable, "-c", INTERRUPTED_CHILD, call], stdout=subprocess.PIPE,
                                 text=True, env=os.environ)
        try:
            self.assertEqual(child.stdout.readline().strip(), "started")
            time.sleep(self.DELAY)
            self.assertIsNone(child.poll(), "the call ended before the signal")
            child.send_signal(signal.SIGINT)
            sent = time.monotonic()
            out, _ = child.communicate(timeout=60)
            reaction = time.monotonic() - sent
        finally:
            if child.poll() is None:
                child.kill()
                child.wait()
        self.assertEqual(out.strip(), "KeyboardInterrupt")
        self.assertEqual(child.returncode, 0)
        self.assertLess(reaction, self.REACTION)

    def test_sweep(self):
        self.interrupt("sweep")

    def test_optimize(self):
        self.interrupt("optimize")


class EveryBinding(unittest.TestCase):
    """What the other tests do not reach: keys, names, reprs, the version, a Simulator
    reset onto another scenario, a random sweep against the CLI's."""

    def test_keys_and_names(self):
        sc = jibsim.Scenario.paper()
        keys = sc.keys()
        self.assertIn("crane.m4", keys)
        self.assertIn("solver.t_end", keys)
        for key in keys:
            self.assertIn(key, sc)
            sc[key]  # every key reads back
        self.assertNotIn("crane.no_such_key", sc)
        self.assertEqual(sc.name, "paper2020")
        self.assertEqual(sc.to_dict()["name"], sc.name)
        self.assertEqual(jibsim.Scenario.from_toml(sc.to_toml(), "mine").source, "mine")

    def test_version_is_the_cli_version(self):
        out = subprocess.run([os.environ["JIBSIM_BINARY"], "--version"], check=True, capture_output=True,
                             text=True).stdout
        self.assertEqual(out.split(), ["jibsim", jibsim.__version__])

    def test_reprs(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 0.1
        r = jibsim.simulate(sc)
        sim = jibsim.Simulator(sc)
        for obj, text in ((sc, "jibsim.Scenario 'paper2020'"), (r.status, "jibsim.RunStatus completed"),
                          (sim, "jibsim.Simulator 'paper2020' at t = 0.0 s")):
            self.assertIn(text, repr(obj))
        self.assertEqual(len(r), len(r.time))
        self.assertIn("nu", r)
        self.assertNotIn("no_such_column", r)
        self.assertTrue(r.status.message)

    def test_reset_onto_another_scenario(self):
        short = jibsim.Scenario.paper()
        short["solver.t_end"] = 1.0
        heavy = short.copy()
        heavy["crane.m4"] = 700
        sim = jibsim.Simulator(short)
        sim.advance_to(0.5)
        sim.reset(heavy)
        self.assertEqual(sim.time, 0.0)
        sim.advance_to(1.0)
        np.testing.assert_array_equal(sim.result()["nu"], jibsim.simulate(heavy)["nu"])
        # and the two masses swing differently
        self.assertFalse(np.array_equal(sim.result()["nu"], jibsim.simulate(short)["nu"]))

    def test_random_sweep_equals_the_cli(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 1.0
        rows = jibsim.sweep(sc, random=["crane.m4=uniform(300,700)"], samples=3, seed=5)
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([os.environ["JIBSIM_BINARY"], "sweep", "--set", "solver.t_end=1", "--random",
                            "crane.m4=uniform(300,700)", "--samples", "3", "--seed", "5", "--threads", "1",
                            "-o", out], check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(out, "results.csv"), newline="") as f:
                cli = list(csv.DictReader(f))
        self.assertEqual(len(cli), 3)
        # a DataFrame of results.csv: every column of the CLI's file, cell for cell
        self.assertEqual(list(rows.columns), list(cli[0].keys()))
        for name in rows.columns:
            if name == "wall_time[s]":  # of each case's run: differs between runs
                continue
            for got, want in zip(rows[name].tolist(), [r[name] for r in cli]):
                if want == "":
                    self.assertTrue(got != got, (name, got))  # NaN for an empty cell
                elif isinstance(got, str):
                    self.assertEqual(got, want, name)
                else:
                    self.assertEqual(got, float(want), name)
        for r in cli:
            self.assertTrue(300 <= float(r["crane.m4[kg]"]) <= 700)


# two threads that make their first numpy arrays at once, started together
FIRST_ARRAYS_CHILD = """
import threading, jibsim
sc = jibsim.Scenario.paper()
sc["solver.t_end"] = 0.05
start = threading.Barrier(2)
def first_array():
    start.wait()
    jibsim.simulate(sc)["nu"]
threads = [threading.Thread(target=first_array) for _ in range(2)]
[t.start() for t in threads]
[t.join() for t in threads]
print("done", flush=True)
"""


class FirstArrays(unittest.TestCase):
    """The first numpy arrays of a process, made by two threads at once, come back: the
    numpy API is set up at import, not by the first array under the GIL's contention."""
    PROCESSES = 3  # fresh interpreters: the race is only at the first array
    TIMEOUT = 60  # [s] for a run of 0.05 s: a hang, not a slow machine

    def test_two_threads_do_not_deadlock(self):
        for _ in range(self.PROCESSES):
            out = subprocess.run([sys.executable, "-c", FIRST_ARRAYS_CHILD], capture_output=True, text=True,
                                 env=os.environ, timeout=self.TIMEOUT)
            self.assertEqual((out.returncode, out.stdout.strip()), (0, "done"), out.stderr)


def shipped(name):
    """The path of a shipped scenario."""
    return os.path.join(os.environ["JIBSIM_SOURCE_DIR"], "scenarios", name)


class ScenarioControl(unittest.TestCase):
    """Every entry point runs a scenario's [control] law as `jibsim run` does."""
    TIP = "paper2020_tip_control.toml"
    # the same library call on the same scenario: the measures agree to round-off
    SAME = 1e-12

    @classmethod
    def setUpClass(cls):
        cls.sc = jibsim.Scenario.load(shipped(cls.TIP))
        cls.cli_summary, cls.cli_rows = cli_run(shipped(cls.TIP))
        cls.result = jibsim.simulate(cls.sc)

    def test_simulate_equals_the_cli(self):
        got, want = self.result.summary["measures"], self.cli_summary["measures"]
        self.assertEqual(sorted(got), sorted(want))
        for name, value in want.items():
            if isinstance(value, float):
                self.assertAlmostEqual(got[name], value, delta=self.SAME * max(1.0, abs(value)), msg=name)
            else:
                self.assertEqual(got[name], value, name)
        self.assertIsNotNone(want["tip_error_max"])

    def test_final_tip_equals_the_cli(self):
        header, last = self.cli_rows[0], self.cli_rows[-1]
        self.assertEqual(len(self.result), len(self.cli_rows) - 1)
        for column in ("tip_x", "tip_y", "opening1", "opening2", "opening3"):
            cell = float(last[next(k for k, h in enumerate(header) if h.startswith(column + "["))])
            self.assertAlmostEqual(self.result[column][-1], cell, delta=CSV_REL * max(1.0, abs(cell)), msg=column)

    def test_the_law_changes_the_run(self):
        # the same scenario open loop ends elsewhere: the comparisons above can fail
        open_loop = self.sc.copy()
        open_loop["control.law"] = "none"
        r = jibsim.simulate(open_loop)
        self.assertGreater(abs(r["tip_x"][-1] - self.result["tip_x"][-1]), 0.1)

    def test_simulator_refuses_a_controlled_scenario(self):
        with self.assertRaises(jibsim.InputError) as caught:
            jibsim.Simulator(self.sc)
        self.assertEqual((caught.exception.key, caught.exception.value), ("control.law", "tip"))
        self.assertIn("jibsim.simulate", str(caught.exception))
        sim = jibsim.Simulator(jibsim.Scenario.paper())
        with self.assertRaises(jibsim.InputError):
            sim.reset(self.sc)

    def test_the_other_laws_aim_is_refused(self):
        sc = self.sc.copy()
        with self.assertRaises(jibsim.InputError) as caught:
            sc["control.target"] = [-0.2, -1.1, 0.9]
        self.assertEqual(caught.exception.key, "control.target")
        joint = jibsim.Scenario.paper()
        joint["control.law"] = "joint"
        with self.assertRaises(jibsim.InputError) as caught:
            joint["control.path"] = [[0.0, 4.9, -3.9]]
        self.assertEqual(caught.exception.key, "control.path")
        # the command line refuses the same, as bad input
        with tempfile.TemporaryDirectory() as out:
            r = subprocess.run([os.environ["JIBSIM_BINARY"], "run", shipped(self.TIP), "--set",
                                "control.target=[-0.2, -1.1, 0.9]", "-o", out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("control.target", r.stderr)

    def test_optimize_refuses_a_controlled_scenario(self):
        with self.assertRaises(jibsim.InputError) as caught:
            jibsim.optimize(self.sc, vary=["cylinder1.start=0:0.5"], starts=1, max_evals=2)
        self.assertEqual(caught.exception.key, "control.law")
        self.assertNotIn("--", str(caught.exception))


class SimulatorThreads(unittest.TestCase):
    """One Simulator used from several threads: the calls take turns, each whole."""
    T_END = 2.0  # [s]
    THREADS = 4

    def scenario(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = self.T_END
        return sc

    def test_threads_advancing_lose_no_sample(self):
        sc = self.scenario()
        sim = jibsim.Simulator(sc)
        start = threading.Barrier(self.THREADS)

        def advancing(offset):
            start.wait()
            for k in range(1, 41):
                try:
                    sim.advance_to(min(self.T_END, 0.05 * k + 0.001 * offset))
                except jibsim.InputError:  # another thread got further
                    pass

        threads = [threading.Thread(target=advancing, args=(i,)) for i in range(self.THREADS)]
        [t.start() for t in threads]
        [t.join() for t in threads]
        self.assertEqual(sim.status.reason, "completed")
        whole = jibsim.simulate(sc)
        np.testing.assert_array_equal(sim.result().time, whole.time)
        np.testing.assert_array_equal(sim.result()["nu"], whole["nu"])

    def test_reset_beside_advance(self):
        sc = self.scenario()
        sim = jibsim.Simulator(sc)
        done = threading.Event()
        seen = []

        def advancing():
            while not done.is_set():
                try:
                    sim.advance_to(self.T_END)
                except jibsim.InputError:
                    pass
                seen.append(sim.result())

        def resetting():
            for _ in range(20):
                sim.reset()
                time.sleep(0.005)
            done.set()

        threads = [threading.Thread(target=advancing), threading.Thread(target=resetting)]
        [t.start() for t in threads]
        [t.join() for t in threads]
        # every snapshot is the start of the whole run
        whole = jibsim.simulate(sc)
        for r in seen:
            np.testing.assert_array_equal(r.time, whole.time[:len(r)])
        sim.reset()
        sim.advance_to(self.T_END)
        np.testing.assert_array_equal(sim.result()["nu"], whole["nu"])


class CalibrateCopies(unittest.TestCase):
    def test_a_scenario_changed_meanwhile_does_not_reach_the_calibration(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 0.4
        want = jibsim.calibrate(sc.copy(), targets={"alpha_dot": 0.08})
        got = {}
        worker = threading.Thread(target=lambda: got.update(jibsim.calibrate(sc, targets={"alpha_dot": 0.08})))
        worker.start()
        # a heavier cargo, then the original again, while the calibration runs
        while worker.is_alive():
            sc["crane.m4"] = 900.0
            sc["crane.m4"] = 500.0
        worker.join()
        self.assertEqual(got, want)


class StringValues(unittest.TestCase):
    NAMES = ["a\nb", "quote \" and apostrophe '", "back\\slash", "tab\tand\rreturn", "'''", '"""',
             "bell \x07 del \x7f", "caf\u00e9 \u2603"]

    def test_any_string_round_trips(self):
        for name in self.NAMES:
            sc = jibsim.Scenario.paper()
            sc["name"] = name
            self.assertEqual(sc["name"], name)
            back = jibsim.Scenario.from_toml(sc.to_toml())
            self.assertEqual(back.name, name)
            self.assertEqual(back.to_dict(), sc.to_dict())

    def test_the_cli_reads_what_python_writes(self):
        sc = jibsim.Scenario.paper()
        sc["name"] = self.NAMES[0] + self.NAMES[1]
        sc["solver.t_end"] = 0.01
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "named.toml")
            with open(path, "w") as f:
                f.write(sc.to_toml())
            summary, _ = cli_run(path)
        self.assertEqual(summary["scenario"]["name"], sc.name)


class EmptyText(unittest.TestCase):
    def test_text_without_a_key_is_refused(self):
        for text, reason in (("", "is empty"), ("# a comment\n\n", "holds no key"), ("  \n\t\n", "holds no key"),
                             ("\ufeff# bom\n", "holds no key")):
            with self.assertRaises(jibsim.InputError, msg=repr(text)) as caught:
                jibsim.Scenario.from_toml(text, "mine")
            self.assertEqual(caught.exception.source, "mine")
            self.assertIn(reason, caught.exception.reason)
        # one key is a scenario
        self.assertEqual(jibsim.Scenario.from_toml("name = 'x'\n").name, "x")


class ClearErrors(unittest.TestCase):
    """Bad input in Python is an InputError naming the Python argument and its value."""

    def test_calibration_window_past_the_run(self):
        sc = jibsim.Scenario.paper()
        for window in ((0.2, 1e9), (0.2, sc["solver.t_end"] + 0.1)):
            with self.assertRaises(jibsim.InputError) as caught:
                jibsim.calibrate(sc, targets={"alpha_dot": 0.08}, window=window)
            self.assertEqual(caught.exception.key, "window")
            self.assertIn("solver.t_end", caught.exception.reason)

    def test_calibration_stopping_options(self):
        sc = jibsim.Scenario.paper()
        for kwargs, key in ((dict(rel_tol=0.0), "rel_tol"), (dict(rel_tol=-1.0), "rel_tol"),
                            (dict(rel_tol=math.nan), "rel_tol"), (dict(rel_tol=math.inf), "rel_tol"),
                            (dict(max_iterations=-5), "max_iterations"), (dict(max_iterations=0), "max_iterations")):
            with self.assertRaises(jibsim.InputError, msg=kwargs) as caught:
                jibsim.calibrate(sc, targets={"alpha_dot": 0.08}, **kwargs)
            self.assertEqual(caught.exception.key, key)

    def test_controller_answers(self):
        sc = jibsim.Scenario.paper()
        sc["solver.t_end"] = 0.1
        for answer, key in (("abc", "openings"), (b"ab", "openings"), (5.0, "openings"),
                            (["x", 0.0, 0.0], "opening1"), ([0.0, None, "0.5"], "opening3"),
                            ({1: "x"}, "opening1"), ({"1": 0.0}, "valve"), ({4: 0.0}, "valve"),
                            ({True: 0.0}, "valve"), ([0.0, 0.0, 0.0, 0.5], "openings")):
            with self.assertRaises(jibsim.InputError, msg=repr(answer)) as caught:
                jibsim.Simulator(sc).run(lambda t, s: answer, 0.05)
            self.assertEqual(caught.exception.key, key, repr(answer))
        # numbers of any kind are openings
        r = jibsim.Simulator(sc).run(lambda t, s: [np.float64(0.5), 1, None], 0.05)
        self.assertEqual(r["opening1"][-1], 0.5)

    def test_threads(self):
        sc = jibsim.Scenario.paper()
        for threads in (-1, 5000):
            with self.assertRaises(jibsim.InputError) as caught:
                jibsim.sweep(sc, grid=["crane.m4=300:700:2"], threads=threads)
            self.assertEqual((caught.exception.key, caught.exception.value), ("threads", str(threads)))
            with self.assertRaises(jibsim.InputError) as caught:
                jibsim.optimize(sc, vary=["cylinder1.start=0:0.5"], starts=1, max_evals=2, threads=threads)
            self.assertEqual(caught.exception.key, "threads")

    def test_optimize_target_not_finite(self):
        with self.assertRaises(jibsim.InputError) as caught:
            jibsim.optimize(jibsim.Scenario.paper(), vary=["cylinder1.start=0:0.5"], target=(math.nan, 0.0, 1.0),
                            starts=1, max_evals=2)
        self.assertEqual(caught.exception.key, "target")


class TerminatedSweep(unittest.TestCase):
    DELAY = 1.0  # [s] after the child has started the sweep

    def test_leaves_no_temporary_files(self):
        with tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, TMPDIR=tmp)
            child = subprocess.Popen([sys.executable, "-c", INTERRUPTED_CHILD, "sweep"], stdout=subprocess.PIPE,
                                     text=True, env=env)
            try:
                self.assertEqual(child.stdout.readline().strip(), "started")
                time.sleep(self.DELAY)
                child.send_signal(signal.SIGTERM)
                child.communicate(timeout=60)
            finally:
                if child.poll() is None:
                    child.kill()
                    child.wait()
            self.assertEqual(child.returncode, -signal.SIGTERM)
            self.assertEqual(os.listdir(tmp), [])


class ManySets(unittest.TestCase):
    def test_each_set_lays_one_override_over_the_scenario(self):
        # what the chain of --set gives, set by set: followers follow, given ones stay
        sets = [("crane.m1", 400.0), ("crane.J2", 100.0), ("crane.m2", 200.0), ("hydraulics.pn", 2.2e7),
                ("cylinder1.spool", [[0.0, 0.0], [0.1, 1.0]]), ("crane.m1", 380.0), ("solver.t_end", 0.01)]
        sc = jibsim.Scenario.paper()
        for key, value in sets:
            sc[key] = value
        summary, _ = cli_run(overrides=[f"{k}={v}" for k, v in sets])  # Python's repr is TOML here
        self.assertEqual(sc.to_dict(), summary["scenario"])
        self.assertAlmostEqual(sc["crane.J1"], 380.0 * 4.0**2 / 3.0, delta=1e-9)
        self.assertEqual(sc["crane.J2"], 100.0)
        self.assertEqual(len(sc.overrides), len(sets))

    def test_an_earlier_override_is_named_as_one(self):
        sc = jibsim.Scenario.paper()
        sc["hydraulics.tank_pressure"] = 1.0e6
        with self.assertRaises(jibsim.InputError) as caught:
            sc["hydraulics.pn"] = 0.9e6
        self.assertEqual(caught.exception.source, "override")


class Docs(unittest.TestCase):
    def test_docstrings(self):
        for obj in (jibsim.simulate, jibsim.Scenario, jibsim.Simulator, jibsim.Result,
                    jibsim.Simulator.run, jibsim.Simulator.set_valve, jibsim.InputError, jibsim.sweep,
                    jibsim.optimize, jibsim.OptimizeResult, jibsim.calibrate, jibsim.RunStatus):
            self.assertTrue(obj.__doc__ and len(obj.__doc__) > 40, obj)


if __name__ == "__main__":
    unittest.main()
