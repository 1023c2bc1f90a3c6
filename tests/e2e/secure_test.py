#!/usr/bin/env python3
"""End-to-end tests of DDS Security (ctest label e2e): `smcpc security init`,
then `smcpc launch` with transport.security, real processes on a loopback of
their own (a private network namespace, so that a capture of it holds this
run's traffic and nothing else).

usage: secure_test.py BIN_DIR SOURCE_DIR WORK_DIR CASE DOMAIN PORT

cases:
  secure-VENDOR   (fastdds, cyclonedds) the paper's experiment, lockstep:
                  - first without security, as the control: an intruder's
                    forged commands are matched by the run's readers, and a
                    capture shows the topic, partition and agent names;
                  - then secure: the trajectory equals `smcpc simulate`'s
                    byte for byte while three intruders publish full-thrust
                    commands for abs1 (no certificate; a certificate of
                    another CA; the sensor gateway's stolen certificate and
                    key with permissions forged by another CA), none of them
                    is ever matched, the stolen identity with its own
                    permissions cannot even create a command writer, and the
                    capture holds none of the names in clear; with devices.keys,
                    forged wrench frames sent to the plant (none or a random
                    MAC) are dropped as bad_mac
  secure-mixed    transport.security with launch.vendors mixing the vendors:
                  refused before anything starts, with the reason; and where
                  no one file shows the mix (two launchers, one per "host",
                  each with its own transport.vendor), measured: with Cyclone
                  DDS on both the run completes; with one process on Fast DDS
                  whose GUID is not the largest it never starts, and the
                  error points to the reason
"""
import base64
import hashlib
import json
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

BIN, SRC, WORK, CASE, DOMAIN, PORT = sys.argv[1:7]
DOMAIN = int(DOMAIN)
PORT = int(PORT)
SMCPC = os.path.join(BIN, "smcpc")
INTRUDER = os.path.join(BIN, "transport_intruder")
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "fuzz"))
import make_corpus as frames  # noqa: E402  (the protocol's reference encoder)
from logs import wait_for_line  # noqa: E402
PAPER = os.path.join(SRC, "config", "paper-experiment.yaml")
RUN_ID = f"secure-e2e-{DOMAIN}"
# What a capture must not show in clear: the DDS topic and partition names a
# plain run uses, the clouds, the agents and the run id.
NAMES = ["smcpc_pose", "smcpc_command", "smcpc_prediction", "smcpc_status", "smcpc_truth",
         "smcpc/cloud/cloud-a", "smcpc/cloud/cloud-b", "cloud-a", "cloud-b",
         "abs1", "abs2", "abs3", RUN_ID]


def fail(message):
    print(f"FAIL [{CASE}]: {message}", flush=True)
    sys.exit(1)


def run(args, timeout, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


class Forger:
    """Sends wrench frames for abs1 to the plant's port until stopped: well
    formed and with a valid CRC, one without a MAC and one with a random one
    each round, as anything on the network could."""

    def __init__(self):
        self.sent = 0
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run)
        self.thread.start()

    def run(self):
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        rng = random.Random(7)
        for k in range(2000):  # bounded: 2000 rounds of 20 ms at most
            if self.stop.wait(0.02):
                break
            frame = frames.wrench(agent=0, sequence=rng.getrandbits(32), step=k, fx=0.5)
            for d in (frame, frame + bytes(rng.getrandbits(8) for _ in range(32))):
                try:
                    s.sendto(d, ("127.0.0.1", PORT))
                    self.sent += 1
                except OSError:
                    pass  # nobody on the port yet
        s.close()

    def finish(self):
        self.stop.set()
        self.thread.join(timeout=60)
        return self.sent


def sets(vendor, duration, secure_dir=None):
    s = ["--set", f"timing.duration={duration}", "--set", "timing.clock=lockstep",
         "--set", f"transport.domain_id={DOMAIN}", "--set", f"transport.run_id={RUN_ID}",
         "--set", f"devices.plant.port={PORT}", "--set", f"devices.sensor_gateway.port={PORT + 1}",
         "--set", f"transport.vendor={vendor}"]
    if secure_dir:
        # Secure Fast DDS start-up under the sanitizers takes 15 to 30 s.
        s += ["--set", "launch.start_timeout=120"]
        s += ["--set", f"transport.security={{dir: {secure_dir}}}",
              "--set", f"devices.keys={secure_dir}/devices.keys"]
    return s


def same_files(a, b):
    with open(a, "rb") as f, open(b, "rb") as g:
        return f.read() == g.read()


def security_init(out, extra=()):
    p = run([SMCPC, "security", "init", PAPER, "--out", out,
             "--set", f"transport.domain_id={DOMAIN}", "--set", f"transport.run_id={RUN_ID}"]
            + list(extra), 120)
    if p.returncode != 0:
        fail(f"smcpc security init failed: {p.stdout}{p.stderr}")
    return out


def slot(directory, process):
    return os.path.join(directory, process.replace("/", "."))


def subjects_of(directory):
    with open(os.path.join(directory, "identities.json")) as f:
        return {k: v["subject"] for k, v in json.load(f)["processes"].items()}


def forged_permissions(real, other, work, subject_of, identity_dir):
    """cloud-node/cloud-a's real grant (commands into cloud-a's partition,
    under the run's names), for the certificate subject of `subject_of` in
    `identity_dir` (each directory keys its subjects), signed by the other
    CA."""
    with open(os.path.join(slot(real, "cloud-node/cloud-a"), "permissions.xml")) as f:
        xml = f.read()
    xml = xml.replace(subjects_of(real)["cloud-node/cloud-a"],
                      subjects_of(identity_dir)[subject_of])
    name = "forged-" + subject_of.replace("/", ".")
    src = os.path.join(work, name + ".xml")
    with open(src, "w") as f:
        f.write(xml)
    out = os.path.join(work, name + ".p7s")
    p = run(["openssl", "smime", "-sign", "-text", "-in", src, "-out", out,
             "-signer", os.path.join(other, "ca.pem"), "-inkey", os.path.join(other, "ca.key")], 60)
    if p.returncode != 0:
        fail(f"openssl smime -sign: {p.stderr}")
    return out


def intruder_args(vendor, seconds, names_key=None, files=None):
    a = [INTRUDER, "--vendor", vendor, "--domain", str(DOMAIN), "--run", RUN_ID,
         "--cloud", "cloud-a", "--agent", "0", "--agents", "3", "--seconds", str(seconds)]
    if names_key:
        a += ["--names-key", names_key]
    for k, v in (files or {}).items():
        a += [f"--{k}", v]
    return a


def files_of(identity_dir, identity_slot, access_dir, permissions=None):
    """The six files of a participant: its identity from one place, the
    access documents (and their CA) possibly from another."""
    return {"identity-ca": os.path.join(identity_dir, "ca.pem"),
            "certificate": os.path.join(identity_slot, "identity.pem"),
            "private-key": os.path.join(identity_slot, "identity.key"),
            "permissions-ca": os.path.join(access_dir, "ca.pem"),
            "governance": os.path.join(access_dir, "governance.p7s"),
            "permissions": permissions or os.path.join(identity_slot, "permissions.p7s")}


class Capture:
    """sniff.py on this namespace's loopback, looking for NAMES."""

    def __init__(self, seconds):
        self.p = subprocess.Popen([sys.executable, os.path.join(HERE, "sniff.py"), "lo",
                                   str(seconds), ",".join(NAMES)],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if self.p.stdout.readline().strip() != "listening":
            fail(f"sniff.py did not start: {self.p.stderr.read()}")

    def result(self):
        self.p.terminate()
        out, err = self.p.communicate(timeout=60)
        if self.p.returncode != 0:
            fail(f"sniff.py failed: {err}")
        return json.loads(out)


def tail(path, n=4000):
    with open(path, errors="replace") as f:
        return f.read()[-n:]


def finish(intruder):
    out, err = intruder.communicate(timeout=120)
    try:
        return json.loads(out.strip().splitlines()[-1]), intruder.returncode
    except (ValueError, IndexError):
        fail(f"intruder printed no result (exit {intruder.returncode}): {out} {err[-2000:]}")


def control(vendor):
    """Without security, the same intruder is matched and the names show:
    what the secure run must prevent, so the checks below can fail. Its
    forged commands may well wreck this run (a lockstep gateway takes a
    forged command for a later step as its own), so the run is stopped,
    SIGINT to the launcher, once the intruder is done."""
    out = os.path.join(WORK, "plain")
    capture = Capture(300)
    intruder = subprocess.Popen(intruder_args(vendor, 20), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
    launcher = subprocess.Popen([SMCPC, "launch", PAPER, "--out", out] + sets(vendor, 40),
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    result, _ = finish(intruder)
    if launcher.poll() is None:
        launcher.send_signal(signal.SIGINT)
    try:
        launcher.wait(timeout=60)
    except subprocess.TimeoutExpired:
        launcher.kill()
        launcher.wait()
        fail("the plain control run did not stop within 60 s of SIGINT")
    seen = capture.result()
    print("plain run: intruder", result, "capture", seen["payloads"], "datagrams, names",
          seen["found"])
    if result.get("max_matched_readers", 0) < 1:
        fail(f"the intruder was not matched even without security: {result}")
    # Names only the run's own processes send (the intruder uses cloud-a's
    # partition and the command topic).
    for name in ("smcpc_truth", "smcpc/cloud/cloud-b", "abs3", RUN_ID):
        if seen["found"][name] == 0:
            fail(f"the plain capture does not show {name}: the search cannot see names")


def secure(vendor):
    if os.environ.get("SMCPC_E2E_IN_NETNS") != "1":
        # A loopback of its own: the capture holds this case's traffic only,
        # and the namespace goes with the child, even when it fails.
        env = dict(os.environ, SMCPC_E2E_IN_NETNS="1")
        p = subprocess.run(["unshare", "-n", sys.executable] + sys.argv, env=env, timeout=1500)
        if p.returncode != 0:
            fail(f"the case in its network namespace failed (exit {p.returncode})")
        return
    p = run(["ip", "link", "set", "lo", "up"], 30)
    if p.returncode != 0:
        fail(f"ip link set lo up: {p.stderr}")
    control(vendor)
    real = security_init(os.path.join(WORK, "security"))
    other = security_init(os.path.join(WORK, "other-ca"))
    # Cyclone DDS logs (and so counts) a refused certificate only where it
    # answers the handshake, i.e. in a process whose GUID is the larger
    # (subject_digest); another CA is drawn until some process is larger
    # than the other CA's cloud-a, whose identity an intruder uses.
    members = [p for p in subjects_of(real) if p not in ("launcher", "recorder")]

    def digest_of(directory, process):
        return subject_digest(os.path.join(slot(directory, process), "identity.pem"))

    for _ in range(20):
        intruder_digest = digest_of(other, "cloud-node/cloud-a")
        answering = [p for p in members if digest_of(real, p) > intruder_digest]
        if answering:
            break
        shutil.rmtree(other)
        other = security_init(os.path.join(WORK, "other-ca"))
    if not answering:
        fail("20 CAs drawn, and no process of the run answers the other CA's handshake")
    key = os.path.join(real, "names.key")
    for f in ("ca.key", "names.key", os.path.join("sensor-gateway", "identity.key")):
        mode = os.stat(os.path.join(real, f)).st_mode & 0o777
        if mode != 0o600:
            fail(f"{f} has mode {oct(mode)}, expected 0o600")
    stolen = slot(real, "sensor-gateway")
    # The stolen identity with its own, genuine permissions: the vendor
    # itself refuses a command writer.
    p = run(intruder_args(vendor, 1, key, files_of(real, stolen, real)), 120)
    print("stolen identity, genuine permissions:", p.stdout.strip())
    if p.returncode != 3 or "refused" not in p.stdout:
        fail(f"a command writer with the sensor gateway's permissions was not refused: "
             f"exit {p.returncode} {p.stdout} {p.stderr[-1500:]}")
    intruders = {
        "no certificate": intruder_args(vendor, 30, key),
        # Its own CA's identity for cloud-a, with cloud-a's grant under the
        # run's names signed by that CA: consistent in itself.
        "another CA": intruder_args(vendor, 30, key, files_of(
            other, slot(other, "cloud-node/cloud-a"), other,
            forged_permissions(real, other, WORK, "cloud-node/cloud-a", other))),
        "stolen identity, forged permissions": intruder_args(vendor, 30, key, files_of(
            real, stolen, other, forged_permissions(real, other, WORK, "sensor-gateway", real))),
    }
    # The intruders join once the run has started: each keeps failing its
    # handshake with every process, about once a second, and that slows a
    # secure Fast DDS run's own discovery (docs/security.md, denial of
    # service); what they are tested for is getting a command applied.
    out = os.path.join(WORK, "secure")
    capture = Capture(600)
    console = os.path.join(WORK, "secure-launch.log")  # a file: a pipe could fill and block it
    with open(console, "w") as f:
        launcher = subprocess.Popen([SMCPC, "launch", PAPER, "--out", out]
                                    + sets(vendor, 240, real), stdout=f, stderr=subprocess.STDOUT)
    if not wait_for_line(os.path.join(out, "logs", "plant.log"), "every peer matched and ready",
                         120):
        launcher.kill()
        launcher.wait()
        fail(f"the secure run did not start within 120 s: {tail(console)}")
    joined = time.monotonic()
    # Fast DDS 2.9 leaks OpenSSL objects for every handshake that fails
    # (libcrypto allocations, about one EC group per refused peer); the
    # intruders' handshakes all fail, and an intruder's leaks are not ours.
    env = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") + ":detect_leaks=0")
    running = {name: subprocess.Popen(a, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                      env=env)
               for name, a in intruders.items()}
    forger = Forger()
    launcher.wait(timeout=600)
    overlap = time.monotonic() - joined
    forged_frames = forger.finish()
    seen = capture.result()
    results = {name: finish(i) for name, i in running.items()}
    print(f"secure launch exit {launcher.returncode}; it ran {overlap:.1f} s with the intruders")
    if launcher.returncode != 0:
        fail(f"the secure launch did not complete: {tail(console)}")
    if overlap < 3.0:
        fail(f"the run ended {overlap:.1f} s after the intruders joined: too soon to mean anything")
    for name, (result, code) in results.items():
        print(f"intruder ({name}):", result)
        if code != 0 or result.get("published", 0) < 100:
            fail(f"intruder ({name}) did not run: exit {code} {result}")
        if result["max_matched_readers"] != 0:
            fail(f"intruder ({name}) was matched by {result['max_matched_readers']} readers")
    # What the run's processes saw of it: secure, and the participants
    # refused (Fast DDS tells its listener; Cyclone DDS logs each failure).
    with open(os.path.join(out, "stats", "actuator-gateway_abs1.json")) as f:
        dds = json.load(f)["dds"]
    print("abs1's gateway:", dds)
    if dds["secure"] is not True:
        fail(f"abs1's gateway does not say it ran secure: {dds}")
    # Fast DDS counts refusals either way round; Cyclone DDS in the
    # processes that answer the other CA's handshake.
    # (The recorder writes no --stats file.)
    counted = {}
    for p in (members if vendor == "fastdds" else answering):
        stats = os.path.join(out, "stats", p.replace("/", "_") + ".json")
        if os.path.exists(stats):
            with open(stats) as f:
                counted[p] = json.load(f)["dds"]["rejected_participants"]
    print("refused participants counted:", counted)
    if not counted or any(c is None for c in counted.values()) or sum(counted.values()) < 1:
        fail(f"{vendor} counted no refused participant: {counted}")
    # The forged device frames: dropped as bad_mac by the plant, none applied.
    with open(os.path.join(out, "stats", "plant.json")) as f:
        plant = json.load(f)
    print(f"forged device frames: {forged_frames} sent; plant:", plant["udp"]["authenticated"],
          plant["drops"])
    if plant["udp"]["authenticated"] is not True:
        fail("the plant's device link was not authenticated")
    # Some were sent before the plant had its port, or after it left.
    bad_mac = plant["drops"]["bad_mac"]
    if bad_mac < 50 or bad_mac > forged_frames:
        fail(f"{forged_frames} forged frames sent, {bad_mac} dropped as bad_mac")
    sim = os.path.join(WORK, "secure-simulate")
    q = run([SMCPC, "simulate", PAPER, "--out", sim] + sets(vendor, 240, real), 600)
    if q.returncode != 0:
        fail(f"simulate failed: {q.stderr[-2000:]}")
    for f in ("trajectory.csv", "summary.json"):
        if not same_files(os.path.join(out, f), os.path.join(sim, f)):
            fail(f"{f} of the secure run differs from smcpc simulate's")
    print("secure run: trajectory.csv and summary.json equal simulate's")
    print("secure capture:", seen["payloads"], "datagrams, names", seen["found"])
    if seen["payloads"] < 1000:
        fail(f"the capture saw only {seen['payloads']} datagrams")
    shown = {n: c for n, c in seen["found"].items() if c}
    if shown:
        fail(f"names in clear in the secure run's traffic: {shown}")


def subject_digest(pem_path):
    """SHA-256 of the DER subject of a PEM certificate: DDS Security makes
    the first 47 bits of a participant's GUID from it, and the participant
    with the smaller GUID begins the handshake (both vendors)."""
    with open(pem_path) as f:
        body = "".join(l for l in f.read().splitlines() if l and not l.startswith("-----"))
    der = base64.b64decode(body)

    def tlv(i):  # (tag, start of the value, end of the element)
        tag, n = der[i], der[i + 1]
        i += 2
        if n & 0x80:
            size, n = n & 0x7f, 0
            for b in der[i:i + size]:
                n = (n << 8) | b
            i += size
        return tag, i, i + n

    _, tbs, _ = tlv(0)           # Certificate
    _, i, _ = tlv(tbs)           # TBSCertificate
    tag, _, end = tlv(i)
    if tag == 0xA0:              # [0] version
        i = end
    for _ in range(4):           # serial, signature algorithm, issuer, validity
        i = tlv(i)[2]
    return hashlib.sha256(der[i:tlv(i)[2]]).digest()


def host_key(process):
    """The `hosts` key of a process id: "cloud-node/cloud-a" is cloud-a."""
    return process.split("/", 1)[1] if "/" in process else process


def two_host_launch(real, vendors, name, moved):
    """`moved` on a second "host" (its own launcher), secure; vendors: the
    first launcher's and the second's. Returns both results."""
    # 60 s: enough for secure Fast DDS processes to meet each other, so that
    # a failure is the vendors', not the time's.
    shared = sets(vendors[0], 20, real) + ["--set", f"hosts={{{host_key(moved)}: second}}",
                                           "--set", "launch.start_timeout=60"]
    second = subprocess.Popen([SMCPC, "launch", PAPER, "--out", os.path.join(WORK, name + "-b"),
                               "--host", "second"] + shared
                              + ["--set", f"transport.vendor={vendors[1]}"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = run([SMCPC, "launch", PAPER, "--out", os.path.join(WORK, name + "-a")] + shared, 300)
    out, err = second.communicate(timeout=300)
    return first, (second.returncode, out + err)


def mixed():
    """Refused where the scenario shows it (launch.vendors); where it cannot
    (each host's own transport.vendor), measured."""
    real = security_init(os.path.join(WORK, "security"))
    p = run([SMCPC, "launch", PAPER, "--out", os.path.join(WORK, "mixed")]
            + sets("fastdds", 20, real) + ["--set", "launch.vendors={cloud-b: cyclonedds}"], 120)
    print(p.stderr.strip())
    if p.returncode != 2:
        fail(f"a secure mixed-vendor launch exited {p.returncode}, expected 2 (refused)")
    for text in ("one DDS vendor", "authentication handshake", "launch.vendors"):
        if text not in p.stderr:
            fail(f"the refusal does not say '{text}': {p.stderr}")
    if os.path.exists(os.path.join(WORK, "mixed", "logs")):
        fail("processes were started before the refusal")
    # Whether a mixed pair authenticates depends on which vendor begins the
    # handshake: Cyclone DDS 0.10 cannot read the request of Fast DDS 2.9.
    with open(os.path.join(real, "identities.json")) as f:
        processes = [p for p in json.load(f)["processes"] if p != "launcher"]
    digest = {p: subject_digest(os.path.join(slot(real, p), "identity.pem")) for p in processes}
    largest = max(processes, key=digest.get)
    smaller = next(p for p in ("cloud-node/cloud-b", "cloud-node/cloud-a") if p != largest)
    print(f"largest GUID: {largest}; moved to Fast DDS where it fails: {smaller}")
    # The control: the same split over two launchers on one vendor runs.
    first, (code, text) = two_host_launch(real, ("cyclonedds", "cyclonedds"), "same", smaller)
    if first.returncode != 0 or code != 0:
        fail(f"the secure two-launcher run on one vendor failed: exit {first.returncode}, {code}: "
             f"{first.stderr[-1500:]} {text[-1500:]}")
    print("secure, two launchers, Cyclone DDS on both: completed")
    # Cyclone DDS 0.10 here, Fast DDS 2.9 for one process whose GUID is not
    # the largest: it begins the handshake with a larger Cyclone participant,
    # which fails; the seven Cyclone processes meet each other (as in the
    # control), so the failed start is the mix's.
    first, (code, text) = two_host_launch(real, ("cyclonedds", "fastdds"), "mixed-hosts", smaller)
    print(f"secure, Cyclone DDS and Fast DDS ({smaller}):", first.returncode, code)
    if first.returncode == 0 and code == 0:
        fail(f"a secure run with Fast DDS for {smaller} completed, though Fast DDS began a "
             "handshake with Cyclone DDS: secure mixed vendors may work now "
             "(docs/security.md#mixed-vendors)")
    hint = "docs/security.md#mixed-vendors"
    if hint not in first.stderr + first.stdout + text:
        fail(f"the failed start does not point to {hint}: {first.stderr[-2000:]} {text[-2000:]}")


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    if CASE == "secure-mixed":
        mixed()
    elif CASE.startswith("secure-"):
        secure(CASE.split("-", 1)[1])
    else:
        fail(f"unknown case {CASE}")
    print(f"PASS [{CASE}]")


main()
