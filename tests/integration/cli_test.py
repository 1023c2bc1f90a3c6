#!/usr/bin/python3
"""End-to-end checks of the `smcpc` CLI: exit codes, outputs, messages.

    cli_test.py SMCPC_BINARY SOURCE_DIR WORK_DIR
"""
import csv
import json
import os
import re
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


class Conventions(unittest.TestCase):
    """Help, version, logs on stderr, what simulate ignores, --out checked first."""

    def test_help_and_version(self):
        for args in (["help"], ["--help"]):
            r = run(*args)
            self.assertEqual(r.returncode, 0, r.stderr)
            for cmd in ("simulate", "launch", "explain", "schema"):
                self.assertIn(cmd, r.stdout)
        for cmd in ("simulate", "launch", "explain", "schema"):
            via_help, via_flag = run("help", cmd), run(cmd, "--help")
            self.assertEqual(via_help.returncode, 0, via_help.stderr)
            self.assertEqual(via_flag.returncode, 0, via_flag.stderr)
            self.assertEqual(via_help.stdout, via_flag.stdout)
            for flag in ("--log-level", "--quiet", "--version"):
                self.assertIn(flag, via_flag.stdout, cmd)
        help_simulate = run("simulate", "--help").stdout
        for flag in ("--out", "--set", "--allow-unstable"):
            self.assertIn(flag, help_simulate)
        help_launch = run("launch", "--help").stdout
        for flag in ("--out", "--set", "--vendor", "--host", "--allow-unstable"):
            self.assertIn(flag, help_launch)
        self.assertEqual(run("help", "frobnicate").returncode, 2)
        r = run("--version")
        self.assertEqual(r.returncode, 0)
        self.assertRegex(r.stdout.strip(), r"^smcpc \d+\.\d+\.\d+$")
        self.assertEqual(run("simulate", "--version").stdout, r.stdout)

    def test_usage_errors_name_the_command_and_exit_2(self):
        r = run("simulate", EXPERIMENT)
        self.assertEqual(r.returncode, 2)
        self.assertIn("smcpc simulate:", r.stderr)
        self.assertIn("--out", r.stderr)
        r = run("launch", EXPERIMENT, "--vendor", "opensplice")
        self.assertEqual(r.returncode, 2)
        self.assertIn("opensplice", r.stderr)
        r = run("explain", EXPERIMENT, "--log-level", "loud")
        self.assertEqual(r.returncode, 2)
        self.assertIn("loud", r.stderr)

    def test_logs_go_to_stderr_and_results_to_stdout(self):
        out = os.path.join(WORK, "streams")
        r = run("simulate", EXPERIMENT, "--out", out, "--set", "timing.duration=4")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("formation", r.stdout)        # the summary table: a result
        self.assertNotIn("[info]", r.stdout)
        self.assertIn("[simulate] [info]", r.stderr)  # one event a line, named
        quiet = run("simulate", EXPERIMENT, "--out", out, "--set", "timing.duration=4", "--quiet")
        self.assertEqual(quiet.returncode, 0, quiet.stderr)
        self.assertNotIn("[info]", quiet.stderr)
        self.assertEqual(quiet.stdout, r.stdout)
        debug = run("explain", EXPERIMENT, "--json", "--log-level", "off")
        self.assertEqual(debug.returncode, 0, debug.stderr)
        json.loads(debug.stdout)  # nothing but the JSON on stdout

    def test_simulate_says_what_it_ignores(self):
        out = os.path.join(WORK, "ignored")
        r = run("simulate", EXPERIMENT, "--out", out, "--set", "timing.duration=2",
                "--set", "timing.clock=realtime", "--set", "transport.vendor=cyclonedds")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("timing.clock is realtime; simulate runs lockstep", r.stderr)
        self.assertIn("transport.vendor is cyclonedds; simulate uses the in-process bus", r.stderr)
        r = run("simulate", EXPERIMENT, "--out", out, "--set", "timing.duration=2",
                "--set", "transport.vendor=inprocess")
        self.assertNotIn("simulate runs lockstep", r.stderr)
        self.assertNotIn("simulate uses the in-process bus", r.stderr)

    def test_an_unwritable_out_is_refused_before_the_run(self):
        blocker = os.path.join(WORK, "a-file")
        with open(blocker, "w") as f:
            f.write("not a directory\n")
        r = run("simulate", EXPERIMENT, "--out", os.path.join(blocker, "out"))
        self.assertEqual(r.returncode, 1)
        self.assertIn(os.path.join(blocker, "out"), r.stderr)
        self.assertIn("Not a directory", r.stderr)
        self.assertNotIn("realtime_factor", r.stderr)  # the run never started
        # A directory that exists but takes no new file, even from root:
        # sysfs.
        r = run("simulate", EXPERIMENT, "--out", "/sys/kernel")
        self.assertEqual(r.returncode, 1)
        self.assertIn("--out: cannot write into '/sys/kernel'", r.stderr)
        self.assertNotIn("realtime_factor", r.stderr)


class Synopses(unittest.TestCase):
    """The command synopses in README.md and docs/ name exactly the options
    each executable's --help declares (the common ones aside), so the two
    cannot drift apart again."""

    COMMON = {"--help", "--version", "--log-level", "--quiet"}

    def synopses(self):
        lines = []
        for doc in ("README.md", "docs/commands.md", "docs/devices.md"):
            in_code = False
            for line in open(os.path.join(SOURCE, doc), encoding="utf-8"):
                if line.startswith("```"):
                    in_code = not in_code
                elif in_code and re.match(r"^smcpc(-[a-z-]+)? ", line):
                    lines.append((doc, line.strip()))
        return lines

    def help_flags(self, argv):
        r = subprocess.run(argv + ["--help"], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, argv)
        return set(re.findall(r"(?<![\w-])--[a-z][a-z-]*", r.stdout)) - self.COMMON

    def test_every_synopsis_matches_its_help(self):
        bin_dir = os.path.dirname(SMCPC)
        lines = self.synopses()
        self.assertGreaterEqual(len(lines), 10)
        plant_flags = None
        for doc, line in lines:
            words = line.split()
            if words[0] == "smcpc":
                if words[1] in ("help",):
                    continue
                argv = [SMCPC, words[1]]
                if words[1] == "security":  # a command of subcommands
                    argv.append(words[2])
            else:
                argv = [os.path.join(bin_dir, words[0])]
            named = set(re.findall(r"(?<![\w-])--[a-z][a-z-]*", line))
            if "[same options]" in line:
                self.assertIsNotNone(plant_flags, "%s: '[same options]' before the plant's line" % doc)
                named |= plant_flags
            declared = self.help_flags(argv)
            self.assertEqual(named, declared, "%s: %s" % (doc, line))
            if words[0] == "smcpc-plant":
                plant_flags = named - {"--config"}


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

    def test_impairments_get_a_verdict_per_constant_extra_delay(self):
        net = "network={impairments: [{loss: 0.2, extra_delay: [0, 2]}]}"
        plain = json.loads(run("explain", EXPERIMENT, "--json").stdout)
        self.assertNotIn("impairments", plain)
        r = run("explain", EXPERIMENT, "--json", "--set", net)
        self.assertEqual(r.returncode, 0, r.stderr)
        imp = json.loads(r.stdout)["impairments"]
        self.assertIs(imp["modelled"], True)
        self.assertIs(imp["losses_covered"], False)
        self.assertIs(imp["switching_covered"], False)
        verdicts = imp["constant_extra_delay"]
        self.assertEqual([v["extra"] for v in verdicts], [0, 1, 2])
        # No extra delay is the loop without impairments, to rounding: the
        # lossy links' longer prediction packets add states, not dynamics.
        for axis in ("x", "y", "phi"):
            self.assertAlmostEqual(verdicts[0]["spectral_radius"][axis],
                                   plain["stability"]["spectral_radius"][axis], places=9)
        # More delay, a different loop.
        self.assertNotEqual(verdicts[2]["spectral_radius"], verdicts[0]["spectral_radius"])
        text = run("explain", EXPERIMENT, "--set", net).stdout
        self.assertIn("constant extra delay 2 step(s)", text)
        self.assertIn("are not covered", text)
        # Late commands with the predicted tail: not modelled, no verdict.
        r = run("explain", EXPERIMENT, "--json", "--set", net,
                "--set", "controller.command_tail=predicted")
        imp = json.loads(r.stdout)["impairments"]
        self.assertIs(imp["modelled"], False)
        self.assertEqual(imp["constant_extra_delay"], [])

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
