"""Tests of the Python module jibsim with the real interpreter (run by CTest as
python.jibsim; needs PYTHONPATH at the built module and JIBSIM_BINARY at the CLI).

The paper's case through Python is checked against the command-line tool's own files
(an independent path through the library: file writers, not the bindings), item access
against the scenario parser's checks, stepping against simulate(), a Python controller
against the trajectory it commands, and Ctrl-C against a run that would take minutes.
"""
import csv
import json
import math
import os
import signal
import subprocess
import tempfile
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
        # the same library run, written by the CLI through JSON (round-trip digits)
        self.assertEqual(abs(nu[k]), row["computed"])
        self.assertEqual(self.result.time[k], row["at_time"])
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
        self.assertEqual(measures["largest_sway"], np.max(np.abs(self.result["nu"])))

    def test_to_pandas(self):
        try:
            import pandas  # noqa: F401
        except ImportError:
            with self.assertRaises(ImportError):
                self.result.to_pandas()
            return
        df = self.result.to_pandas()
        self.assertEqual(list(df.columns), self.result.columns)
        np.testing.assert_array_equal(df["nu"].to_numpy(), self.result["nu"])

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
        for m4, nu_max in zip(rows["crane.m4[SI]"], rows["largest_sway[rad]"]):
            case = sc.copy()
            case["crane.m4"] = float(m4)
            nu = np.max(np.abs(jibsim.simulate(case)["nu"]))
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
        sim.set_valve(2, 0.0)
        sim.advance_to(2.0)
        self.assertEqual(sim.opening(2), 0.0)
        # the telescope's valve closed at 1 s: its rod stands still after
        self.assertEqual(sim.sample["u3_dot"], 0.0)
        with self.assertRaises(jibsim.InputError):
            sim.set_valve(3, 0.5)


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
                return {0: 0.0}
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


class Docs(unittest.TestCase):
    def test_docstrings(self):
        for obj in (jibsim.simulate, jibsim.Scenario, jibsim.Simulator, jibsim.Result,
                    jibsim.Simulator.run, jibsim.Simulator.set_valve, jibsim.InputError):
            self.assertTrue(obj.__doc__ and len(obj.__doc__) > 40, obj)


if __name__ == "__main__":
    unittest.main()
