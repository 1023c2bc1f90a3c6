#!/usr/bin/env python3
"""deploy/ as shipped (docs/deployment.md):

- every ExecStart names an executable the build makes and passes only
  options its --help lists; every host file's SMCPC_ARGS are taken by every
  executable;
- every service is part of smcpc.target and wanted by it only: no service
  starts at boot by itself, and smcpc.target does only once it is enabled;
- no service restarts (Restart=no: lockstep peers refuse a restarted
  process); the realtime drop-in restarts on failure with launch.restart's
  defaults (retries, backoff) from `smcpc schema --json`;
- `systemd-analyze verify` accepts every unit, each template as an
  instance, and the drop-in, with not one warning. It runs in a private
  mount namespace (unshare -m, root) where the build's binaries are bind
  mounted on /usr/local/bin and the units on /etc/systemd/system, as an
  installation would place them; nothing outside the namespace changes.

    deploy_test.py BIN_DIR DEPLOY_DIR
"""

import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

FAILURES = []


def fail(message):
    print("FAIL: " + message, flush=True)
    FAILURES.append(message)


def sections(path):
    """{section: [(key, value)]} of a unit file (comments and blanks skipped)."""
    out, current = {}, None
    for line in open(path):
        line = line.strip()
        if not line or line[0] in "#;":
            continue
        m = re.fullmatch(r"\[(\w+)\]", line)
        if m:
            current = out.setdefault(m.group(1), [])
        elif current is not None and "=" in line:
            key, value = line.split("=", 1)
            current.append((key.strip(), value.strip()))
    return out


def values(units, section, key):
    return [v for k, v in units.get(section, []) if k == key]


def check_exec_start(bin_dir, unit_path):
    lines = [l for l in open(unit_path) if l.startswith("ExecStart=")]
    if len(lines) != 1:
        fail("%s has %d ExecStart lines" % (unit_path, len(lines)))
        return None
    words = lines[0][len("ExecStart="):].split()
    exe = os.path.join(bin_dir, os.path.basename(words[0]))
    if not words[0].startswith("/usr/local/bin/") or not os.path.exists(exe):
        fail("%s starts %s, which the build does not make" % (unit_path, words[0]))
        return None
    usage = subprocess.run([exe, "--help"], stdout=subprocess.PIPE, timeout=30).stdout.decode()
    for flag in [w for w in words[1:] if w.startswith("--")]:
        if not re.search(re.escape(flag) + r"\b", usage):
            fail("%s passes %s, which %s --help does not list" % (unit_path, flag, exe))
    print("%s: %s, options %s" % (os.path.basename(unit_path), os.path.basename(exe),
                                  " ".join(w for w in words[1:] if w.startswith("--"))))
    return os.path.basename(exe)


def check_host_files(bin_dir, deploy, programs):
    """Every host's SMCPC_ARGS go to each of its units: each executable must take them."""
    for env_file in sorted(glob.glob(os.path.join(deploy, "hosts", "*.env"))):
        env = open(env_file).read()
        flags = [w for w in re.findall(r"^SMCPC_ARGS=.*$", env, re.M)[0].split("=", 1)[1].split()
                 if w.startswith("--")]
        for prog in programs:
            usage = subprocess.run([os.path.join(bin_dir, prog), "--help"],
                                   stdout=subprocess.PIPE, timeout=30).stdout.decode()
            for flag in flags:
                if not re.search(re.escape(flag) + r"\b", usage):
                    fail("%s passes %s, which %s does not take" %
                         (os.path.basename(env_file), flag, prog))
        print("%s: %s taken by %s" % (os.path.basename(env_file), " ".join(flags),
                                      ", ".join(programs)))


def check_grouping_and_restarts(services, target):
    for path in services:
        u = sections(path)
        name = os.path.basename(path)
        if values(u, "Unit", "PartOf") != ["smcpc.target"]:
            fail("%s is not PartOf=smcpc.target" % name)
        if values(u, "Install", "WantedBy") != ["smcpc.target"]:
            fail("%s is wanted by %s, not by smcpc.target only (it would start at boot)" %
                 (name, values(u, "Install", "WantedBy")))
        for key in ("RequiredBy", "Alias", "Also"):
            if values(u, "Install", key):
                fail("%s has %s= in [Install]" % (name, key))
        if values(u, "Service", "Restart") != ["no"]:
            fail("%s restarts (%s): a restarted lockstep process is refused" %
                 (name, values(u, "Service", "Restart")))
    t = sections(target)
    if values(t, "Install", "WantedBy") != ["multi-user.target"]:
        fail("smcpc.target: enabling it should start the run at boot (WantedBy=multi-user.target)")
    print("%d services: PartOf= and WantedBy= smcpc.target only, Restart=no" % len(services))


def schema_default(bin_dir, path):
    rows = json.loads(subprocess.run([os.path.join(bin_dir, "smcpc"), "schema", "--json"],
                                     stdout=subprocess.PIPE, timeout=30, check=True).stdout)
    for row in rows:
        if row["path"] == path:
            return row["default"]
    fail("smcpc schema has no %s" % path)
    return None


def check_drop_in(bin_dir, drop_in):
    u = sections(drop_in)
    if values(u, "Service", "Restart") != ["on-failure"]:
        fail("realtime-restart.conf does not set Restart=on-failure")
    retries = schema_default(bin_dir, "launch.restart.<kind>.retries")
    backoff = schema_default(bin_dir, "launch.restart.<kind>.backoff")
    burst = values(u, "Unit", "StartLimitBurst")
    if retries is None or burst != [str(int(retries) + 1)]:
        fail("StartLimitBurst=%s, but launch.restart.<kind>.retries is %s (one start + retries)" %
             (burst, retries))
    sec = values(u, "Service", "RestartSec")
    if backoff is None or sec != ["%dms" % round(float(backoff) * 1000)]:
        fail("RestartSec=%s, but launch.restart.<kind>.backoff is %s s" % (sec, backoff))
    print("realtime-restart.conf: on-failure, %s restarts, %s apart" % (retries, sec))


def verify(bin_dir, deploy, services, target, drop_in):
    """systemd-analyze verify in a private mount namespace; any output fails."""
    analyze = shutil.which("systemd-analyze")
    if not analyze:
        fail("systemd-analyze is missing (tools/install-deps installs systemd)")
        return
    with tempfile.TemporaryDirectory() as tmp:
        bins = os.path.join(tmp, "bin")
        units = os.path.join(tmp, "system")
        os.makedirs(bins)
        os.makedirs(units)
        for exe in glob.glob(os.path.join(bin_dir, "smcpc*")):
            os.symlink(os.path.abspath(exe), os.path.join(bins, os.path.basename(exe)))
        for f in services + [target]:
            shutil.copy(f, units)
        names = ["smcpc.target"]
        for f in services:
            name = os.path.basename(f)
            if name.endswith("@.service"):
                # A template is verified as an instance, with the drop-in.
                d = os.path.join(units, name + ".d")
                os.makedirs(d)
                shutil.copy(drop_in, d)
                instance = "cloud-a" if "cloud-node" in name else "abs1"
                name = name.replace("@.service", "@%s.service" % instance)
            names.append(name)
        # The plant with the drop-in as well (a unit of its own).
        d = os.path.join(units, "smcpc-plant.service.d")
        os.makedirs(d)
        shutil.copy(drop_in, d)
        script = ('mount --bind "$1" /usr/local/bin && mount --bind "$2" /etc/systemd/system && '
                  'shift 2 && cd / && exec "$@"')
        p = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c", script, "sh",
                            bins, units, analyze, "verify", "--man=no"] + names,
                           capture_output=True, text=True, timeout=120)
        if p.returncode != 0 or p.stdout.strip() or p.stderr.strip():
            fail("systemd-analyze verify %s (exit %d):\n%s%s" %
                 (" ".join(names), p.returncode, p.stdout, p.stderr))
        else:
            print("systemd-analyze verify: %s: no complaint" % " ".join(names))


def main():
    bin_dir, deploy = sys.argv[1], sys.argv[2]
    services = sorted(glob.glob(os.path.join(deploy, "systemd", "*.service")))
    target = os.path.join(deploy, "systemd", "smcpc.target")
    drop_in = os.path.join(deploy, "systemd", "realtime-restart.conf")
    if len(services) < 5 or not os.path.exists(target) or not os.path.exists(drop_in):
        print("FAIL: expected 5 services, smcpc.target and realtime-restart.conf, found %r" %
              os.listdir(os.path.join(deploy, "systemd")))
        sys.exit(1)
    programs = sorted({p for p in (check_exec_start(bin_dir, u) for u in services) if p})
    check_host_files(bin_dir, deploy, programs)
    check_grouping_and_restarts(services, target)
    check_drop_in(bin_dir, drop_in)
    verify(bin_dir, deploy, services, target, drop_in)
    if FAILURES:
        sys.exit(1)
    print("PASS")


if __name__ == "__main__":
    main()
