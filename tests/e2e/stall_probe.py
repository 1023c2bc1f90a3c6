#!/usr/bin/env python3
"""Stalls of the machine itself, for telling them apart from deadline misses
of smcpc in the realtime end-to-end test.

usage: stall_probe.py SECONDS OUT_FILE CPU

Pinned to CPU, sleeps 1 ms at a time for at most SECONDS and writes one line per wake-up
that came more than 2 ms late: "<unix time of the wake-up> <ms late>". Run
at a realtime priority above every process of the run (chrt -f), a late
wake-up is a stall of the whole machine (this virtual CPU not scheduled by the
host, the kernel busy), which no process of the run can cause or avoid. One
probe per CPU: a virtual CPU can stall while the other runs on. The first
line says which scheduling policy the probe got: "policy fifo" or "policy
other".
"""
import os
import sys
import time

seconds, out_path, cpu = float(sys.argv[1]), sys.argv[2], int(sys.argv[3])
os.sched_setaffinity(0, {cpu})
policy = "fifo" if os.sched_getscheduler(0) == os.SCHED_FIFO else "other"
with open(out_path, "w") as out:
    out.write(f"policy {policy}\n")
    out.flush()
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        before = time.monotonic()
        time.sleep(0.001)
        late_ms = (time.monotonic() - before - 0.001) * 1e3
        if late_ms > 2.0:
            out.write(f"{time.time():.4f} {late_ms:.2f}\n")
            out.flush()
