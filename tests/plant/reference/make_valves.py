#!/usr/bin/env python3
"""Write a deterministic valve-command CSV (header t,u_fr,u_fl,u_rr,u_rl, spool
commands in m) for cross-checking plants with plant_reference.py.

One row per ms. Each corner gets a different mix of steps and sines, positive
and negative, so that all four valves, both flow directions and both signs of
x_v are exercised:
  fr: steps  +0.3 mm (t>=0.05), -0.5 mm (t>=0.30), 0 (t>=0.55), then 0.2 mm sine 7 Hz
  fl: 0.4 mm sine 3 Hz + 0.1 mm sine 23 Hz
  rr: -0.3 mm step (t>=0.10), then +0.3 mm at t>=0.45, plus 0.15 mm sine 11 Hz after 0.6 s
  rl: +-0.25 mm square wave 4 Hz starting at t=0.2
--scale multiplies every amplitude (default 1: with the road, peak |P| already exceeds
P_s, so the reverse-flow branch of the pressure law is exercised).
"""
import argparse
import math
import sys

MM = 1e-3


def commands(t):
    """Spool commands (u_fr, u_fl, u_rr, u_rl) in m at time t, before scaling."""
    two_pi = 2.0 * math.pi
    # fr: steps, then a sine
    if t < 0.05:
        fr = 0.0
    elif t < 0.30:
        fr = 0.3 * MM
    elif t < 0.55:
        fr = -0.5 * MM
    elif t < 0.70:
        fr = 0.0
    else:
        fr = 0.2 * MM * math.sin(two_pi * 7.0 * (t - 0.70))
    # fl: two sines
    fl = 0.4 * MM * math.sin(two_pi * 3.0 * t) + 0.1 * MM * math.sin(two_pi * 23.0 * t)
    # rr: negative step, positive step, sine on top
    rr = 0.0 if t < 0.10 else (-0.3 * MM if t < 0.45 else 0.3 * MM)
    if t >= 0.60:
        rr += 0.15 * MM * math.sin(two_pi * 11.0 * (t - 0.60))
    # rl: square wave (+ first), period 0.25 s
    if t < 0.2:
        rl = 0.0
    else:
        rl = 0.25 * MM if math.floor((t - 0.2) * 8.0) % 2 == 0 else -0.25 * MM
    return fr, fl, rr, rl


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="valves.csv", help="output CSV (default valves.csv)")
    ap.add_argument("--duration", type=float, default=1.0, help="s (default 1.0)")
    ap.add_argument("--scale", type=float, default=1.0, help="amplitude factor (default 1)")
    args = ap.parse_args(argv)
    n = int(round(args.duration * 1000.0))
    with open(args.out, "w") as fh:
        fh.write("t,u_fr,u_fl,u_rr,u_rl\n")
        for j in range(n + 1):
            t = j / 1000.0
            u = [args.scale * v for v in commands(t)]
            fh.write(repr(t) + "," + ",".join("%.17g" % v for v in u) + "\n")
    print("wrote %s (%d rows)" % (args.out, n + 1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
