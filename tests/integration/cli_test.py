#!/usr/bin/python3
"""End-to-end checks of the `smcpc` CLI: exit codes, outputs, messages.

    cli_test.py SMCPC_BINARY SOURCE_DIR WORK_DIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import unittest

SMCPC, SOURCE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
EXPERIMENT = os.path.join(SOURCE, "config", "paper-experiment.yaml")


def run(*args, timeout=300):
    return subprocess.run([SMCPC, *args], capture_output=True, text=True, timeout=timeout)


class Simulate(unittest.TestCase):
    def test_paper_experiment_writes_trajectory_and_summary(self):
        out = os.path.join(WORK, "experiment")
        r = run("simulate", EXPERIMENT, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "trajectory.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 2400 * 3)
        for col in "t,step,agent,x,y,phi,vx,vy,omega,x_ref,y_ref,phi_ref,fx,fy,torque".split(","):
            self.assertIn(col, rows[0])
        self.assertEqual([rows[i]["agent"] for i in range(3)], ["abs1", "abs2", "abs3"])
        self.assertEqual(float(rows[3]["t"]), 0.2)
        # Start-up: at rest at the initial pose, no input before a = 1.
        self.assertEqual(float(rows[0]["x"]), 0.7)
        self.assertEqual(float(rows[0]["fx"]), 0.0)
        self.assertNotEqual(float(rows[3]["fx"]), 0.0)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["steps"], 2400)
        for agent in ("abs1", "abs2", "abs3"):
            for axis in ("x", "y", "phi"):
                m = summary["agents"][agent][axis]
                self.assertLess(m["steady_state_error"], 0.01)
                self.assertIsNotNone(m["settle_coarse_s"])
        self.assertIn("formation", r.stdout)  # the table

    def test_set_overrides_reach_the_run(self):
        out = os.path.join(WORK, "short")
        r = run("simulate", EXPERIMENT, "--out", out, "--set", "timing.duration=10")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "trajectory.csv")) as f:
            self.assertEqual(sum(1 for _ in f), 1 + 50 * 3)

    def test_unstable_configuration_is_refused_unless_allowed(self):
        out = os.path.join(WORK, "unstable")
        args = ["--set", "controller.horizon.Nu=4", "--set", "controller.horizon.Ny=10"]
        r = run("simulate", EXPERIMENT, "--out", out, *args)
        self.assertEqual(r.returncode, 1)
        self.assertIn("unstable", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "trajectory.csv")))
        r = run("simulate", EXPERIMENT, "--out", out, "--allow-unstable", "--set", "timing.duration=20", *args)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_broken_file_fails_with_line_number(self):
        path = os.path.join(WORK, "broken.yaml")
        with open(EXPERIMENT) as f:
            text = f.read().replace("    inertia: 0.195", "    inertia: -0.195")
        with open(path, "w") as f:
            f.write(text)
        line = text.splitlines().index("    inertia: -0.195") + 1
        r = run("simulate", path, "--out", os.path.join(WORK, "never"))
        self.assertIn(r.returncode, (1, 2))
        self.assertIn("line %d" % line, r.stderr)
        self.assertIn("inertia", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(WORK, "never")))

    def test_usage_errors(self):
        self.assertEqual(run("simulate", EXPERIMENT).returncode, 2)  # no --out
        self.assertEqual(run("simulate", EXPERIMENT, "--out", WORK, "--bogus").returncode, 2)
        self.assertEqual(run("frobnicate").returncode, 2)
        self.assertEqual(run("simulate", os.path.join(WORK, "missing.yaml"), "--out", WORK).returncode, 2)


class Explain(unittest.TestCase):
    def test_json_has_the_stability_verdict(self):
        r = run("explain", EXPERIMENT, "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = json.loads(r.stdout)
        self.assertIs(doc["stability"]["stable"], True)
        for axis in ("x", "y", "phi"):
            self.assertLess(doc["stability"]["spectral_radius"][axis], 1.0)
        abs1 = doc["agents"][0]
        self.assertEqual(abs1["delays"]["tau"], 2)
        self.assertEqual(sorted(c["from"] for c in abs1["delays"]["c"]), ["d", "n"])
        self.assertTrue(all(c["delay"] == 3 for c in abs1["delays"]["c"]))

    def test_long_horizons_with_paper_weights_are_unstable(self):
        r = run("explain", EXPERIMENT, "--json", "--set", "controller.horizon.Nu=4",
                "--set", "controller.horizon.Ny=10")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = json.loads(r.stdout)
        self.assertIs(doc["stability"]["stable"], False)
        self.assertGreaterEqual(doc["stability"]["spectral_radius"]["phi"], 1.0)

    def test_matrices_are_printed_on_request(self):
        r = run("explain", EXPERIMENT, "--json", "--matrices")
        doc = json.loads(r.stdout)
        h_y = doc["agents"][0]["matrices"]["H_Y"]
        self.assertEqual(len(h_y), 3 * (3 + 3))  # Ny + cbar blocks
        self.assertEqual(len(h_y[0]), 3 * 3)     # Nu + 1 blocks
        text = run("explain", EXPERIMENT).stdout
        self.assertIn("verdict: stable", text)


if __name__ == "__main__":
    shutil.rmtree(WORK, ignore_errors=True)  # every run starts from nothing
    os.makedirs(WORK)
    unittest.main(argv=[sys.argv[0], "-v"])
