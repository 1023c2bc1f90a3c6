#!/usr/bin/env python3
"""End-to-end over a LAN of its own (ctest label e2e): three hosts, each a
network namespace with a veth into a bridge, one `smcpc launch --host H` per
host, transport.network: lan.

usage: lan_test.py BIN_DIR SOURCE_DIR WORK_DIR CASE DOMAIN PORT

cases: lan-multicast-VENDOR, lan-peers-VENDOR (VENDOR: fastdds, cyclonedds,
mixed); lan-deploy-VENDOR (fastdds, cyclonedds), multicast, where each host
runs the ExecStart lines of the deploy/ units it enables (docs/deployment.md)
with its shipped env file instead of `smcpc launch`; and lan-loss-VENDOR: multicast, with nftables in host cb's namespace
dropping one UDP datagram in five that reaches it. The table host runs the
plant, the gateways and the recorder; hosts ca and cb one cloud node each.
In lockstep the trajectory equals `simulate`'s byte for byte; lan-loss-realtime
(Cyclone DDS, 60 s of wall time) completes and its formation settles within
5 cm; a capture on the bridge holds UDP between the three addresses only
(and, multicast, to the DDS multicast group; with peers no multicast at
all); a capture on each host's lo holds no 127.0.0.0/8 traffic.

Nothing in the namespace the test starts in changes: the test re-runs
itself in a private network namespace (unshare -n) that holds the bridge,
and each host is a namespace held by a `sleep` child of its own, so that all
of them, their veths and the bridge go away with their processes, even when
the test is killed. Every wait is bounded.
"""
import ipaddress
import json
import os
import re
import subprocess
import sys
import time

import formation

BIN, SRC, WORK, CASE, DOMAIN, PORT = sys.argv[1:7]
DOMAIN = int(DOMAIN)
PORT = int(PORT)
LAUNCH = os.path.join(BIN, "smcpc")
HERE = os.path.dirname(os.path.abspath(__file__))
SUBNET = ipaddress.ip_network(f"10.{200 + DOMAIN % 50}.{DOMAIN}.0/24")
HOSTS = {"table": 1, "ca": 2, "cb": 3}  # host -> last byte of its address
LIFETIME_S = 400  # the hosts' namespaces outlive a killed test by at most this


def fail(message):
    print(f"FAIL [{CASE}]: {message}", flush=True)
    sys.exit(1)


def run(args, timeout, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


def must(args, timeout=30):
    p = run(args, timeout)
    if p.returncode != 0:
        fail(f"{' '.join(args)}: {p.stderr.strip()}")
    return p


def address(host):
    return str(SUBNET.network_address + HOSTS[host])


def same_files(a, b):
    with open(a, "rb") as f, open(b, "rb") as g:
        return f.read() == g.read()


def make_hosts():
    """The bridge here, one namespace per host (pid of its holder)."""
    must(["ip", "link", "set", "lo", "up"])
    must(["ip", "link", "add", "br0", "type", "bridge"])
    must(["ip", "link", "set", "br0", "up"])
    holders = {}
    for host in HOSTS:
        holder = subprocess.Popen(["unshare", "-n", "sleep", str(LIFETIME_S)])
        holders[host] = holder
        # unshare has made the namespace once /proc/PID/ns/net differs from ours.
        deadline = time.monotonic() + 10
        while os.readlink(f"/proc/{holder.pid}/ns/net") == os.readlink("/proc/self/ns/net"):
            if time.monotonic() > deadline:
                fail(f"no namespace for host {host}")
            time.sleep(0.01)
        veth = f"v-{host}"
        must(["ip", "link", "add", veth, "type", "veth", "peer", "name", "eth0", "netns",
              str(holder.pid)])
        must(["ip", "link", "set", veth, "master", "br0", "up"])
        inside = ["nsenter", "-t", str(holder.pid), "-n"]
        must(inside + ["ip", "link", "set", "lo", "up"])
        must(inside + ["ip", "addr", "add", f"{address(host)}/{SUBNET.prefixlen}", "dev", "eth0"])
        must(inside + ["ip", "link", "set", "eth0", "up"])
    return holders


def drop_in(holders, host, one_in):
    """nftables in `host`'s namespace: one UDP datagram in `one_in` that
    reaches it is dropped (the input hook: silent loss)."""
    for cmd in (["nft", "add", "table", "inet", "smcpc_loss"],
                ["nft", "add", "chain", "inet", "smcpc_loss", "in",
                 "{ type filter hook input priority 0; }"],
                ["nft", "add", "rule", "inet", "smcpc_loss", "in", "meta", "l4proto", "udp",
                 "numgen", "random", "mod", str(one_in), "==", "0", "counter", "drop"]):
        must(in_host(holders, host, cmd))


def in_host(holders, host, args):
    return ["nsenter", "-t", str(holders[host].pid), "-n"] + args


# lan-deploy-*: the units each host enables, as docs/deployment.md says.
DEPLOY_UNITS = {
    "table": ["smcpc-plant.service", "smcpc-sensor-gateway.service",
              "smcpc-actuator-gateway@abs1.service", "smcpc-actuator-gateway@abs2.service",
              "smcpc-actuator-gateway@abs3.service", "smcpc-recorder.service"],
    "ca": ["smcpc-cloud-node@cloud-a.service"],
    "cb": ["smcpc-cloud-node@cloud-b.service"],
}


def read_env_file(path):
    """KEY=VALUE lines of a systemd EnvironmentFile (no quoting is used)."""
    env = {}
    for line in open(path):
        line = line.strip()
        if line and not line.startswith("#") and "=" in line:
            key, value = line.split("=", 1)
            env[key] = value
    return env


def unit_command(unit, env, state):
    """What systemd runs for `unit` (deploy/systemd): %i is the instance,
    ${VAR} one word, $VAR split on white space; the binaries from BIN
    instead of /usr/local/bin and `state` instead of /var/lib/smcpc (the
    StateDirectory)."""
    template = re.sub(r"@[^.]+\.service$", "@.service", unit)
    instance = unit[unit.index("@") + 1:-len(".service")] if "@" in unit else ""
    path = os.path.join(SRC, "deploy", "systemd", template)
    line = [l for l in open(path) if l.startswith("ExecStart=")][0][len("ExecStart="):]
    words = []
    for w in line.replace("%i", instance).split():
        m = re.fullmatch(r"\$\{(\w+)\}", w)
        if m:
            words.append(env[m.group(1)])
        elif w.startswith("$"):
            words += env[w[1:]].split()
        else:
            words.append(w.replace("/var/lib/smcpc", state))
    words[0] = os.path.join(BIN, os.path.basename(words[0]))
    return words


def start_units(holders, host, sets, state):
    """Starts the units of `host` (DEPLOY_UNITS) in its namespace with its
    shipped env file, SMCPC_ARGS extended by `sets`; {unit: (Popen, log path)}."""
    shipped = "table-host.env" if host == "table" else "cloud-host.env"
    env = read_env_file(os.path.join(SRC, "deploy", "hosts", shipped))
    env["SMCPC_CONFIG"] = os.path.join(SRC, "config", "paper-experiment.yaml")
    env["SMCPC_ARGS"] = " ".join([env.get("SMCPC_ARGS", "")] + sets)
    os.makedirs(state, exist_ok=True)
    started = {}
    for unit in DEPLOY_UNITS[host]:
        log = os.path.join(state, unit + ".log")
        with open(log, "w") as f:
            started[unit] = (subprocess.Popen(in_host(holders, host,
                                                      unit_command(unit, env, state)),
                                              stdout=f, stderr=subprocess.STDOUT), log)
    return started


def wait_units(started, deadline):
    """Every unit's exit code (None: killed at `deadline`, a time.monotonic()),
    logs printed on failure."""
    codes = {}
    for unit, (p, log) in started.items():
        try:
            codes[unit] = p.wait(timeout=max(1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
            codes[unit] = None
        if codes[unit] != 0:
            print(f"--- {unit} (exit {codes[unit]})\n{open(log).read()[-1500:]}", flush=True)
    return codes


def vendor_sets(vendor):
    if vendor == "mixed":
        return ["--set", "transport.vendor=fastdds",
                "--set", "launch.vendors={cloud-b: cyclonedds, recorder: cyclonedds}"]
    return ["--set", f"transport.vendor={vendor}"]


def run_launchers(holders, outs, config, sets):
    """One `smcpc launch --host H` per host, all at once; fails unless every one succeeds."""
    launchers = {}
    for host in HOSTS:
        own = [] if host == "table" else ["--host", host]
        launchers[host] = subprocess.Popen(
            in_host(holders, host, [LAUNCH, "launch", config, "--out", outs[host]] + own + sets),
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for host, p in launchers.items():
        try:
            text, _ = p.communicate(timeout=300)
        except subprocess.TimeoutExpired:
            p.kill()
            text, _ = p.communicate()
        print(f"--- {host} (exit {p.returncode})\n{text[-1500:]}", flush=True)
    bad = {h: p.returncode for h, p in launchers.items() if p.returncode != 0}
    if bad:
        fail(f"launchers failed: {bad}")


def run_units(holders, outs, sets):
    """deploy/ as a user installs it, without systemd: each host runs its
    units' ExecStart with its shipped env file (SMCPC_ARGS extended by the
    test's keys, none with a space: systemd splits them). The recorder's
    results land where its unit says, /var/lib/smcpc/run, here
    outs["table"]/run; they are moved up to outs["table"] for the comparison."""
    if sets[::2] != ["--set"] * (len(sets) // 2):
        fail(f"expected --set pairs only: {sets}")
    # hosts: and launch.* are the launcher's; the run's identity is the
    # deployment's to give (deploy/README.md).
    keys = [k for k in sets[1::2] if not k.startswith(("hosts=", "launch."))]
    daemon_sets = [w for k in keys + ["transport.run_id=deploy-test"] for w in ("--set", k)]
    if any(" " in w for w in daemon_sets):
        fail(f"a key with a space cannot pass through SMCPC_ARGS: {daemon_sets}")
    started = {h: start_units(holders, h, daemon_sets, outs[h]) for h in HOSTS}
    codes = {}
    deadline = time.monotonic() + 300  # one for all hosts, within the namespaces' lifetime
    for h in HOSTS:
        codes.update(wait_units(started[h], deadline))
    print("units:", codes, flush=True)
    bad = {u: c for u, c in codes.items() if c != 0}
    if bad:
        fail(f"units failed: {bad}")
    for f in ("trajectory.csv", "summary.json"):
        os.replace(os.path.join(outs["table"], "run", f), os.path.join(outs["table"], f))


def main_in_namespace():
    mode, vendor = CASE.split("-")[1:3]
    realtime = vendor == "realtime"
    config = os.path.join(SRC, "config", "paper-experiment.yaml")
    # Realtime runs 60 s of wall time: long enough for the formation to settle.
    sets = ["--set", f"timing.duration={60 if realtime else 40}",
            "--set", f"timing.clock={'realtime' if realtime else 'lockstep'}",
            "--set", f"transport.domain_id={DOMAIN}", "--set", f"devices.plant.port={PORT}",
            "--set", f"devices.sensor_gateway.port={PORT + 1}",
            "--set", "hosts={cloud-a: ca, cloud-b: cb}",
            "--set", "transport.network=lan", "--set", "transport.interface=eth0",
            "--set", "launch.look_for_runs=0"] + vendor_sets("cyclonedds" if realtime else vendor)
    if mode == "peers":
        peers = ",".join(address(h) for h in HOSTS)
        sets += ["--set", f"transport.peers=[{peers}]"]
    holders = make_hosts()
    try:
        if mode == "loss":
            drop_in(holders, "cb", 5)
        seconds = 300  # at most; they are stopped when the launchers are done
        sniff = [sys.executable, os.path.join(HERE, "sniff.py")]
        # The bridge's ports, each a host's cable (br0 itself sees only what is
        # for the bridge), and each host's lo.
        sniffers = {}
        for host in HOSTS:
            sniffers[f"v-{host}"] = subprocess.Popen(sniff + [f"v-{host}", str(seconds)],
                                                     stdout=subprocess.PIPE, text=True)
            sniffers[host] = subprocess.Popen(in_host(holders, host, sniff + ["lo", str(seconds)]),
                                              stdout=subprocess.PIPE, text=True)
        for name, s in sniffers.items():
            if s.stdout.readline().strip() != "listening":  # its socket is open
                fail(f"the capture on {name} did not start")
        outs = {h: os.path.join(WORK, CASE, h) for h in HOSTS}
        if mode == "deploy":
            run_units(holders, outs, sets)
        else:
            run_launchers(holders, outs, config, sets)
        if mode == "loss":
            dropped = must(in_host(holders, "cb", ["nft", "list", "chain", "inet", "smcpc_loss",
                                                   "in"])).stdout
            n = re.search(r"counter packets (\d+)", dropped)
            print("dropped in cb:", n.group(0) if n else dropped)
            if not n or int(n.group(1)) < 100:
                fail(f"the rule in cb dropped too little to mean anything: {dropped}")
        captures = {}
        for name, s in sniffers.items():
            s.terminate()
            out, _ = s.communicate(timeout=30)
            captures[name] = json.loads(out)["udp"]
    finally:
        for h in holders.values():
            h.kill()
            h.wait()
    if realtime:
        # The device links do not resend in realtime, and DDS gives up on
        # what is too late: cb's controller runs on what arrives. The run must complete (above) and
        # the formation settle.
        check_formation_settles(outs["table"], 0.05)
        check_captures(captures, mode)
        return
    sim = os.path.join(WORK, CASE, "simulate")
    p = run([LAUNCH, "simulate", config, "--out", sim] + sets, 300)
    if p.returncode != 0:
        fail(f"simulate failed: {p.stderr[-2000:]}")
    for f in ("trajectory.csv", "summary.json"):
        if not same_files(os.path.join(outs["table"], f), os.path.join(sim, f)):
            fail(f"{f} of the run over the LAN differs from smcpc simulate's")
    print(f"{CASE}: trajectory.csv and summary.json equal simulate's")
    check_captures(captures, mode)


def check_formation_settles(out, band):
    problem = formation.unsettled(out, band)
    if problem:
        fail(problem)
    print(f"the formation settled within {band} m")



def is_device(sport, dport):
    """A device frame: to or from the plant's or the sensor gateway's port
    (the table host's device links are on its loopback, as devices.* say)."""
    return bool({sport, dport} & {PORT, PORT + 1})


def check_captures(captures, mode):
    """DDS between the three hosts' addresses only (and, multicast, to the
    group); on each host's lo nothing on 127.0.0.0/8 but device frames."""
    ours = {address(h) for h in HOSTS}
    between = set()
    on_bridge = [c for h in HOSTS for c in captures[f"v-{h}"]]
    for src, dst, sport, dport, n in on_bridge:
        multicast = ipaddress.ip_address(dst).is_multicast
        if src not in ours or (dst not in ours and not multicast):
            fail(f"on the bridge: {n} datagram(s) {src} -> {dst}, not between the hosts")
        if multicast and mode == "peers":
            fail(f"on the bridge: {n} multicast datagram(s) {src} -> {dst} with unicast peers")
        if not multicast:
            between.add((src, dst))
    hosts_heard = {s for s, _ in between} | {d for _, d in between}
    if hosts_heard != ours:
        fail(f"on the bridge, unicast traffic only among {sorted(hosts_heard)}")
    print(f"bridge ports: {sum(c[-1] for c in on_bridge)} datagrams, all among {sorted(ours)}"
          + (", no multicast" if mode == "peers" else " and the multicast group"))
    for host in HOSTS:
        dds = [c for c in captures[host] if not is_device(c[2], c[3])]
        for src, dst, sport, dport, n in dds:
            if ipaddress.ip_address(src).is_loopback or ipaddress.ip_address(dst).is_loopback:
                fail(f"on {host}'s lo: {n} datagram(s) {src}:{sport} -> {dst}:{dport}, not a "
                     "device frame")
        print(f"{host} lo: {sum(c[-1] for c in dds)} DDS datagrams, none on 127.0.0.0/8 (to its "
              f"own address: the kernel delivers those through lo), "
              f"{sum(c[-1] for c in captures[host]) - sum(c[-1] for c in dds)} device frames")


if CASE.split("-")[0] != "lan" or len(CASE.split("-")) != 3:
    fail("unknown case")
if os.environ.get("SMCPC_E2E_IN_NETNS") != "1":
    env = dict(os.environ, SMCPC_E2E_IN_NETNS="1")
    p = subprocess.run(["unshare", "-n", sys.executable] + sys.argv, env=env, timeout=900)
    sys.exit(p.returncode)
main_in_namespace()
print(f"PASS [{CASE}]")
