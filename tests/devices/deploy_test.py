#!/usr/bin/env python3
"""The systemd units under deploy/ start real executables with options they
take: for every ExecStart, the executable exists in BIN_DIR and every --flag
it passes is listed in that executable's --help.

    deploy_test.py BIN_DIR DEPLOY_DIR
"""

import glob
import os
import re
import subprocess
import sys


def main():
    bin_dir, deploy = sys.argv[1], sys.argv[2]
    units = sorted(glob.glob(os.path.join(deploy, "systemd", "*.service")))
    if len(units) < 5:
        print("FAIL: expected the device, cloud-node and recorder units, found %r" % units)
        sys.exit(1)
    failures = 0
    for unit in units:
        lines = [l for l in open(unit) if l.startswith("ExecStart=")]
        if len(lines) != 1:
            print("FAIL: %s has %d ExecStart lines" % (unit, len(lines)))
            failures += 1
            continue
        words = lines[0][len("ExecStart="):].split()
        exe = os.path.join(bin_dir, os.path.basename(words[0]))
        if not os.path.exists(exe):
            print("FAIL: %s starts %s, which the build does not make" % (unit, words[0]))
            failures += 1
            continue
        usage = subprocess.run([exe, "--help"], stdout=subprocess.PIPE, timeout=30).stdout.decode()
        for flag in [w for w in words[1:] if w.startswith("--")]:
            if not re.search(re.escape(flag) + r"\b", usage):
                print("FAIL: %s passes %s, which %s --help does not list" % (unit, flag, exe))
                failures += 1
        print("%s: %s, options %s" % (os.path.basename(unit), os.path.basename(exe),
                                      " ".join(w for w in words[1:] if w.startswith("--"))))
    # Every host's SMCPC_ARGS go to each of its units: each executable must take them.
    programs = sorted({os.path.basename(l.split()[0][len("ExecStart="):])
                       for u in units for l in open(u) if l.startswith("ExecStart=")})
    for env_file in sorted(glob.glob(os.path.join(deploy, "hosts", "*.env"))):
        env = open(env_file).read()
        flags = [w for w in re.findall(r"^SMCPC_ARGS=.*$", env, re.M)[0].split("=", 1)[1].split()
                 if w.startswith("--")]
        for prog in programs:
            usage = subprocess.run([os.path.join(bin_dir, prog), "--help"],
                                   stdout=subprocess.PIPE, timeout=30).stdout.decode()
            for flag in flags:
                if not re.search(re.escape(flag) + r"\b", usage):
                    print("FAIL: %s passes %s, which %s does not take" %
                          (os.path.basename(env_file), flag, prog))
                    failures += 1
        print("%s: %s taken by %s" % (os.path.basename(env_file), " ".join(flags), ", ".join(programs)))
    if failures:
        sys.exit(1)
    print("PASS")


if __name__ == "__main__":
    main()
