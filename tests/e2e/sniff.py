#!/usr/bin/env python3
"""Counts the IPv4 UDP datagrams seen on one interface for a while, as a
capture would (AF_PACKET: every packet, both directions), and prints them as
JSON: {"udp": [[source, destination, source port, destination port, count], ...]}.

usage: sniff.py INTERFACE SECONDS [WORD,WORD,...]   (root; it stops on SIGTERM,
or by itself after SECONDS, and prints what it saw)

With words, it also looks for each in every UDP payload, as bytes, and adds
{"payloads": N, "found": {word: datagrams containing it}} (a capture read
by eye would show them in clear)."""
import json
import signal
import socket
import struct
import sys
import time

ETH_P_ALL = 0x0003


def main():
    iface, seconds = sys.argv[1], float(sys.argv[2])
    words = [w.encode() for w in sys.argv[3].split(",")] if len(sys.argv) > 3 else []
    found = {w: 0 for w in words}
    payloads = 0
    s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
    s.bind((iface, 0))
    s.settimeout(0.2)
    counts = {}
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    print("listening", flush=True)
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not stop:
        try:
            frame = s.recv(65535)
        except socket.timeout:
            continue
        # An Ethernet header (lo has one too, of zeros), then IPv4.
        if len(frame) < 34 or struct.unpack("!H", frame[12:14])[0] != 0x0800:
            continue
        ip = frame[14:]
        if ip[9] != 17:  # not UDP
            continue
        header = (ip[0] & 0x0F) * 4
        ports = struct.unpack("!HH", ip[header:header + 4])
        key = (socket.inet_ntoa(ip[12:16]), socket.inet_ntoa(ip[16:20])) + ports
        counts[key] = counts.get(key, 0) + 1
        if words:
            payload = ip[header + 8:]
            payloads += 1
            for w in words:
                if w in payload:
                    found[w] += 1
    result = {"udp": [list(k) + [n] for k, n in sorted(counts.items())]}
    if words:
        result["payloads"] = payloads
        result["found"] = {w.decode(): n for w, n in found.items()}
    print(json.dumps(result), flush=True)


main()
