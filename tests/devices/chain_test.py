#!/usr/bin/env python3
"""The three device processes together, over real UDP and real DDS:

    chain_test.py BIN_DIR DOMAIN PORT_BASE

smcpc-plant, smcpc-sensor-gateway and one smcpc-actuator-gateway driving
both boards run for four seconds from a shared --epoch (realtime, T = 0.05 s,
Cyclone DDS on its own domain). No controller runs, so the gateway has no command: its boards
stay closed and the bodies at rest. Checked from each process's --stats
after SIGTERM: every process exited 0; the plant took valve frames from the
gateway every step for both agents and dropped none; the sensor gateway took
the plant's pose frames (five per step: 100 Hz at T = 0.05 s) and published
a pose for nearly every step it ran for both agents (the first steps may
precede the plant's first frame); nothing anywhere was dropped as malformed.
"""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import robustness_test as rt  # noqa: E402  (the scenario and the log-line wait)


def main():
    bin_dir, domain, port_base = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    tmp = tempfile.mkdtemp(prefix="smcpc-chain-")
    cfg = os.path.join(tmp, "scenario.yaml")
    with open(cfg, "w") as f:
        f.write(rt.SCENARIO.format(domain=domain, plant_port=port_base, sensor_port=port_base + 1))
    procs = {}
    epoch = "%.6f" % (time.time() + 3.0)  # one step 0 for all three, after they are up
    order = [("plant", ["smcpc-plant"]), ("sensor", ["smcpc-sensor-gateway"]),
             ("actuator", ["smcpc-actuator-gateway", "--agent", "abs1", "--agent", "abs2"])]
    try:
        for name, cmd in order:
            exe = [os.path.join(bin_dir, cmd[0])] + cmd[1:] + [
                "--config", cfg, "--stats", os.path.join(tmp, name + ".json"), "--seconds", "60",
                "--epoch", epoch]
            procs[name] = subprocess.Popen(exe, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            rt.wait_for_line(procs[name], "listening on 127.0.0.1:", 30)
        time.sleep(max(0.0, float(epoch) - time.time()) + 4.0)
        for name in ["actuator", "sensor", "plant"]:
            procs[name].send_signal(signal.SIGTERM)
            try:
                out, _ = procs[name].communicate(timeout=20)
            except subprocess.TimeoutExpired:
                rt.fail(name + ": no exit within 20 s of SIGTERM")
            if procs[name].returncode != 0:
                rt.fail("%s exited %s:\n%s" % (name, procs[name].returncode,
                                               out.decode(errors="replace")[-3000:]))
    finally:
        for p in procs.values():
            if p.poll() is None:
                p.kill()

    stats = {}
    for name, _ in order:
        with open(os.path.join(tmp, name + ".json")) as f:
            stats[name] = json.load(f)
    print(json.dumps(stats, indent=1))
    plant, sensor, actuator = stats["plant"], stats["sensor"], stats["actuator"]
    for name, s in stats.items():
        if s["drops_total"] != 0:
            rt.fail("%s dropped %d datagrams: %r" % (name, s["drops_total"], s["drops"]))
    applied = plant["valve_frames"]["applied"]
    # Sent at kT + T/4, integrated at (k+1)T: a frame is late only when it took
    # longer than 0.75 T (37.5 ms) on loopback; two are tolerated under load.
    late = plant["valve_frames"]["late"] + plant["valve_frames"]["too_early"]
    if late > 2:
        rt.fail("the plant found %d valve frames late or early: %r" % (late, plant["valve_frames"]))
    if applied < 2 * (actuator["steps"] - 2):
        rt.fail("the plant applied %d valve frames; the gateway ran %d steps for 2 agents" %
                (applied, actuator["steps"]))
    if sensor["published"] < 2 * (sensor["steps"] - 3):
        rt.fail("the sensor gateway published %d poses in %d steps for 2 agents" %
                (sensor["published"], sensor["steps"]))
    if sensor["steps"] < 40:
        rt.fail("the sensor gateway ran only %d steps in 4 s at T = 0.05 s" % sensor["steps"])
    for agent in ["abs1", "abs2"]:
        a = actuator["agents"][agent]
        if a["state"] != "waiting" or a["waiting_steps"] != actuator["steps"]:
            rt.fail("%s: no command was sent, yet the gateway left 'waiting': %r" % (agent, a))
    print("PASS: %d valve frames applied, %d poses published" % (applied, sensor["published"]))


if __name__ == "__main__":
    main()
