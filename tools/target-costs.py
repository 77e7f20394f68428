#!/usr/bin/env python3
"""Costs of the firmware on a Cortex-M target (issue 4 item 4), printed and written to costs.json.

Runs the golden-vector image under qemu-system-arm -icount shift=0 (one instruction = 1 ns of
virtual time, read with SysTick by tests/target/instruction_probe.hpp) and reads the ELF sizes:
  flash_bytes   text + data (incl. the vector table) of the ECU image (--image-elf)
  ram_bytes     data + bss of the ECU image, without the reserved stack
  stack_bytes   deepest stack of Controller::step() over the run (stack painting)
  step_instructions_min/median/max   per control period over the golden run
  parts         the same for each part of the step (dead-corner reference, SMC, allocation,
                differentiators, APID, rho-hat estimator) and what is left (glue)
--check-goals fails (exit 1) unless max step <= 15000 instructions, flash <= 64 KiB,
RAM <= 16 KiB and stack <= 4 KiB (the issue's goals for the M4).

Usage: target-costs --golden-elf G.elf --golden G.bin --image-elf ECU.elf --out costs.json
                    [--qemu qemu-system-arm] [--machine mps2-an386] [--size arm-none-eabi-size]
                    [--target NAME] [--check-goals]
Exit: 0 ok, 1 a goal missed or the golden run failed, 2 bad input.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

PARTS = ["reference", "smc", "allocation", "differentiators", "apid", "effectiveness"]
GOALS = {"step_instructions_max": 15000, "flash_bytes": 64 * 1024, "ram_bytes": 16 * 1024,
         "stack_bytes": 4 * 1024}


def fail(msg, code=2):
    print(f"target-costs: {msg}", file=sys.stderr)
    sys.exit(code)


def sections(size_tool, elf):
    try:
        out = subprocess.run([size_tool, "-A", elf], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        fail(f"{elf}: {size_tool} -A failed: {e}")
    sec = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            sec[parts[0]] = int(parts[1])
    return sec


def footprint(size_tool, elf):
    s = sections(size_tool, elf)
    flash = s.get(".isr_vector", 0) + s.get(".text", 0) + s.get(".data", 0)
    ram = s.get(".data", 0) + s.get(".bss", 0)
    return {"elf": os.path.basename(elf), "flash_bytes": flash, "ram_bytes": ram,
            "text": s.get(".text", 0) + s.get(".isr_vector", 0), "data": s.get(".data", 0),
            "bss": s.get(".bss", 0), "reserved_stack": s.get(".stack", 0)}


def stats(values):
    return {"min": min(values), "median": statistics.median_low(values), "max": max(values),
            "mean": round(statistics.fmean(values), 1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Exit status: 0 ok, 1 goal missed or golden run failed, 2 bad input.")
    ap.add_argument("--golden-elf", required=True, help="tests/target golden-vector image")
    ap.add_argument("--golden", required=True, help="golden-vector file (sftc-golden-vectors)")
    ap.add_argument("--golden-scalar", required=True,
                    help="its scalar reference (sftc-golden-replay)")
    ap.add_argument("--image-elf", required=True, help="the ECU image whose flash/RAM is reported")
    ap.add_argument("--out", required=True, help="costs.json to write")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", default="mps2-an386")
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--target", default="cortex-m4f")
    ap.add_argument("--check-goals", action="store_true", help="fail unless the issue's goals hold")
    args = ap.parse_args()
    for path in (args.golden_elf, args.golden, args.golden_scalar, args.image_elf):
        if not os.path.isfile(path):
            fail(f"{path}: no such file")

    cmd = [args.qemu, "-M", args.machine, "-nographic", "-monitor", "none",
           "-icount", "shift=0,sleep=off", "-semihosting-config",
           f"enable=on,target=native,arg=golden,arg=--per-step,arg={os.path.abspath(args.golden)},"
           f"arg={os.path.abspath(args.golden_scalar)}",
           "-kernel", args.golden_elf]
    try:
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired) as e:
        fail(f"{args.qemu}: {e}", 1)
    steps, parts, stack, probe, match, shadow = [], {p: [] for p in PARTS}, [], None, {}, None
    law = "?"
    result = None
    for line in (run.stdout + run.stderr).splitlines():  # semihosting writes to stderr
        f = line.split()
        if not f:
            continue
        if f[0] == "S" and len(f) == 10:
            steps.append(int(f[2]))
            for name, v in zip(PARTS, f[3:9]):
                parts[name].append(int(v))
            stack.append(int(f[9]))
        elif f[0] == "PROBE":
            probe = int(f[2])
        elif f[0] == "MATCH" and len(f) > 2:
            match[f"vs_{f[1]}"] = {f[i]: (float(f[i + 1]) if "." in f[i + 1] else int(f[i + 1]))
                                   for i in range(2, len(f) - 1, 2)}
        elif f[0] == "SHADOW":
            shadow = None if f[1] == "skipped" else int(f[2]) == int(f[4])
        elif f[0] == "GOLDEN" and "law" in f:
            law = {"0": "paper", "1": "ride"}.get(f[f.index("law") + 1], "?")
        elif f[0] == "RESULT":
            result = line
    if not steps or result is None:
        fail(f"the golden run printed no per-step costs (exit {run.returncode}):\n"
             f"{run.stdout[-2000:]}{run.stderr[-2000:]}", 1)
    if probe is None or abs(probe - 1000) > 4:
        fail(f"probe self-check: 1000 nops read {probe} instructions (is qemu in -icount shift=0?)", 1)

    glue = [s - sum(parts[p][i] for p in PARTS) for i, s in enumerate(steps)]
    step = stats(steps)
    image = footprint(args.size, args.image_elf)
    costs = {
        "target": args.target,
        "law": law,
        "machine": args.machine,
        "flash_bytes": image["flash_bytes"],
        "ram_bytes": image["ram_bytes"],
        "stack_bytes": max(stack),
        "step_instructions_min": step["min"],
        "step_instructions_median": step["median"],
        "step_instructions_max": step["max"],
        "step_instructions_mean": step["mean"],
        "periods": len(steps),
        "parts": {p: stats(parts[p]) for p in PARTS},
        "parts_glue": stats(glue),
        "images": {"ecu": image, "golden_test": footprint(args.size, args.golden_elf)},
        "golden_match": match,
        "golden_tolerance_vs_host_m": 5e-6,
        "parts_shadow_bitexact": shadow,
        "golden_result": result,
        "method": "qemu-system-arm -icount shift=0; SysTick at 25 MHz (40 instructions per count), "
                  "edge-aligned probe, +-4 instructions per reading; stack by painting",
    }
    with open(args.out, "w", encoding="utf-8") as fh:
        json.dump(costs, fh, indent=2)
        fh.write("\n")

    print(f"target-costs: {args.target} on {args.machine}, {len(steps)} periods of the golden run"
          f" ({law} law)")
    print(f"  flash {image['flash_bytes']} B (text {image['text']} + data {image['data']}), "
          f"static RAM {image['ram_bytes']} B (data + bss), step() stack {max(stack)} B")
    print(f"  step() instructions: min {step['min']}  median {step['median']}  max {step['max']}"
          f"  mean {step['mean']}")
    for p in PARTS + ["glue"]:
        s = costs["parts"][p] if p != "glue" else costs["parts_glue"]
        share = 100.0 * s["mean"] / step["mean"]
        print(f"    {p:<16} min {s['min']:>6}  median {s['median']:>6}  max {s['max']:>6}  "
              f"({share:4.1f} % of the mean)")
    for name, m in match.items():
        print(f"  golden {name}: spool bit-exact {m.get('spool_bitexact')}/{m.get('records')}, "
              f"within 1 um {m.get('spool_within_1um')}, max |du| {m.get('max_spool_abs_m')} m")
    print("  parts: " + ("not timed (a ride-law run: the parts copy the paper law's step)"
                         if shadow is None else f"shadow step bit-exact with step(): {shadow}"))
    print(f"  golden: {result}")
    print(f"  -> {args.out}")

    missed = []
    if args.check_goals:
        for key, limit in GOALS.items():
            if costs[key] > limit:
                missed.append(f"{key} = {costs[key]} > {limit}")
    if run.returncode != 0 or "PASS" not in result:
        missed.append("the golden-vector run failed")
    for m in missed:
        print(f"target-costs: goal missed: {m}", file=sys.stderr)
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
