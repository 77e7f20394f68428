#!/usr/bin/env python3
"""The ride table of README "Metrics": passive (locked struts), conventional, smc and apid-smc on
every built-in road scenario, from one `sftc-sil campaign` (three road seeds for the ISO roads).

    tools/ride-table.py [--sil build/default/bin/sftc-sil] [--out out/ride-table] [--jobs 2]
                        [--no-run]   # only re-read an existing campaign folder

Prints a markdown table: per road and controller, the median over the road seeds of Wk RMS at the CG
and at the seat, VDV at the seat, the worst corner's dynamic tyre load rms / peak / lift-off
fraction, the worst corner's travel rms / peak, the bump-stop contacts (all corners), the hydraulic
power mean / peak, each as value (ratio to the conventional car, same road and seed). Every value
is read from the runs' metrics.json ("ride" block); nothing is recomputed here.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONTROLLERS = ("passive", "conventional", "smc", "apid-smc")
LABEL = {"passive": "locked (paper's passive)", "conventional": "conventional"}
# (metrics.json key, column, scale, format)
COLS = (("wk_rms_cg_mps2", "Wk CG m/s²", 1, "%.3g"), ("wk_rms_seat_mps2", "Wk seat m/s²", 1, "%.3g"),
        ("vdv_seat_m_s175", "VDV seat m/s^1.75", 1, "%.3g"), ("dtl_rms_max", "DTL rms", 1, "%.3g"),
        ("dtl_peak_max", "DTL peak", 1, "%.3g"), ("lift_off_fraction_max", "lift-off", 1, "%.3g"),
        ("travel_rms_max_m", "travel rms mm", 1e3, "%.3g"), ("travel_peak_max_m", "travel peak mm", 1e3, "%.3g"),
        ("bump_stop_contacts_total", "contacts", 1, "%.0f"), ("power_mean_w", "P mean kW", 1e-3, "%.3g"),
        ("power_peak_w", "P peak kW", 1e-3, "%.3g"))


def road_names(sil):
    out = subprocess.run([sil, "run", "--help"], capture_output=True, text=True).stdout
    text = " ".join(out.split())
    part = text.split("road scenarios:", 1)[1].split(".", 1)[0]
    return part.split()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sil", default=os.path.join(ROOT, "build/default/bin/sftc-sil"))
    ap.add_argument("--out", default="out/ride-table")
    ap.add_argument("--jobs", default="2")
    ap.add_argument("--no-run", action="store_true")
    a = ap.parse_args()
    roads = road_names(a.sil)
    if not a.no_run:
        cmd = [a.sil, "campaign", "--out", a.out, "--jobs", a.jobs, "--no-plots",
               "--scenarios", ",".join(roads), "--controllers", ",".join(CONTROLLERS)]
        print("$ " + " ".join(cmd), file=sys.stderr)
        rc = subprocess.run(cmd).returncode
        if rc not in (0, 1):
            return rc
    head = "| road | car |" + "".join(f" {c[1]} |" for c in COLS)
    print(head)
    print("|---|---|" + "---|" * len(COLS))
    for road in roads:
        for ctrl in CONTROLLERS:
            sdir = os.path.join(a.out, "runs", ctrl, road)
            if not os.path.isdir(sdir):
                continue
            metas = []
            for seed in sorted(os.listdir(sdir)):
                with open(os.path.join(sdir, seed, "metrics.json")) as f:
                    metas.append(json.load(f))
            cells = []
            for key, _, scale, fmt in COLS:
                v = statistics.median(m["ride"]["criteria"][key] for m in metas)
                q = [m["ride"]["ratio_to_conventional"][key] for m in metas]
                q = [x for x in q if x is not None]
                cell = fmt % (v * scale)
                if ctrl != "conventional" and q and key not in ("bump_stop_contacts_total", "lift_off_fraction_max"):
                    cell += " (%.2f)" % statistics.median(q)
                cells.append(cell)
            print(f"| {road} | {LABEL.get(ctrl, ctrl)} |" + "".join(f" {c} |" for c in cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
