#!/usr/bin/python3
"""Process-level transport tests: real DDS between two processes.

    process_test.py PROBE pair PUB_VENDOR SUB_VENDOR DOMAIN [COUNT]
    process_test.py PROBE signal VENDOR DOMAIN

`pair` runs a publisher and a subscriber process (vendors may differ: the
mixed-vendor tests) and requires both to succeed. `signal` sends SIGTERM to a
waiting subscriber and requires a clean stop within 5 s. Both require that no
new /dev/shm/fastrtps_* or fast_datasharing_* file is left behind.
"""
import glob
import signal
import subprocess
import sys
import time


def shm_files():
    return set(glob.glob("/dev/shm/fastrtps_*") + glob.glob("/dev/shm/fast_datasharing_*"))


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run_pair(probe, pub, sub, domain, count):
    common = ["--domain", domain, "--count", count, "--timeout", "40"]
    s = subprocess.Popen([probe, "--vendor", sub, "--role", "sub", *common],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    p = subprocess.Popen([probe, "--vendor", pub, "--role", "pub", *common],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        out_p, _ = p.communicate(timeout=90)
        out_s, _ = s.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        s.kill()
        fail("a probe did not finish in time")
    print(f"publisher ({pub}) exit {p.returncode}:\n{out_p}")
    print(f"subscriber ({sub}) exit {s.returncode}:\n{out_s}")
    if p.returncode != 0 or s.returncode != 0:
        fail(f"{pub} -> {sub}: publisher exit {p.returncode}, subscriber exit {s.returncode}")


def run_signal(probe, vendor, domain):
    s = subprocess.Popen([probe, "--vendor", vendor, "--role", "sub", "--domain", domain,
                          "--count", "10", "--timeout", "60"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(1.0)  # the participant is up and waiting for data
    start = time.monotonic()
    s.send_signal(signal.SIGTERM)
    try:
        out, _ = s.communicate(timeout=5)
    except subprocess.TimeoutExpired:
        s.kill()
        fail("the subscriber did not stop within 5 s of SIGTERM")
    print(f"stopped in {time.monotonic() - start:.3f} s, exit {s.returncode}:\n{out}")
    if s.returncode != 4:
        fail(f"expected exit 4 (stopped cleanly by a signal), got {s.returncode}")


def main():
    probe, mode = sys.argv[1], sys.argv[2]
    before = shm_files()
    if mode == "pair":
        run_pair(probe, sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6] if len(sys.argv) > 6 else "300")
    elif mode == "signal":
        run_signal(probe, sys.argv[3], sys.argv[4])
    else:
        fail("unknown mode " + mode)
    left = shm_files() - before
    if left:
        fail("shared-memory files left behind: " + ", ".join(sorted(left)))
    print("PASS")


if __name__ == "__main__":
    main()
