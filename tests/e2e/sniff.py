#!/usr/bin/env python3
"""Counts the IPv4 UDP datagrams seen on one interface for a while, as a
capture would (AF_PACKET: every packet, both directions), and prints them as
JSON: {"udp": [[source, destination, source port, destination port, count], ...]}.

usage: sniff.py INTERFACE SECONDS   (root; it stops on SIGTERM, or by itself
after SECONDS, and prints what it saw)"""
import json
import signal
import socket
import struct
import sys
import time

ETH_P_ALL = 0x0003


def main():
    iface, seconds = sys.argv[1], float(sys.argv[2])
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
    print(json.dumps({"udp": [list(k) + [n] for k, n in sorted(counts.items())]}), flush=True)


main()
