#!/usr/bin/env python3
"""Small ULog seeds for fuzz_ulog from PX4's sample logs (scripts/fuzz.sh).

Each seed is a valid ULog file of a few KB cut from one sample: its header, its
flag bits, the formats and subscriptions of the topics the PX4 mapping reads
(px4_flight_log.hpp) and their first rows, and one of each other message type
the sample has (logged strings, sync, dropouts). The whole samples (0.5-4 MB)
are too large for libFuzzer's inputs.
Usage: make_ulog_seeds.py OUT_DIR SAMPLE.ulg...
"""
import os
import struct
import sys

TOPICS = {b"vehicle_local_position", b"vehicle_local_position_setpoint",
          b"trajectory_setpoint", b"vehicle_land_detected"}


def seed(data):
    out = bytearray(data[:16])
    pos, ids, rows, others = 16, set(), {}, set()
    while pos + 3 <= len(data):
        size, kind = struct.unpack("<HB", data[pos:pos + 3])
        msg = data[pos:pos + 3 + size]
        body = msg[3:]
        kind = chr(kind)
        if kind == "B":
            out += msg
        elif kind == "F" and body.split(b":", 1)[0] in TOPICS:
            out += msg
        elif kind == "A" and body[3:] in TOPICS:
            ids.add(struct.unpack("<H", body[1:3])[0])
            out += msg
        elif kind == "D" and len(body) >= 2:
            mid = struct.unpack("<H", body[:2])[0]
            if mid in ids and rows.get(mid, 0) < 12:
                rows[mid] = rows.get(mid, 0) + 1
                out += msg
        elif kind in "LCSO" and kind not in others:
            others.add(kind)
            out += msg
        pos += 3 + size
    return bytes(out)


def main():
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    for path in sys.argv[2:]:
        with open(path, "rb") as f:
            data = f.read()
        name = os.path.splitext(os.path.basename(path))[0]
        with open(os.path.join(out_dir, name + "-small.ulg"), "wb") as f:
            f.write(seed(data))
        with open(os.path.join(out_dir, name + "-head.ulg"), "wb") as f:
            f.write(data[:8192])


if __name__ == "__main__":
    main()
