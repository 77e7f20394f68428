#!/usr/bin/env python3
"""Read a SIL bus.log with python-can's candump reader (a third-party parser) and check its frames:
per control cycle one SENSORS (0x100), SYNC (0x040) and VALVE_CMD (0x110), every 10th an
ECU_STATUS (0x300); all CAN FD; with --monotonic, the times never go back (a udp bus.log, which
the recorder writes in send order; candump's and SocketCAN's receive times need not be).
Exit 0 ok, 1 mismatch, 77 when python-can is not installed."""
import argparse
import sys

try:
    import can
except ImportError:
    print("SKIP: python3-can is not installed (apt-get install -y python3-can)")
    sys.exit(77)

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("log")
parser.add_argument("--expect-cycles", type=int, required=True)
parser.add_argument("--monotonic", action="store_true", help="fail if a frame's time goes back")
args = parser.parse_args()

counts = {}
last_t = None
for msg in can.CanutilsLogReader(args.log):
    if not msg.is_fd:
        print(f"{args.log}: frame {msg.arbitration_id:#x} is not CAN FD")
        sys.exit(1)
    if args.monotonic and last_t is not None and msg.timestamp < last_t:
        print(f"{args.log}: frame {msg.arbitration_id:#x} at {msg.timestamp:.6f} s after one at {last_t:.6f} s")
        sys.exit(1)
    last_t = msg.timestamp
    counts[msg.arbitration_id] = counts.get(msg.arbitration_id, 0) + 1
n = args.expect_cycles
expected = {0x100: n, 0x040: n, 0x110: n, 0x300: n // 10}
if counts != expected:
    print(f"{args.log}: frame counts {counts}, expected {expected}")
    sys.exit(1)
print(f"{args.log}: {sum(counts.values())} frames, as expected")
