#!/usr/bin/env python3
"""End-to-end tests of `smcpc launch` (ctest label e2e): real processes, real
DDS between them, real UDP between the gateways and the plant, on loopback.

usage: launch_test.py BIN_DIR SOURCE_DIR WORK_DIR CASE DOMAIN PORT

Each case uses its own DDS domain and UDP ports (ctest -j2 runs two at once)
and, after the run, looks for processes of its own that outlived it and for
Fast DDS shared-memory files that appeared.

cases:
  lockstep-table-VENDOR   devices example in lockstep, table model
  lockstep-paper-VENDOR   config/paper-experiment.yaml (discrete model)
  two-hosts               hosts: places cloud-b on a second host; a launcher
                          per host (--host), both on this machine
  lockstep-30             30 agents on 3 clouds, sparse ring graph
                          (VENDOR: fastdds, cyclonedds or mixed); each equal to
                          `smcpc simulate` of the same scenario, byte for byte
  realtime                T = 0.05 s, 800 steps, 3 agents: no deadline miss
                          (but during a stall of the whole machine, seen by
                          stall_probe.py), the formation settles
  sigint                  SIGINT mid-run: children gone within 5 s, exit != 0
  kill-gateway            kill -9 of one actuator gateway: restarted, its ABS
                          without valve frames meanwhile, the run completes
  bad-config              refused before any process starts, with simulate's
                          file:line:column message
  two-runs-VENDOR         two launches on one DDS domain at once: each equal to
                          simulate, the second names the first
  kernel-loss-VENDOR      10 % of UDP dropped by nftables in a namespace
  clock-skew              realtime, cloud-b's host launched with --clock-skew
                          0.05: cloud-b estimates the 50 ms and warns
"""
import json
import math
import re
import os
import signal
import subprocess
import sys
import time

import formation
from logs import wait_for_line

BIN, SRC, WORK, CASE, DOMAIN, PORT = sys.argv[1:7]
DOMAIN = int(DOMAIN)
PORT = int(PORT)
LAUNCH = os.path.join(BIN, "smcpc")
TAG = f"transport.domain_id={DOMAIN}"


def fail(message):
    print(f"FAIL [{CASE}]: {message}", flush=True)
    sys.exit(1)


def shm_entries():
    try:
        return {e for e in os.listdir("/dev/shm")
                if e.startswith(("fastrtps_", "sem.fastrtps_", "fast_datasharing"))}
    except FileNotFoundError:
        return set()


def own_processes():
    """pids of processes whose command line carries this case's domain."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                args = f.read().split(b"\0")
        except OSError:
            continue
        if TAG.encode() in args and not any(b"launch_test.py" in a for a in args):
            found.append(int(pid))
    return found


def common_sets(duration, clock="lockstep"):
    return ["--set", f"timing.duration={duration}", "--set", f"timing.clock={clock}",
            "--set", TAG, "--set", f"devices.plant.port={PORT}",
            "--set", f"devices.sensor_gateway.port={PORT + 1}"]


def vendor_sets(vendor):
    if vendor == "mixed":
        # cloud-b and the recorder on Cyclone DDS, everything else on Fast DDS.
        return ["--set", "transport.vendor=fastdds",
                "--set", "launch.vendors={cloud-b: cyclonedds, recorder: cyclonedds}"]
    return ["--set", f"transport.vendor={vendor}"]


def run(args, timeout, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


def launch(config, sets, out, timeout=600):
    started = time.monotonic()
    p = run([LAUNCH, "launch", config, "--out", out] + sets, timeout)
    print(f"launch exit {p.returncode} after {time.monotonic() - started:.1f} s", flush=True)
    if p.returncode != 0:
        print(p.stdout[-4000:], p.stderr[-4000:], sep="\n")
    return p


def simulate(config, sets, out):
    p = run([LAUNCH, "simulate", config, "--out", out] + sets, 600)
    if p.returncode != 0:
        fail(f"simulate failed: {p.stderr[-2000:]}")


def same_files(a, b):
    with open(a, "rb") as f, open(b, "rb") as g:
        return f.read() == g.read()


def check_clean(shm_before):
    left = own_processes()
    if left:
        fail(f"processes outlived the launcher: {left}")
    new = shm_entries() - shm_before
    if new:
        fail(f"Fast DDS shared-memory files left: {sorted(new)}")


def equal_to_simulate(config, sets, name):
    out = os.path.join(WORK, name)
    p = launch(config, sets, out)
    if p.returncode != 0:
        fail("launch did not complete")
    sim = os.path.join(WORK, name + "-simulate")
    simulate(config, sets, sim)
    for f in ("trajectory.csv", "summary.json"):
        if not same_files(os.path.join(out, f), os.path.join(sim, f)):
            fail(f"{f} of the launched run differs from smcpc simulate's")
    with open(os.path.join(out, "trajectory.csv")) as f:
        rows = sum(1 for _ in f) - 1
    print(f"{name}: trajectory.csv ({rows} rows) and summary.json equal simulate's")
    logs = os.listdir(os.path.join(out, "logs"))
    for log in ("recorder.log", "plant.log", "sensor-gateway.log"):
        if log not in logs:
            fail(f"no log {log} under {out}/logs")
    if not any(l.startswith("cloud-node_") for l in logs):
        fail(f"no cloud-node log under {out}/logs")


def thirty_agents(path):
    """30 agents on 3 clouds, each with its two neighbours around a ring as
    neighbours (sparse: 2 of 29), references on a 6 x 5 grid."""
    lines = ["name: ring-30",
             "timing: {sample_time: 0.2, duration: 40, clock: lockstep}",
             "transport: {vendor: inprocess}",
             "clouds:"]
    names = [f"a{i:02d}" for i in range(30)]
    for c in range(3):
        members = ", ".join(names[c * 10:(c + 1) * 10])
        lines.append(f"  - {{name: node{c}, intra_delay: 1, agents: [{members}]}}")
    lines += ["links:", "  - {clouds: [node0, node1], delay: 2}",
              "  - {clouds: [node1, node2], delay: 2}", "  - {clouds: [node0, node2], delay: 3}",
              "agents:"]
    for i, n in enumerate(names):
        x, y = (i % 6) * 1.0, (i // 6) * 1.0
        nb = ", ".join([names[(i - 1) % 30], names[(i + 1) % 30]])
        lines += [f"  - name: {n}", "    mass: 19.5", "    inertia: 0.2",
                  "    sensor_delay: 1", "    actuator_delay: 1",
                  f"    initial: {{x: {x + 0.1}, y: {y - 0.1}, phi: 0.05}}",
                  f"    reference: {{x: {{constant: {x}}}, y: {{constant: {y}}}, phi: {{constant: 0}}}}",
                  f"    neighbors: [{nb}]"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def stats(out, name):
    with open(os.path.join(out, "stats", name + ".json")) as f:
        return json.load(f)


def valves_closed_meanwhile(out, steps):
    """In every step the plant advanced abs2 without a valve frame, the
    force and torque the table applied to it (trajectory.csv's fx, fy,
    torque: what moved the body, less the disturbance) were nil: its valves
    were closed. And before the first of those, its valves were working."""
    rows = {}
    with open(os.path.join(out, "trajectory.csv")) as f:
        header = f.readline().strip().split(",")
        for line in f:
            r = dict(zip(header, line.strip().split(",")))
            if r["agent"] == "abs2":
                rows[int(r["step"])] = r
    worst = max(max(abs(float(rows[k][c])) for c in ("fx", "fy", "torque")) for k in steps)
    print(f"abs2 without valve frames in steps {steps[0]}..{steps[-1]} ({len(steps)} steps): "
          f"largest |force| or |torque| applied {worst:.3g}")
    if worst > 1e-9:
        fail(f"abs2's valves were not closed while its gateway was down: {worst}")
    before = [k for k in range(max(0, steps[0] - 20), steps[0]) if k in rows]
    if not any(abs(float(rows[k]["fx"])) + abs(float(rows[k]["fy"])) > 1e-3 for k in before):
        fail("abs2's valves were not working before its gateway was killed either")


class StallProbes:
    """The machine-stall probes (stall_probe.py), one pinned to each CPU, at a
    realtime priority above every process of the run when this user may set
    one."""

    def __init__(self, path, seconds):
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "stall_probe.py")
        fifo = subprocess.run(["chrt", "-f", "90", "true"], capture_output=True).returncode == 0
        self.paths = [f"{path}.cpu{cpu}" for cpu in sorted(os.sched_getaffinity(0))]
        self.procs = [subprocess.Popen((["chrt", "-f", "90"] if fifo else []) +
                                       [sys.executable, script, str(seconds), p, str(cpu)])
                      for cpu, p in zip(sorted(os.sched_getaffinity(0)), self.paths)]

    def stop(self):
        for p in self.procs:
            p.terminate()
        for p in self.procs:
            p.wait(timeout=10)

    def stalls(self):
        """(start, end) unix times of the stalls any CPU's probe saw; none
        unless they all ran at FIFO priority (at normal priority the run
        itself could delay them). A process of the run may have been on the
        CPU that stalled, so a stall of either counts."""
        stalls = []
        for path in self.paths:
            with open(path) as f:
                lines = f.read().split("\n")
            if lines[0] != "policy fifo":
                print("stall probe: not at a realtime priority, so nothing is put down to the "
                      "machine")
                return []
            for line in lines[1:]:
                if line:
                    end, ms = map(float, line.split())
                    stalls.append((end - ms / 1e3 - 0.001, end))
        # The union: a moment both CPUs stalled counts once.
        merged = []
        for b, e in sorted(stalls):
            if merged and b <= merged[-1][1]:
                merged[-1] = (merged[-1][0], max(merged[-1][1], e))
            else:
                merged.append((b, e))
        return merged


def stalled(stalls, begin, end):
    """Seconds of [begin, end] during which the machine stalled."""
    return sum(max(0.0, min(e, end) - max(b, begin)) for b, e in stalls)


def check_late_samples(name, link, stalls):
    """No late sample on a link, except where the whole machine stalled: a
    sample later than its link's budget counts as the machine's when, less
    the stalls between its sender's tick and its arrival, it was in time."""
    log = link.get("late_log", [])
    if link["late"] != len(log):
        fail(f"{name}: {link['late']} late samples, {len(log)} in its log")
    for s in log:
        took = s["latency_ms"] / 1e3
        lost = stalled(stalls, s["sent_unix_s"], s["sent_unix_s"] + took)
        machine = took - lost <= link["budget_ms"] / 1e3
        print(f"  {name}: a sample took {s['latency_ms']:.1f} ms of a {link['budget_ms']} ms budget, "
              f"machine stalled {lost * 1e3:.1f} ms of it: {'the machine' if machine else 'smcpc'}")
        if not machine:
            fail(f"{name}: a late sample not explained by a stall of the machine: {s}")


def check_deadlines(out, stalls, period):
    """No deadline miss, except where the whole machine stalled: a miss
    (a step begun more than T/2 after it was due) counts as the machine's
    when, less the stalls the probes saw between due and begun, the step would
    have begun within T/2."""
    print(f"machine stalls over 2 ms seen by the probes: {len(stalls)}, longest "
          f"{max((e - b for b, e in stalls), default=0) * 1e3:.1f} ms")
    unexplained = []
    for f in sorted(os.listdir(os.path.join(out, "stats"))):
        s = stats(out, f[:-5])
        log = s.get("deadline_miss_log", [])
        if s.get("deadline_misses", -1) != len(log):
            fail(f"{f}: {s.get('deadline_misses')} deadline misses, {len(log)} in its log")
        print(f"{f[:-5]}: {len(log)} deadline misses, latest start "
              f"{s['max_start_late_ms']:.1f} ms after due")
        for m in log:
            begun = m["due_unix_s"] + m["late_ms"] / 1e3
            lost = stalled(stalls, m["due_unix_s"], begun)
            explained = m["late_ms"] - lost * 1e3 <= period / 2 * 1e3
            print(f"  step {m['step']}: began {m['late_ms']:.1f} ms late, machine stalled "
                  f"{lost * 1e3:.1f} ms of it: {'the machine' if explained else 'smcpc'}")
            if not explained:
                unexplained.append((f[:-5], m["step"]))
    if unexplained:
        fail(f"deadline misses not explained by a stall of the machine: {unexplained}")


# Loss, bursts and extra delay on every flow, one entry per flow kind.
IMPAIRED = ["--set", "network={seed: 11, impairments: ["
            "{flow: pose, loss: 0.1, extra_delay: [0, 2]}, "
            "{flow: prediction, loss: 0.2, burst: 2, extra_delay: [0, 1]}, "
            "{flow: command, loss: 0.1, extra_delay: [0, 1]}]}"]


def kill_mid_run(config, out, duration, kind, marker, after_progress, node_arg=False,
                 vendor="cyclonedds"):
    """A realtime launch with launch.restart.<kind>: on-failure, and the
    process whose command line has `marker` killed with SIGKILL after
    `after_progress` progress lines (seconds, about). Returns the launch's
    stdout and stderr, and the step of the last progress line before the kill.
    Fails unless the run then completes with exit 0."""
    sets = common_sets(duration, "realtime") + vendor_sets(vendor) + [
        "--set", f"launch.restart={{{kind}: {{policy: on-failure, retries: 2, backoff: 0.5}}}}"]
    p = subprocess.Popen([LAUNCH, "launch", config, "--out", out] + sets,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    victim, seen, step = None, 0, 0
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and victim is None:
        line = p.stdout.readline()
        if not line:
            break
        m = re.search(r"progress step=(\d+)/", line)
        if not m:
            continue
        seen += 1
        step = int(m.group(1))
        if seen < after_progress:
            continue
        for pid in own_processes():
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                args = f.read().split(b"\0")
            if any(a.endswith(marker) or (node_arg and a == marker) for a in args):
                victim = pid
    if victim is None:
        p.kill()
        fail(f"no {kind} process found mid-run")
    os.kill(victim, signal.SIGKILL)
    print(f"killed {kind} (pid {victim}) at progress step {step}")
    outs, err = p.communicate(timeout=180)
    print(outs[-1500:], err[-1500:], sep="\n")
    if p.returncode != 0:
        fail(f"the run did not complete after the restart (exit {p.returncode})")
    return outs, err, step


def trajectory_rows(out):
    """trajectory.csv as {(step, agent): {column: float}}."""
    rows = {}
    with open(os.path.join(out, "trajectory.csv")) as f:
        header = f.readline().strip().split(",")
        for line in f:
            r = dict(zip(header, line.strip().split(",")))
            rows[(int(r["step"]), r["agent"])] = {
                k: float(v) for k, v in r.items() if k not in ("agent", "step")}
    return rows


def formation_error(rows, k):
    """max over agent pairs of the distance between their position errors."""
    agents = sorted({a for (step, a) in rows if step == k})
    err = {a: (rows[(k, a)]["x"] - rows[(k, a)]["x_ref"], rows[(k, a)]["y"] - rows[(k, a)]["y_ref"])
           for a in agents}
    return max((math.hypot(err[a][0] - err[b][0], err[a][1] - err[b][1])
                for i, a in enumerate(agents) for b in agents[i + 1:]), default=0.0)


def check_formation_settles(out, band):
    problem = formation.unsettled(out, band)
    if problem:
        fail(problem)



def two_runs(config, vendor):
    """Two launches of one scenario on one DDS domain, the second started
    while the first runs (with UDP ports of its own): the second names the
    first's run and processes, and each run equals simulate byte for byte, as
    if it had been alone."""
    # 4000 steps (about 20 s alone): the first run still runs while the
    # second listens, 5 s rather than launch.look_for_runs' 1 s, since
    # discovery under the load of ctest -j2 can take seconds.
    sets = common_sets(800) + vendor_sets(vendor)
    other_ports = ["--set", f"devices.plant.port={PORT + 2}",
                   "--set", f"devices.sensor_gateway.port={PORT + 3}",
                   "--set", "launch.look_for_runs=5"]
    first_out = os.path.join(WORK, CASE + "-first")
    second_out = os.path.join(WORK, CASE + "-second")
    first = subprocess.Popen([LAUNCH, "launch", config, "--out", first_out] + sets,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        if not wait_for_line(os.path.join(first_out, "logs", "plant.log"),
                             "every peer matched and ready", 120):
            fail("the first run did not start within 120 s")
        second = launch(config, sets + other_ports, second_out)
        first_text, _ = first.communicate(timeout=600)
    finally:
        if first.poll() is None:
            first.kill()
            first.wait()
    print(first_text[-1500:])
    if first.returncode != 0 or second.returncode != 0:
        fail(f"exit codes {first.returncode} (first), {second.returncode} (second)")
    first_run = re.search(r"\(run ([A-Za-z0-9_-]+)\)", first_text)
    second_text = second.stdout + second.stderr
    if not first_run:
        fail("the first launcher did not name its run")
    named = re.search(r"another run is live on DDS domain \d+: run (\S+) \((\d+) process", second_text)
    print("second launcher:", named.group(0) if named else second_text[-1500:])
    if not named or named.group(1) != first_run.group(1):
        fail(f"the second launcher did not name the first run {first_run.group(1)}")
    sim = os.path.join(WORK, CASE + "-simulate")
    simulate(config, sets, sim)
    for out in (first_out, second_out):
        for f in ("trajectory.csv", "summary.json"):
            if not same_files(os.path.join(out, f), os.path.join(sim, f)):
                fail(f"{f} of {os.path.basename(out)} differs from smcpc simulate's")
    print(f"{CASE}: both runs equal simulate's")


def kernel_loss(config, vendor):
    """10 % kernel loss of every UDP datagram (DDS and device frames alike),
    in a private network namespace with its own loopback. lockstep (vendor
    fastdds, cyclonedds or mixed): the trajectory still equals simulate's.
    "realtime" (Cyclone DDS): the run completes and the formation settles. The namespace lives as long as the
    child below, so nothing is left behind even when it fails."""
    if os.environ.get("SMCPC_E2E_IN_NETNS") != "1":
        env = dict(os.environ, SMCPC_E2E_IN_NETNS="1")
        p = subprocess.run(["unshare", "-n", sys.executable] + sys.argv, env=env, timeout=900)
        if p.returncode != 0:
            fail(f"the case in its network namespace failed (exit {p.returncode})")
        return
    for cmd in (["ip", "link", "set", "lo", "up"],
                ["nft", "add", "table", "inet", "smcpc_loss"],
                ["nft", "add", "chain", "inet", "smcpc_loss", "in",
                 "{ type filter hook input priority 0; }"],
                ["nft", "add", "rule", "inet", "smcpc_loss", "in", "meta", "l4proto", "udp",
                 "numgen", "random", "mod", "10", "==", "0", "counter", "drop"]):
        p = run(cmd, 30)
        if p.returncode != 0:
            fail(f"{' '.join(cmd)}: {p.stderr.strip()}")
    if vendor == "realtime":
        # The device links do not resend in realtime, and DDS gives up on
        # what is too late: the controllers run on what arrives. The run must complete and
        # the formation settle.
        out = os.path.join(WORK, CASE)
        p = launch(config, common_sets(60, "realtime") + vendor_sets("cyclonedds"), out)
        if p.returncode != 0:
            fail("the realtime run under kernel loss did not complete")
        for node in ("cloud-node_cloud-a", "cloud-node_cloud-b"):
            for name, a in stats(out, node)["agents"].items():
                print(node, name, {k: a[k] for k in ("measurements_missing", "neighbor_dropouts")})
        check_formation_settles(out, 0.05)
    else:
        equal_to_simulate(config, common_sets(60) + vendor_sets(vendor), CASE)
    p = run(["nft", "list", "chain", "inet", "smcpc_loss", "in"], 30)
    dropped = re.search(r"counter packets (\d+)", p.stdout)
    print("kernel dropped:", dropped.group(0) if dropped else p.stdout)
    if not dropped or int(dropped.group(1)) < 100:
        fail(f"the rule dropped too little to mean anything: {p.stdout}")


def clock_skew(config):
    """Realtime on two "hosts" of this machine, the second (cloud-b) started
    with --clock-skew 0.05: its processes act as on a host whose clock is
    50 ms ahead. cloud-b estimates +50 ms within its bound and warns, naming
    its host; every process of the first host estimates less than 5 ms."""
    skew_ms = 50.0
    out = os.path.join(WORK, CASE)
    sets = common_sets(20, "realtime") + vendor_sets("cyclonedds") + [
        "--set", "hosts={cloud-b: second}"]
    second = subprocess.Popen([LAUNCH, "launch", config, "--out", out + "-second",
                               "--host", "second", "--clock-skew", str(skew_ms / 1e3)] + sets,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = launch(config, sets, out)
    try:
        s_out, s_err = second.communicate(timeout=300)
    except subprocess.TimeoutExpired:
        second.kill()
        s_out, s_err = second.communicate()
    print("second host:", s_err[-1500:])
    if first.returncode != 0 or second.returncode != 0:
        fail(f"exit codes {first.returncode} (localhost), {second.returncode} (second)")
    b = stats(out + "-second", "cloud-node_cloud-b")["clock"]
    print("cloud-b:", b)
    if b["offset_ms"] is None or b["estimates"] < 10:
        fail(f"cloud-b made no or too few estimates: {b}")
    if abs(b["offset_ms"] - skew_ms) > b["error_ms"] + 0.5 or b["error_ms"] > 10.0:
        fail(f"cloud-b's estimate {b['offset_ms']:.2f} ms (bound {b['error_ms']:.2f} ms) does "
             f"not hold its {skew_ms} ms skew")
    if b["skew_s"] != skew_ms / 1e3:
        fail(f"cloud-b was not given the skew: {b}")
    warning = "cloud-node/cloud-b: the clock of host 'second' is +"
    if warning not in s_out + s_err:
        fail("cloud-b did not warn that its host's clock is off")
    if "the clock of host" in first.stdout + first.stderr:
        fail("a process without skew warned about its clock")
    names = [f[:-len(".json")] for f in os.listdir(os.path.join(out, "stats"))]
    for name in names:
        c = stats(out, name)["clock"]
        print(name, c)
        if name == "plant":
            # Every other process: this host's stats but its own, cloud-b and
            # the recorder (which writes no stats).
            if not c.get("is_reference") or c["processes_heard"] != len(names) - 1 + 2:
                fail(f"the plant is the reference and hears every other process: {c}")
            continue
        if c["offset_ms"] is None or abs(c["offset_ms"]) > 5.0:
            fail(f"{name} (no skew) estimated {c['offset_ms']} ms")
    print(f"clock-skew: cloud-b {b['offset_ms']:+.2f} ms (bound {b['error_ms']:.2f} ms) for a "
          f"{skew_ms} ms skew; the unskewed processes under 5 ms")


def main():
    os.makedirs(WORK, exist_ok=True)
    shm_before = shm_entries()
    example = os.path.join(SRC, "config", "devices-example.yaml")
    paper = os.path.join(SRC, "config", "paper-experiment.yaml")
    if CASE.startswith("lockstep-table-"):
        vendor = CASE.rsplit("-", 1)[1]
        equal_to_simulate(example, common_sets(40) + vendor_sets(vendor), CASE)
    elif CASE.startswith("lockstep-paper-"):
        vendor = CASE.rsplit("-", 1)[1]
        equal_to_simulate(paper, common_sets(480) + vendor_sets(vendor), CASE)
    elif CASE.startswith("impaired-paper-"):
        # network.impairments on every flow: every process reaches the same
        # seeded decisions, so lockstep still equals simulate bit for bit.
        vendor = CASE.rsplit("-", 1)[1]
        equal_to_simulate(paper, common_sets(120) + vendor_sets(vendor) + IMPAIRED, CASE)
    elif CASE == "impaired-table":
        equal_to_simulate(example, common_sets(40) + vendor_sets("cyclonedds") + IMPAIRED, CASE)
    elif CASE.startswith("two-runs-"):
        two_runs(paper, CASE.rsplit("-", 1)[1])
    elif CASE.startswith("kernel-loss-"):
        kernel_loss(paper, CASE.rsplit("-", 1)[1])
    elif CASE == "two-hosts":
        # hosts: puts cloud-b on "second"; one launcher per host, both here.
        out = os.path.join(WORK, CASE)
        sets = common_sets(40) + vendor_sets("cyclonedds") + ["--set", "hosts={cloud-b: second}"]
        second = subprocess.Popen([LAUNCH, "launch", example, "--out", out + "-second",
                                   "--host", "second"] + sets,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = launch(example, sets, out)
        s_out, s_err = second.communicate(timeout=300)
        print("second host:", s_err[-600:])
        if first.returncode != 0 or second.returncode != 0:
            fail(f"exit codes {first.returncode} (localhost), {second.returncode} (second)")
        if "started 1 processes" not in s_out + s_err or "started 7 processes" not in (
                first.stdout + first.stderr):
            fail("the processes were not split 7 / 1 between the hosts")
        sim = os.path.join(WORK, CASE + "-simulate")
        simulate(example, sets, sim)
        if not same_files(os.path.join(out, "trajectory.csv"), os.path.join(sim, "trajectory.csv")):
            fail("the two-host run differs from smcpc simulate")
        print("two hosts: 7 + 1 processes, trajectory.csv equal to simulate's")
    elif CASE == "clock-skew":
        clock_skew(example)
    elif CASE == "lockstep-30":
        config = os.path.join(WORK, "ring-30.yaml")
        thirty_agents(config)
        equal_to_simulate(config, common_sets(40) + vendor_sets("cyclonedds"), CASE)
    elif CASE == "realtime":
        out = os.path.join(WORK, CASE)
        # 800 steps: at T = 0.05 s the table's formation needs about 22 s to
        # come within 5 cm (smcpc simulate of the same file, lockstep).
        sets = common_sets(40, "realtime") + vendor_sets("cyclonedds") + [
            "--set", "timing.sample_time=0.05"]
        probes = StallProbes(os.path.join(WORK, "stalls"), 300)
        try:
            p = launch(example, sets, out)
        finally:
            probes.stop()
        if p.returncode != 0:
            fail("the realtime run did not complete")
        stalls = probes.stalls()
        check_deadlines(out, stalls, 0.05)
        for node in ("cloud-node_cloud-a", "cloud-node_cloud-b"):
            links = stats(out, node)["links"]
            print(node, {k: (round(v["max_ms"], 2), v["budget_ms"]) for k, v in links.items()})
            expected = 6 if node.endswith("a") else 3  # its agents' poses and neighbour links
            if len(links) != expected:
                fail(f"{node} measured {len(links)} links, expected {expected}: {sorted(links)}")
            for name, l in links.items():
                if l["samples"] < 700 or not 0 < l["mean_ms"] < l["budget_ms"]:
                    fail(f"{node} link {name}: {l}")
                check_late_samples(f"{node} link {name}", l, stalls)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        print("formation:", summary["formation"])
        for axis in ("x", "y"):
            settle = summary["formation"][axis]["settle_coarse_s"]
            steady = summary["formation"][axis]["steady_state_error"]
            if settle is None or settle > 35.0 or steady > 0.02:
                fail(f"formation {axis} did not settle within 5 cm by 35 s (at {settle} s, "
                     f"steady-state error {steady} m)")
    elif CASE == "sigint":
        out = os.path.join(WORK, CASE)
        sets = common_sets(120, "realtime") + vendor_sets("fastdds")
        p = subprocess.Popen([LAUNCH, "launch", example, "--out", out] + sets,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60
        # Mid-run: once the recorder has reported progress.
        seen = False
        while time.monotonic() < deadline and not seen:
            line = p.stdout.readline()
            if not line:
                break
            seen = "progress step=" in line
        if not seen:
            p.kill()
            fail("no progress line within 60 s")
        children = own_processes()
        if len(children) < 8:
            fail(f"expected 8 children mid-run, found {len(children)}")
        p.send_signal(signal.SIGINT)
        sent = time.monotonic()
        _, err = p.communicate(timeout=30)
        gone = None
        while time.monotonic() - sent < 10:
            if not own_processes():
                gone = time.monotonic() - sent
                break
            time.sleep(0.05)
        print(f"launcher exit {p.returncode}; children gone after {gone} s")
        if gone is None or gone > 5.0:
            fail(f"children still there 5 s after SIGINT: {own_processes()}")
        if p.returncode == 0:
            fail("the launcher exited 0 after SIGINT")
        if "stopped by signal 2" not in err:
            fail(f"no reason on stderr: {err[-1000:]}")
    elif CASE == "kill-gateway":
        out = os.path.join(WORK, CASE)
        sets = common_sets(30, "realtime") + vendor_sets("cyclonedds") + [
            "--set", "launch.restart={actuator-gateway: {policy: on-failure, retries: 2, backoff: 0.2}}"]
        p = subprocess.Popen([LAUNCH, "launch", example, "--out", out] + sets,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        victim = None
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and victim is None:
            line = p.stdout.readline()
            if "progress step=" in line:
                for pid in own_processes():
                    with open(f"/proc/{pid}/cmdline", "rb") as f:
                        if b"abs2" in f.read().split(b"\0"):
                            victim = pid
        if victim is None:
            p.kill()
            fail("no gateway of abs2 found mid-run")
        os.kill(victim, signal.SIGKILL)
        print(f"killed actuator-gateway/abs2 (pid {victim})")
        outs, err = p.communicate(timeout=120)
        print(outs[-1500:], err[-1500:], sep="\n")
        if p.returncode != 0:
            fail(f"the run did not complete after the restart (exit {p.returncode})")
        if "actuator-gateway/abs2 was restarted 1 time(s)" not in outs + err:
            fail("the launcher did not say that it restarted the gateway")
        missing = stats(out, "plant")["missing_steps"]
        print("plant: periods without a valve frame:", missing)
        if missing["abs2"] < 1 or missing["abs1"] != 0 or missing["abs3"] != 0:
            fail(f"expected missing valve frames for abs2 only: {missing}")
        valves_closed_meanwhile(out, stats(out, "plant")["missing_step_log"]["abs2"])
    elif CASE.startswith("kill-recorder-"):
        # The truth topic is transient-local with the whole run in its
        # history: a recorder restarted mid-run is sent every step it missed.
        out = os.path.join(WORK, CASE)
        outs, err, _ = kill_mid_run(example, out, 30, "recorder", b"smcpc-recorder", 5,
                                    vendor=CASE.rsplit("-", 1)[1])
        if "recorder was restarted 1 time(s)" not in outs + err:
            fail("the launcher did not say that it restarted the recorder")
        rows = trajectory_rows(out)
        if len(rows) != 150 * 3:  # 30 s at T = 0.2 s, three agents
            fail(f"trajectory.csv has {len(rows)} rows, expected {150 * 3}")
        print(f"kill-recorder: restarted once, trajectory.csv has all {len(rows)} rows")
    elif CASE == "kill-sensor":
        # The controllers run on their observers while no pose comes, and
        # take the poses again after the gateway's restart.
        out = os.path.join(WORK, CASE)
        outs, err, _ = kill_mid_run(example, out, 40, "sensor-gateway",
                                    b"smcpc-sensor-gateway", 10)
        if "sensor-gateway was restarted 1 time(s)" not in outs + err:
            fail("the launcher did not say that it restarted the sensor gateway")
        for node in ("cloud-node_cloud-a", "cloud-node_cloud-b"):
            for name, a in stats(out, node)["agents"].items():
                print(node, name, {k: a[k] for k in ("measurements_missing", "poses_lost")})
                if a["measurements_missing"] < 3:
                    fail(f"{name}: no step ran on the observer while the gateway was down")
        check_formation_settles(out, 0.05)
    elif CASE == "kill-cloud":
        # The restarted node's controllers warm up on two consecutive poses
        # and take over without a kick.
        out = os.path.join(WORK, CASE)
        outs, err, killed_at = kill_mid_run(example, out, 40, "cloud-node",
                                            b"cloud-a", 13, node_arg=True)
        if "cloud-a was restarted 1 time(s)" not in outs + err:
            fail("the launcher did not say that it restarted cloud-a")
        rows = trajectory_rows(out)
        fail_safe = 3  # devices.fail_safe_steps
        steps = max(k for k, _ in rows) + 1
        closed = {}
        for agent in ("abs1", "abs2"):
            zero = [k for k in range(killed_at, steps)
                    if all(abs(rows[(k, agent)][c]) < 1e-12 for c in ("fx", "fy", "torque"))]
            if not zero or zero[0] > killed_at + fail_safe + 10:
                fail(f"{agent}: valves not closed within fail_safe_steps of the kill "
                     f"(progress step {killed_at}; closed from {zero[:1]})")
            closed[agent] = zero
        resumed = min(next(k for k in range(closed[a][0], steps) if k not in closed[a])
                      for a in closed)
        at_kill = formation_error(rows, killed_at)
        after = max(formation_error(rows, k) for k in range(resumed, steps))
        print(f"kill-cloud: killed near step {killed_at} (formation error {at_kill:.4f} m), "
              f"valves closed from {closed['abs1'][0]}, resumed at {resumed}; "
              f"largest formation error after: {after:.4f} m")
        if after > at_kill + 0.01:
            fail(f"a kick: the formation error after the restart reached {after:.4f} m, "
                 f"more than 1 cm above its {at_kill:.4f} m at the kill")
    elif CASE == "bad-config":
        bad = os.path.join(WORK, "bad.yaml")
        with open(example) as f:
            text = f.read()
        with open(bad, "w") as f:
            f.write(text.replace("sample_time: 0.2", "sample_time: -0.2"))
        out = os.path.join(WORK, CASE)
        l = run([LAUNCH, "launch", bad, "--out", out], 60)
        s = run([LAUNCH, "simulate", bad, "--out", out], 60)
        print(l.stderr)
        if l.returncode != 2:
            fail(f"launch exit {l.returncode}, expected 2")
        if f"{bad}:" not in l.stderr or "sample_time" not in l.stderr:
            fail("no file:line:column message")
        if l.stderr.replace("smcpc launch", "smcpc") != s.stderr.replace("smcpc simulate", "smcpc"):
            fail(f"launch and simulate report differently:\n{l.stderr}\n{s.stderr}")
        if os.path.exists(os.path.join(out, "logs")):
            fail("launch started something (logs/ exists) for a bad configuration")
    else:
        fail("unknown case")
    check_clean(shm_before)
    print(f"PASS [{CASE}]")


main()
