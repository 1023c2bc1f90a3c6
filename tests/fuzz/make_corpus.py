#!/usr/bin/env python3
"""Writes the seed corpus of the protocol fuzz targets (tests/fuzz/corpus).

The frames are encoded here independently of the C++ encoder, straight from
docs/protocol.md, so the corpus also cross-checks the byte layout.

    tests/fuzz/make_corpus.py           rewrite tests/fuzz/corpus/*/*.bin
    tests/fuzz/make_corpus.py --check   exit 1 if the committed corpus differs
    tests/fuzz/make_corpus.py --out D   write into D instead

Standard library only.
"""

import argparse
import math
import os
import struct
import sys
import zlib

MAGIC = b"SMDV"
VERSION = 1
VALVE, POSE, ACK, WRENCH = 1, 2, 3, 4
SIZE = {VALVE: 108, POSE: 64, ACK: 36, WRENCH: 52}
MAX_WRENCH = 1e6  # [N], [N m]: the largest |fx|, |fy|, |torque| a wrench frame carries
INT64_MIN = -(2**63)
DBL_MAX = sys.float_info.max
DENORM_MIN = 5e-324


def header(ftype, agent, sequence, step, length=None):
    """Common header, 24 bytes: magic, version, type, length, agent,
    reserved, sequence, step."""
    return MAGIC + struct.pack(
        "<BBHHHIq", VERSION, ftype, SIZE[ftype] if length is None else length, agent, 0, sequence, step
    )


def seal(body):
    """Appends the CRC-32 (zlib's, the same IEEE 802.3 CRC) of `body`."""
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)


def valve(agent=3, sequence=41, step=1200, period=0.2, fail_safe=False, on_time=None, count=None):
    on_time = list(on_time if on_time is not None else [0.0, 0.05, 0.2, 0.1, 0.0, 0.001, 0.15, 0.0])
    count = len(on_time) if count is None else count
    on_time += [0.0] * (8 - len(on_time))
    payload = struct.pack("<dBB6x8d", period, 1 if fail_safe else 0, count, *on_time)
    return seal(header(VALVE, agent, sequence, step) + payload)


def pose(agent=2, sequence=7, step=99, t=19.8, x=1.25, y=-0.5, phi=3.0, occluded=False):
    payload = struct.pack("<4dB3x", t, x, y, phi, 1 if occluded else 0)
    return seal(header(POSE, agent, sequence, step) + payload)


def wrench(agent=1, sequence=12, step=300, fx=0.25, fy=-0.125, torque=0.0375):
    return seal(header(WRENCH, agent, sequence, step) + struct.pack("<3d", fx, fy, torque))


def ack(agent=3, sequence=5, step=1200, acked_type=VALVE, acked_sequence=41):
    return seal(header(ACK, agent, sequence, step) + struct.pack("<B3xI", acked_type, acked_sequence))


def resign(frame):
    return seal(frame[:-4])


def poke(frame, at, data, sign=True):
    """`frame` with `data` written at offset `at`, re-signed unless told not to."""
    out = frame[:at] + data + frame[at + len(data):]
    return resign(out) if sign else out


def stream(config, chunks):
    """A fuzz_frame_receiver input: config byte, then [length][control][bytes].
    Config: bits 0..2 take types 1..3, bit 4 type 4 (none of them: all
    types), bit 3 also serve agent 0xFFFF."""
    out = bytes([config])
    for control, datagram in chunks:
        assert len(datagram) < 256
        out += bytes([len(datagram), control]) + datagram
    return out


STEP = 2  # control: advance the clock by 200 ms
SECOND = 10  # control: advance it by 1 s
LOG = 0x40  # control: log_pending() first
RESET = 0x80  # control: reset_sequences() first


def parse_frame_corpus():
    v = valve()
    p = pose()
    a = ack()
    w = wrench()
    # Valid frames are named "ok-...".
    return {
        "ok-valve-basic.bin": v,
        "ok-valve-fail-safe.bin": valve(fail_safe=True, on_time=[0.0] * 4),
        "ok-valve-edges.bin": valve(agent=0xFFFF, sequence=0xFFFFFFFF, step=INT64_MIN, period=10.0,
                                 on_time=[10.0, DENORM_MIN, -0.0]),
        "ok-pose-basic.bin": p,
        "ok-pose-occluded.bin": pose(x=0.0, y=0.0, phi=0.0, occluded=True),
        "ok-pose-extremes.bin": pose(agent=0, sequence=0xFFFFFFFF, step=-1, t=-DBL_MAX, x=DBL_MAX,
                                  y=-DENORM_MIN, phi=-0.0),
        "ok-ack-valve.bin": a,
        "ok-ack-pose.bin": ack(agent=2, sequence=0xFFFFFFFF, step=99, acked_type=POSE, acked_sequence=7),
        "ok-wrench-basic.bin": w,
        "ok-wrench-edges.bin": wrench(agent=0xFFFF, sequence=0xFFFFFFFF, step=INT64_MIN, fx=MAX_WRENCH,
                                   fy=-MAX_WRENCH, torque=-0.0),
        "ok-wrench-zero.bin": wrench(agent=0, sequence=0, step=0, fx=0.0, fy=0.0, torque=0.0),
        "ok-ack-wrench.bin": ack(agent=1, sequence=5, step=300, acked_type=WRENCH, acked_sequence=12),
        # Near misses, named after the FrameError they must give (checked by
        # FrameCorpus.SeedsParseAsNamed in tests/devices/protocol).
        "too_short-23-bytes.bin": v[:23],
        "bad_magic-smdw.bin": poke(v, 0, b"SMDW"),
        "bad_version-2.bin": poke(v, 4, b"\x02"),
        "bad_type-5.bin": poke(v, 5, b"\x05"),
        "bad_type-0.bin": poke(w, 5, b"\x00"),
        "bad_length-pose-truncated.bin": p[:-1],
        "bad_length-ack-extended.bin": resign(a + b"\x00"),
        "bad_length-length-field-35.bin": poke(a, 6, struct.pack("<H", 35)),
        "bad_length-valve-typed-wrench.bin": poke(v, 5, bytes([WRENCH])),
        "bad_length-wrench-truncated.bin": w[:-1],
        "bad_checksum-flipped-bit.bin": poke(v, 40, b"\x01", sign=False),
        "bad_reserved-pose-byte-57.bin": poke(p, 57, b"\x01"),
        "bad_reserved-valve-flag-bit-1.bin": poke(v, 32, b"\x02"),
        "bad_reserved-wrench-header-byte-11.bin": poke(w, 11, b"\x01"),
        "non_finite-nan-period.bin": poke(v, 24, struct.pack("<d", math.nan)),
        "non_finite-inf-phi.bin": poke(p, 48, struct.pack("<d", math.inf)),
        "non_finite-nan-torque.bin": poke(w, 40, struct.pack("<d", math.nan)),
        "out_of_range-on-time-over-period.bin": poke(v, 40, struct.pack("<d", 0.25)),
        "out_of_range-valve-count-9.bin": poke(v, 33, b"\x09"),
        "out_of_range-occluded-with-pose.bin": poke(p, 56, b"\x01"),
        "out_of_range-ack-of-ack.bin": poke(a, 24, bytes([ACK])),
        "out_of_range-ack-type-5.bin": poke(a, 24, b"\x05"),
        "out_of_range-wrench-fx-over-limit.bin": poke(w, 24, struct.pack("<d", math.nextafter(MAX_WRENCH, math.inf))),
        "out_of_range-wrench-fy-minus-1e300.bin": poke(w, 32, struct.pack("<d", -1e300)),
    }


def frame_receiver_corpus():
    bad_crc = poke(valve(agent=0, sequence=3), 50, b"\x07", sign=False)
    nan = poke(valve(agent=0, sequence=4), 24, struct.pack("<d", math.nan))
    return {
        "stream-valve-in-order.bin": stream(
            0x01, [(STEP, valve(agent=0, sequence=s, step=s)) for s in range(5)]
            + [(STEP, valve(agent=1, sequence=s, step=s)) for s in range(3)]),
        "stream-duplicates-stale.bin": stream(
            0x01, [(STEP, valve(agent=2, sequence=s)) for s in (5, 5, 6, 4, 7, 7, 6, 8)]),
        "stream-wraparound.bin": stream(
            0x02, [(STEP, pose(agent=1, sequence=s))
                   for s in (0xFFFFFFFE, 0xFFFFFFFF, 0, 1, 0xFFFFFFFF, 0x80000001, 0x80000000)]),
        "stream-mixed.bin": stream(0x08, [
            (STEP, valve(agent=0, sequence=1)),
            (STEP, pose(agent=0, sequence=1)),
            (STEP, ack(agent=0, sequence=1)),
            (STEP, valve(agent=5, sequence=1)),  # unknown agent
            (SECOND, valve(agent=0xFFFF, sequence=9)),
            (SECOND | LOG, valve(agent=0, sequence=1)),  # duplicate
            (RESET, valve(agent=0, sequence=0)),  # fresh again after the reset
            (SECOND | LOG, ack(agent=0, sequence=1)),
        ]),
        "stream-unexpected-type.bin": stream(
            0x01, [(STEP, pose(agent=0, sequence=1)), (STEP, ack(agent=0, sequence=1)),
                   (STEP, valve(agent=0, sequence=1))]),
        "stream-corrupt.bin": stream(0x03, [
            (STEP, valve(agent=0, sequence=1)),
            (STEP, bad_crc),
            (STEP, pose(agent=0)[:40]),
            (STEP, b"\xde\xad\xbe\xef" * 5),
            (SECOND, nan),
            (STEP, valve(agent=0, sequence=2)),
        ]),
        "stream-acks.bin": stream(
            0x04, [(STEP, ack(agent=3, sequence=s, acked_sequence=s + 100)) for s in (1, 1, 2, 0, 3)]),
        "stream-wrench.bin": stream(
            0x10, [(STEP, wrench(agent=a, sequence=s, step=s)) for a, s in
                   ((0, 0), (1, 0), (0, 1), (0, 1), (0, 0), (1, 1), (4, 0), (0, 0xFFFFFFFF))]
            + [(STEP, valve(agent=0, sequence=2)), (STEP, ack(agent=0, sequence=1, acked_type=WRENCH)),
               (RESET, wrench(agent=0, sequence=0))]),
        "stream-wrench-and-acks.bin": stream(
            0x1C, [(STEP, wrench(agent=2, sequence=1)), (STEP, ack(agent=2, sequence=1, acked_type=WRENCH)),
                   (STEP, wrench(agent=2, sequence=1)), (SECOND | LOG, wrench(agent=0xFFFF, sequence=9)),
                   (STEP, pose(agent=2, sequence=1))]),
    }


def corpora():
    return {"fuzz_parse_frame": parse_frame_corpus(), "fuzz_frame_receiver": frame_receiver_corpus()}


def check_sizes():
    # The layout itself, as a guard against editing this file wrongly.
    assert len(valve()) == SIZE[VALVE] and len(pose()) == SIZE[POSE] and len(ack()) == SIZE[ACK]
    assert len(wrench()) == SIZE[WRENCH]
    assert zlib.crc32(b"123456789") == 0xCBF43926


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(here, "corpus"), help="corpus root directory")
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    args = ap.parse_args()
    check_sizes()

    problems = []
    for target, files in corpora().items():
        d = os.path.join(args.out, target)
        present = set()
        if os.path.isdir(d):
            present = {f for f in os.listdir(d) if f.endswith(".bin")}
        if args.check:
            for name, data in sorted(files.items()):
                path = os.path.join(d, name)
                if name not in present:
                    problems.append(f"missing {path}")
                else:
                    with open(path, "rb") as f:
                        if f.read() != data:
                            problems.append(f"differs {path}")
            problems += [f"not generated {os.path.join(d, n)}" for n in sorted(present - set(files))]
            continue
        os.makedirs(d, exist_ok=True)
        for name in sorted(present - set(files)):
            os.remove(os.path.join(d, name))  # a seed that is no longer generated
        for name, data in sorted(files.items()):
            with open(os.path.join(d, name), "wb") as f:
                f.write(data)
        print(f"{d}: {len(files)} files")

    if problems:
        print("corpus is not what make_corpus.py writes (run it to regenerate):", file=sys.stderr)
        for p in problems:
            print("  " + p, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
