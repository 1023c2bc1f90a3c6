#!/usr/bin/env python3
"""Robustness of a running device process against hostile datagrams.

    robustness_test.py BIN_DIR TARGET DOMAIN PORT_BASE [COUNT]

TARGET is plant, sensor-gateway or actuator-gateway. The process is started
with a scenario written here (two agents, realtime, Cyclone DDS on its own
domain, device ports PORT_BASE and PORT_BASE + 1 on 127.0.0.1), and COUNT
(default 100,000) datagrams are sent to its UDP port, each invalid by
construction (random bytes, valid frames with bytes flipped and the checksum
left stale, and re-signed frames with one defect each: unknown agent,
non-finite value, out-of-range value, non-zero reserved field, wrong version,
wrong type for the port, truncated). None of them is in the committed fuzz
corpus: they are drawn here from a fresh seed each run (printed).

Checked: the process neither crashes nor stops; at SIGTERM it exits 0 and
its --stats file counts every datagram it received as dropped, with the
exact count for each re-signed defect; the socket received all of them (or
the test fails saying how many the kernel lost); and the control path is
unaffected: the plant's pose frames, read by this script on the sensor
gateway's port, keep every body where it started; the sensor gateway
published no pose; the actuator gateway's valve frames, read on the plant's
port, stay closed (no command ever arrived).
"""

import json
import math
import os
import random
import re
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fuzz"))
import make_corpus as frames  # noqa: E402  (the protocol's reference encoder)

SCENARIO = """
name: robustness
timing: {{sample_time: 0.05, duration: 600, clock: realtime}}
transport: {{vendor: cyclonedds, domain_id: {domain}}}
clouds:
  - {{name: c, intra_delay: 1, agents: [abs1, abs2]}}
plant:
  model: table
devices:
  plant: {{host: 127.0.0.1, port: {plant_port}}}
  sensor_gateway: {{host: 127.0.0.1, port: {sensor_port}}}
  fail_safe_steps: 3
agents:
  - name: abs1
    mass: 19.5
    inertia: 0.198
    sensor_delay: 1
    actuator_delay: 1
    initial: {{x: 0.7, y: 2.0, phi: 0.1}}
    reference: {{x: {{constant: 0.7}}, y: {{constant: 2.0}}, phi: {{constant: 0.1}}}}
    neighbors: [abs2]
  - name: abs2
    mass: 19.4
    inertia: 0.195
    sensor_delay: 1
    actuator_delay: 1
    initial: {{x: 1.85, y: 1.1, phi: -0.2}}
    reference: {{x: {{constant: 1.85}}, y: {{constant: 1.1}}, phi: {{constant: -0.2}}}}
    neighbors: [abs1]
"""
INITIAL = {0: (0.7, 2.0, 0.1), 1: (1.85, 1.1, -0.2)}
AGENTS = 2


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def flip_unsigned(rng, frame):
    """Bytes changed, CRC left as it was: rejected whatever was hit."""
    out = bytearray(frame)
    for _ in range(rng.randint(1, 8)):
        out[rng.randrange(len(out))] ^= rng.randint(1, 255)
    out = bytes(out)
    body, crc = out[:-4], struct.unpack("<I", out[-4:])[0]
    if zlib.crc32(body) & 0xFFFFFFFF == crc and out[:4] == frames.MAGIC:
        return None  # a 2^-32 accident that still checks: not sent
    return out


def make_datagram(rng, kind, served_type):
    """(bytes, expected reason or None when only 'dropped' is certain)."""
    other = frames.POSE if served_type == frames.VALVE else frames.VALVE
    seq = rng.randrange(2**32)
    step = rng.randrange(-10**6, 10**6)
    agent = rng.randrange(AGENTS)

    def served(**kw):
        if served_type == frames.VALVE:
            return frames.valve(agent=kw.get("agent", agent), sequence=seq, step=step, period=0.05,
                                on_time=kw.get("on_time", [0.01, 0.0, 0.02, 0.0, 0.0, 0.03]),
                                count=6)
        if served_type == frames.POSE:
            return frames.pose(agent=kw.get("agent", agent), sequence=seq, step=step, t=step * 0.05,
                               x=kw.get("x", 1.0), y=0.5, phi=0.25)
        return frames.ack(agent=kw.get("agent", agent), sequence=seq, step=step,
                          acked_type=frames.VALVE, acked_sequence=rng.randrange(2**32))

    if kind == "random":
        n = rng.randrange(0, 200)
        data = bytes(rng.getrandbits(8) for _ in range(n))
        if data[:4] == frames.MAGIC:
            data = b"XXXX" + data[4:]
        return data, None
    if kind == "flip":
        d = flip_unsigned(rng, served())
        return (d, None) if d else (None, None)
    if kind == "unknown_agent":
        return served(agent=rng.randrange(AGENTS, 65536)), "unknown_agent"
    if kind == "non_finite":
        if served_type == frames.VALVE:
            bad = rng.choice([math.nan, math.inf, -math.inf])
            return frames.valve(agent=agent, sequence=seq, step=step, period=bad), "non_finite"
        if served_type == frames.POSE:
            return served(x=rng.choice([math.nan, math.inf])), "non_finite"
        return None, None  # an ack carries no floating-point field
    if kind == "out_of_range":
        if served_type == frames.VALVE:
            return served(on_time=[0.06, 0, 0, 0, 0, 0]), "out_of_range"  # longer than the period
        return None, None
    if kind == "bad_reserved":
        return frames.poke(served(), 10, struct.pack("<H", rng.randint(1, 65535))), "bad_reserved"
    if kind == "bad_version":
        return frames.poke(served(), 4, bytes([rng.choice([0, 2, 3, 255])])), "bad_version"
    if kind == "unexpected_type":
        if served_type == frames.ACK:
            return frames.pose(agent=agent, sequence=seq, step=step), "unexpected_type"
        if other == frames.POSE:
            return frames.pose(agent=agent, sequence=seq, step=step), "unexpected_type"
        return frames.valve(agent=agent, sequence=seq, step=step, period=0.05,
                            on_time=[0.01] * 6, count=6), "unexpected_type"
    if kind == "truncated":
        d = served()
        return d[: rng.randrange(1, len(d))], None
    raise AssertionError(kind)


KINDS = ["random", "flip", "unknown_agent", "non_finite", "out_of_range", "bad_reserved",
         "bad_version", "unexpected_type", "truncated"]


def wait_for_line(proc, needle, timeout):
    """The first output line containing `needle` (stdout and stderr are merged)."""
    deadline = time.time() + timeout
    seen = []
    os.set_blocking(proc.stdout.fileno(), False)
    buf = b""
    while time.time() < deadline:
        if proc.poll() is not None:
            rest = proc.stdout.read() or b""
            fail("the process exited early (%s):\n%s" % (proc.returncode,
                                                           (buf + rest).decode(errors="replace")))
        chunk = proc.stdout.read()
        if chunk:
            buf += chunk
            while b"\n" in buf:
                line, buf = buf.split(b"\n", 1)
                text = line.decode(errors="replace")
                seen.append(text)
                if needle in text:
                    return text, seen
        time.sleep(0.02)
    fail("no line with %r within %d s; output:\n%s" % (needle, timeout, "\n".join(seen)))


def main():
    bin_dir, target, domain, port_base = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    count = int(sys.argv[5]) if len(sys.argv) > 5 else 100_000
    seed = int.from_bytes(os.urandom(4), "little")
    print("seed", seed)
    rng = random.Random(seed)
    plant_port, sensor_port = port_base, port_base + 1
    tmp = tempfile.mkdtemp(prefix="smcpc-robust-")
    cfg = os.path.join(tmp, "scenario.yaml")
    with open(cfg, "w") as f:
        f.write(SCENARIO.format(domain=domain, plant_port=plant_port, sensor_port=sensor_port))
    stats_path = os.path.join(tmp, "stats.json")

    # The peer's port, held by this script: what the process sends there is
    # read back to check the control path.
    peer = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    peer.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
    if target == "plant":
        exe, served, peer_port = "smcpc-plant", frames.VALVE, sensor_port
        cmd = [os.path.join(bin_dir, exe)]
    elif target == "sensor-gateway":
        exe, served, peer_port = "smcpc-sensor-gateway", frames.POSE, None
        cmd = [os.path.join(bin_dir, exe)]
    elif target == "actuator-gateway":
        exe, served, peer_port = "smcpc-actuator-gateway", frames.ACK, plant_port
        cmd = [os.path.join(bin_dir, exe), "--agent", "abs1", "--agent", "abs2"]
    else:
        fail("unknown target " + target)
    if peer_port is not None:
        peer.bind(("127.0.0.1", peer_port))
    peer.settimeout(0.0)
    cmd += ["--config", cfg, "--stats", stats_path, "--seconds", "120"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        line, _ = wait_for_line(proc, "listening on 127.0.0.1:", 30)
        port = int(re.search(r"listening on 127\.0\.0\.1:(\d+)", line).group(1))
        print("target", exe, "port", port)

        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        expected = {}
        sent = 0
        peer_frames = []
        t0 = time.time()
        while sent < count:
            if time.time() - t0 > 90:
                fail("sending took longer than 90 s (%d sent)" % sent)
            kind = rng.choice(KINDS)
            data, reason = make_datagram(rng, kind, served)
            if data is None:
                continue
            out.sendto(data, ("127.0.0.1", port))
            sent += 1
            if reason:
                expected[reason] = expected.get(reason, 0) + 1
            if sent % 200 == 0:  # paced so that the kernel's buffer never overflows
                time.sleep(0.003)
                if proc.poll() is not None:
                    fail("the process died after %d datagrams (exit %s)" % (sent, proc.returncode))
                while peer_port is not None:
                    try:
                        peer_frames.append(peer.recv(2048))
                    except BlockingIOError:
                        break
        time.sleep(0.5)  # the last ones are taken
        if proc.poll() is not None:
            fail("the process died (exit %s)" % proc.returncode)
        proc.send_signal(signal.SIGTERM)
        try:
            rest, _ = proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            fail("no exit within 20 s of SIGTERM")
        if proc.returncode != 0:
            fail("exit code %s after SIGTERM:\n%s" % (proc.returncode, rest.decode(errors="replace")[-3000:]))
    finally:
        if proc.poll() is None:
            proc.kill()
    while peer_port is not None:
        try:
            peer_frames.append(peer.recv(2048))
        except BlockingIOError:
            break

    with open(stats_path) as f:
        stats = json.load(f)
    print(json.dumps(stats, indent=1))
    udp, drops = stats["udp"], stats["drops"]
    if udp["received"] < sent:
        fail("the socket received %d of %d datagrams: the kernel lost %d" %
             (udp["received"], sent, sent - udp["received"]))
    hostile_dropped = stats["drops_total"]
    legit = stats.get("accepted", 0)
    if hostile_dropped != sent:
        fail("%d datagrams sent, %d counted as dropped (accepted: %d)" % (sent, hostile_dropped, legit))
    for reason, n in sorted(expected.items()):
        if drops.get(reason, 0) < n:
            fail("reason %s: %d sent, %d counted" % (reason, n, drops.get(reason, 0)))
    if stats["steps"] < 20:
        fail("the process ran only %d steps" % stats["steps"])
    if target == "sensor-gateway" and stats["published"] != 0:
        fail("the sensor gateway published %d poses from hostile frames" % stats["published"])
    if legit != 0:
        fail("%d hostile datagrams were accepted" % legit)

    if target == "plant":
        poses = [f for f in peer_frames if len(f) == frames.SIZE[frames.POSE]]
        # Five frames per step (100 Hz at T = 0.05 s) per agent: the flood
        # must not have starved the step loop.
        if len(poses) < 5 * AGENTS * (stats["steps"] - 3):
            fail("only %d pose frames in %d steps reached the sensor gateway's port" %
                 (len(poses), stats["steps"]))
        for f in poses:
            agent = struct.unpack_from("<H", f, 8)[0]
            x, y, phi = struct.unpack_from("<3d", f, 32)
            if (x, y, phi) != INITIAL[agent]:
                fail("agent %d moved to (%r, %r, %r): a hostile frame reached the physics" %
                     (agent, x, y, phi))
        print("plant: %d pose frames, every body where it started" % len(poses))
    if target == "actuator-gateway":
        valves = [f for f in peer_frames if len(f) == frames.SIZE[frames.VALVE]]
        if len(valves) < AGENTS * (stats["steps"] - 3):
            fail("only %d valve frames in %d steps reached the plant's port: the flood starved "
                 "the step loop" % (len(valves), stats["steps"]))
        for f in valves:
            on_times = struct.unpack_from("<8d", f, 40)
            if any(t != 0.0 for t in on_times):
                fail("a valve opened without any command: %r" % (on_times,))
        print("actuator gateway: %d valve frames, all closed" % len(valves))
    print("PASS: %d hostile datagrams, all dropped and counted" % sent)


if __name__ == "__main__":
    main()
