#!/usr/bin/env python3
"""TEST FIXTURE ONLY - writes a *synthetic* campaign folder in the sftc-sil layout.

The numbers come from three decoupled 2nd-order "body modes" (heave, pitch, roll)
driven by a road bump plus roughness, with a skyhook-like extra damping that the
actuator faults scale down.  It is NOT the plant model and NOT the paper's
controllers; it only exercises plot_figures.py against the data contract
(column names, folder layout, metrics.json keys, fault/rho semantics).

    make_fake_campaign.py DIR [--sync-seeds 3] [--extra apid-smc-fa]
                              [--drop passive/nominal] [--corrupt smc/nominal]
"""
import argparse
import json
import os

import numpy as np

CORNERS = ("fr", "fl", "rr", "rl")
SCENARIOS = ("nominal", "uncertain", "fault-fr", "fault-fl", "fault-rr", "fault-rl",
             "synchronous-faults")
ZETA = {"passive": 0.2, "smc": 0.45, "apid-smc": 0.6}  # extras get 0.65
DT, A, B = 1e-3, 1.3, 0.8  # step, half wheelbase, half track [m]


def road(t, seed):
    """Road height per corner: front bump at 1.5 s (right side higher), rear 0.26 s later,
    plus a fixed multi-sine roughness of a few mm."""
    v, length, delay = 10.0, 1.0, 2 * A / 10.0
    rng = np.random.default_rng(1234 + 7 * seed)
    freqs = np.geomspace(0.3, 40, 25)
    phases = rng.uniform(0, 2 * np.pi, (4, freqs.size))
    out = {}
    for i, c in enumerate(CORNERS):
        t0 = 1.5 + (delay if c[0] == "r" else 0.0)
        h = 0.05 if c[1] == "r" else 0.035
        s = np.clip(v * (t - t0) / length, 0, 1)
        bump = 0.5 * h * (1 - np.cos(2 * np.pi * s))
        rough = (0.002 / np.sqrt(freqs) * np.sin(2 * np.pi * freqs * t[:, None] + phases[i])).sum(1)
        out[c] = bump + rough / 4
    return out


def simulate(ctrl, scen, seed, duration):
    t = np.arange(0.0, duration + DT / 2, DT)
    n = t.size
    zr = road(t, 0)
    rng = np.random.default_rng(seed)
    rho = {c: np.ones(n) for c in CORNERS}
    win = (t >= 1.0) & (t < 4.0)
    if scen.startswith("fault-"):
        rho[scen[6:]][win] = 0.4
    elif scen == "synchronous-faults":
        for c in CORNERS:
            rho[c][win] = rng.uniform(0.3, 0.8)
    adaptive = ctrl.startswith("apid-smc")
    rhohat = {c: np.ones(n) for c in CORNERS}
    if adaptive:  # first-order estimator, tau 0.15 s
        k = DT / 0.15
        for c in CORNERS:
            r, h = rho[c], rhohat[c]
            for i in range(1, n):
                h[i] = h[i - 1] + k * (r[i] - h[i - 1])
    eff = np.mean([rho[c] / (np.maximum(rhohat[c], 0.2) if adaptive else 1.0)
                   for c in CORNERS], axis=0)
    mass = 1.2 if scen == "uncertain" else 1.0
    zeta = ZETA.get(ctrl, 0.65)
    front = (zr["fr"] + zr["fl"]) / 2
    rear = (zr["rr"] + zr["rl"]) / 2
    right = (zr["fr"] + zr["rr"]) / 2
    left = (zr["fl"] + zr["rl"]) / 2
    modes = {"heave": ((front + rear) / 2, 1.1), "pitch": ((front - rear) / (2 * A), 1.4),
             "roll": ((left - right) / (2 * B), 1.7)}
    res = {}
    for name, (r, fn) in modes.items():
        wn = 2 * np.pi * fn / np.sqrt(mass)
        rd = np.gradient(r, DT)
        x = np.zeros(n); xd = np.zeros(n); xdd = np.zeros(n)
        for i in range(n - 1):  # semi-implicit Euler
            xdd[i] = (wn * wn * (r[i] - x[i]) + 2 * 0.2 * wn * (rd[i] - xd[i])
                      - 2 * (zeta - 0.2) * wn * eff[i] * xd[i])
            xd[i + 1] = xd[i] + DT * xdd[i]
            x[i + 1] = x[i] + DT * xd[i + 1]
        xdd[-1] = xdd[-2]
        res[name] = (x, xd, xdd)
    cols = {"t": t}
    us = {}
    sign = {"fr": (1, 1), "fl": (1, -1), "rr": (-1, 1), "rl": (-1, -1)}
    for j, c in enumerate(CORNERS):
        sp, sr = sign[c]
        vel = res["heave"][1] + sp * A * res["pitch"][1] - sr * B * res["roll"][1]
        u = np.zeros(n) if ctrl == "passive" else np.clip(
            -2e-3 * (zeta - 0.2) * vel / np.maximum(rhohat[c], 0.2), -5e-3, 5e-3)
        P = 2e8 * u * rho[c]
        cols[f"x{4 * j + 1}"] = zr[c] * 1.02
        cols[f"x{4 * j + 2}"] = np.gradient(zr[c], DT) * 1.02
        cols[f"x{4 * j + 3}"] = P
        cols[f"x{4 * j + 4}"] = u * rho[c]
        us[c] = u
    for k, name in enumerate(("heave", "pitch", "roll")):
        cols[f"x{17 + 2 * k}"], cols[f"x{18 + 2 * k}"] = res[name][0], res[name][1]
    for c in CORNERS:
        cols[f"u_{c}"] = us[c]
    for c in CORNERS:
        cols[f"rho_{c}"] = rho[c]
    for c in CORNERS:
        cols[f"pref_{c}"] = cols[f"x{4 * CORNERS.index(c) + 3}"] * 1.05
    for c in CORNERS:
        cols[f"rhohat_{c}"] = rhohat[c]
    for c in CORNERS:
        cols[f"zr_{c}"] = zr[c]
    cols["acc_z"], cols["acc_theta"], cols["acc_phi"] = (res[m][2] for m in ("heave", "pitch", "roll"))
    return cols, res


def metrics(res, t):
    m = {}
    for name, (x, _, xdd) in res.items():
        m[name] = {"rms": float(np.sqrt(np.mean(x ** 2))), "peak": float(np.max(np.abs(x)))}
    for name, key in (("heave", "acc_heave"), ("pitch", "acc_pitch"), ("roll", "acc_roll")):
        xdd = res[name][2]
        m[key] = {"rms": float(np.sqrt(np.mean(xdd ** 2))), "peak": float(np.max(np.abs(xdd)))}
    return m


def main():
    ap = argparse.ArgumentParser(description="TEST FIXTURE: write a synthetic sftc-sil campaign.")
    ap.add_argument("dir")
    ap.add_argument("--sync-seeds", type=int, default=3, help="seeds 1..N for synchronous-faults")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--extra", action="append", default=[], help="extra controller name(s)")
    ap.add_argument("--drop", action="append", default=[], help="CTRL/SCENARIO to leave out")
    ap.add_argument("--corrupt", action="append", default=[], help="CTRL/SCENARIO with a bad trace.csv")
    a = ap.parse_args()
    for ctrl in ["passive", "smc", "apid-smc"] + a.extra:
        for scen in SCENARIOS:
            if f"{ctrl}/{scen}" in a.drop:
                continue
            seeds = range(1, a.sync_seeds + 1) if scen == "synchronous-faults" else [0]
            for seed in seeds:
                folder = os.path.join(a.dir, "runs", ctrl, scen, f"seed-{seed}")
                os.makedirs(folder, exist_ok=True)
                cols, res = simulate(ctrl, scen, seed, a.duration)
                names = list(cols)
                with open(os.path.join(folder, "trace.csv"), "w") as f:
                    if f"{ctrl}/{scen}" in a.corrupt:
                        f.write(",".join(names) + "\n1,2,3\nnot,a,number\n")
                    else:
                        np.savetxt(f, np.column_stack([cols[k] for k in names]), delimiter=",",
                                   fmt="%.9g", header=",".join(names), comments="")
                meta = {"scenario": scen, "controller": ctrl,
                        "seed": seed if scen == "synchronous-faults" else None,
                        "tau_s": 0.15, "duration_s": a.duration, "finite": True,
                        "metrics": metrics(res, cols["t"]),
                        "recovery_s": None}
                with open(os.path.join(folder, "metrics.json"), "w") as f:
                    json.dump(meta, f, indent=1)
    print(f"synthetic campaign written to {a.dir}")


if __name__ == "__main__":
    main()
