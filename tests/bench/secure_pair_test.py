#!/usr/bin/env python3
"""DDS Security between two processes through the smcpc bus: a security
directory for a ping and a pong identity (transport_pingpong
--make-security), then 200 chained round trips, both ends authenticated,
access-controlled and encrypted. Every loop is bounded; both processes are
gone when it ends.

usage: secure_pair_test.py PINGPONG WORK_DIR PING_VENDOR PONG_VENDOR DOMAIN"""
import os
import re
import shutil
import subprocess
import sys

PINGPONG, WORK, PING, PONG, DOMAIN = sys.argv[1:6]


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    sec = os.path.join(WORK, "security")
    subprocess.run([PINGPONG, "--domain", DOMAIN, "--make-security", sec], check=True, timeout=60)
    pong = subprocess.Popen([PINGPONG, "--vendor", PONG, "--domain", DOMAIN, "--role", "pong",
                             "--seconds", "60", "--security", sec],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        ping = subprocess.run([PINGPONG, "--vendor", PING, "--domain", DOMAIN, "--role", "ping",
                               "--mode", "rtt", "--count", "200", "--security", sec],
                              capture_output=True, text=True, timeout=120)
    finally:
        pong.kill()
        pong.wait()
    print(ping.stdout, ping.stderr[-2000:])
    m = re.search(r"samples=(\d+)", ping.stdout)
    if ping.returncode != 0 or not m or int(m.group(1)) != 200:
        print(f"FAIL: secure {PING} -> {PONG}: exit {ping.returncode}")
        sys.exit(1)
    print(f"PASS: 200 secure round trips {PING} -> {PONG}")


main()
