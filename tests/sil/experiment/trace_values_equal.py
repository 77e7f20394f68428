#!/usr/bin/env python3
"""Exit 0 when two trace.csv files hold the same doubles bit for bit (same header, same rows).

The number format of trace.csv changed from %.17g to the shortest round-trip decimal; both read
back to the same doubles, so traces are compared as values: Python's float() rounds correctly,
and struct.pack keeps -0 apart from 0 and a NaN's sign.
Usage: trace_values_equal.py A B
"""
import struct
import sys


def bits(text):
    return struct.pack("<d", float(text))


def main(a_path, b_path):
    with open(a_path) as a, open(b_path) as b:
        for number, (la, lb) in enumerate(zip(a, b), start=1):
            if number == 1:
                if la != lb:
                    sys.exit(f"{a_path}:1: header differs from {b_path}")
                continue
            ca, cb = la.rstrip("\n").split(","), lb.rstrip("\n").split(",")
            if len(ca) != len(cb) or any(bits(x) != bits(y) for x, y in zip(ca, cb)):
                sys.exit(f"{a_path}:{number}: values differ from {b_path}:{number}")
        if a.readline() or b.readline():
            sys.exit(f"{a_path} and {b_path} differ in length")


if __name__ == "__main__":
    main(*sys.argv[1:3])
