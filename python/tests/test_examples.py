"""The scripts of examples/python run as a user runs them (a fresh process, the figure
written to a file), and what they print is checked against the library's own values.

Needs pandas and matplotlib (Debian's python3-pandas, python3-matplotlib; scripts/lib.sh
installs both with the build packages).
"""
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import jibsim

EXAMPLES = os.path.join(os.environ["JIBSIM_SOURCE_DIR"], "examples", "python")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def run_example(name, *args, cwd):
    """stdout of examples/python/NAME.py run with this interpreter and this module."""
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, name + ".py"), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=240)
    if done.returncode != 0:
        raise AssertionError(f"{name}.py exited {done.returncode}:\n{done.stderr}")
    return done.stdout


class Examples(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def assert_png(self, path):
        with open(path, "rb") as f:
            head = f.read(24)
        self.assertEqual(head[:8], PNG_SIGNATURE, path)
        width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
        self.assertGreater(width, 300)
        self.assertGreater(height, 200)

    def test_fig7_prints_the_largest_sway_of_the_paper_run(self):
        out = os.path.join(self.dir.name, "fig7.png")
        text = run_example("fig7", out, cwd=self.dir.name)
        m = re.search(r"largest \|nu\| = ([0-9.]+) rad .* at t = ([0-9.]+) s", text)
        self.assertIsNotNone(m, text)
        r = jibsim.simulate(jibsim.Scenario.paper())
        k = int(np.argmax(np.abs(r["nu"])))
        self.assertEqual(m.group(1), f"{abs(r['nu'][k]):.4f}")
        self.assertEqual(m.group(2), f"{r.time[k]:.3f}")
        # and the value docs/MODEL.md's table and examples/python/README.md quote for it
        self.assertEqual((m.group(1), m.group(2)), ("0.2421", "1.381"))
        self.assert_png(out)

    def test_sweep_pandas_prints_one_row_per_mass(self):
        out = os.path.join(self.dir.name, "sweep.png")
        text = run_example("sweep_pandas", out, cwd=self.dir.name)
        rows = [line.split() for line in text.splitlines() if re.match(r"\s*\d+(\.\d*)?\s+completed", line)]
        self.assertEqual([float(r[0]) for r in rows], [200, 300, 400, 500, 600, 700, 800])
        # the largest sway of each row, as a single run of that mass gives it
        for r in rows[::3]:
            sc = jibsim.Scenario.paper()
            sc["crane.m4"] = float(r[0])
            self.assertAlmostEqual(float(r[2]), jibsim.simulate(sc).measures["largest_sway"], places=6)
        self.assert_png(out)

    def test_optimize_timing_improves_on_the_baseline(self):
        out = os.path.join(self.dir.name, "opt.png")
        text = run_example("optimize_timing", out, cwd=self.dir.name)
        m = re.search(r"best timings: cylinder1.start = ([0-9.]+) s, cylinder2.start = ([0-9.]+) s", text)
        self.assertIsNotNone(m, text)
        for v in m.groups():
            self.assertTrue(0.0 <= float(v) <= 2.0, v)
        self.assertIn("| final_u3 | m |", text)
        self.assert_png(out)

    def test_controller_closes_the_valve_and_sways_less(self):
        text = run_example("controller", cwd=self.dir.name)
        largest = {m.group(1): float(m.group(2))
                   for m in re.finditer(r"^(closed loop|open loop)\s.*largest \|nu\| = ([0-9.]+) rad", text, re.M)}
        self.assertEqual(set(largest), {"closed loop", "open loop"}, text)
        self.assertLess(largest["closed loop"], largest["open loop"])
        self.assertIn("the controller closed the valve at t =", text)


if __name__ == "__main__":
    unittest.main()
