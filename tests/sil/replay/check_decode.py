#!/usr/bin/env python3
"""An independent decoder for `sftc-replay decode --format long`: reads the log with python-can,
parses the DBC with tests/firmware/protocol/dbc_reader.py, extracts every signal (Intel and Motorola) and
compares with the CSV row by row: same t (seconds since the first frame, 6 decimals), id, message,
signal names and exactly the same value (raw * scale + offset in double).
Exit 0 equal, 1 different, 77 python-can missing.
Usage: check_decode.py LOG CSV [--dbc FILE]"""
import argparse
import csv
import os
import sys

try:
    import can
except ImportError:
    print("SKIP: python3-can is not installed (apt-get install -y python3-can)")
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "firmware", "protocol"))
import dbc_reader  # noqa: E402


def raw_value(signal, data):
    length, start = signal["length"], signal["start_bit"]
    raw = 0
    if signal["byte_order"] == "little_endian":
        for i in range(length):
            pos = start + i
            raw |= ((data[pos // 8] >> (pos % 8)) & 1) << i
    else:
        pos = start
        for _ in range(length):
            raw = (raw << 1) | ((data[pos // 8] >> (pos % 8)) & 1)
            pos = pos + 15 if pos % 8 == 0 else pos - 1
    if signal["signed"] and raw & (1 << (length - 1)):
        raw -= 1 << length
    return raw


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("log")
    parser.add_argument("csv")
    parser.add_argument("--dbc", default=os.path.join(HERE, "..", "..", "..", "sil", "protocol", "suspension.dbc"))
    args = parser.parse_args()
    with open(args.dbc, encoding="utf-8") as handle:
        database = dbc_reader.parse(handle.read())
    by_id = {(m["id"], m["extended"]): m for m in database["messages"]}
    expected = []
    first = None
    for msg in can.LogReader(args.log):
        if first is None:
            first = msg.timestamp
        if msg.is_error_frame or msg.is_remote_frame:
            continue
        m = by_id.get((msg.arbitration_id, msg.is_extended_id))
        if m is None or len(msg.data) < m["length"]:
            continue
        t = f"{round((msg.timestamp - first) * 1e6) / 1e6:.6f}"
        ident = f"0x{msg.arbitration_id:08X}" if msg.is_extended_id else f"0x{msg.arbitration_id:03X}"
        for s in m["signals"]:
            value = raw_value(s, msg.data) * s["scale"] + s["offset"]
            expected.append((t, ident, m["name"], s["name"], value))
    with open(args.csv, newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    if rows[0] != ["t", "id", "message", "signal", "value"]:
        print(f"{args.csv}: header {rows[0]}")
        return 1
    got = rows[1:]
    if len(got) != len(expected):
        print(f"{args.csv}: {len(got)} rows, the Python decoder has {len(expected)}")
        return 1
    for number, (row, want) in enumerate(zip(got, expected), start=2):
        if tuple(row[:4]) != want[:4] or float(row[4]) != want[4]:
            print(f"{args.csv}:{number}: {row}, the Python decoder has {list(want)}")
            return 1
    print(f"{args.csv}: {len(got)} values, all equal to the Python decoder's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
