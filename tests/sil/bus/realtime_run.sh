#!/usr/bin/env bash
# Real-time mode end to end on the loopback transport: plant and ECU on the wall clock for 1 s
# must finish, write a full trace and the timing reports, and keep the body controlled. Timing
# figures are benchmarks (tools/bench-realtime.sh), not asserted here: these machines are shared.
# Usage: realtime_run.sh SFTC_SIL PYTHON3 WORKDIR
set -euo pipefail
sil=$1 python=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
port=$((42000 + ($$ % 1000) * 8))
"$sil" run --scenario nominal --controller apid-smc --duration 1 --bus "udp:$port" --mode realtime \
  --out "$work/rt" >"$work/out.txt" 2>"$work/err.txt" || { cat "$work/err.txt"; exit 1; }
"$python" - "$work/rt" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = list(csv.reader(open(f"{d}/trace.csv")))
assert len(rows) - 1 == 1001, f"trace rows {len(rows) - 1}, expected 1001 (0..1 s at 1 ms)"
ecu = json.load(open(f"{d}/ecu_timing.json"))
# Every deadline of the 1 s is accounted for: run, or reported missed (timing itself is a benchmark).
slots = ecu["cycles"] + ecu["missed_deadlines"]
assert slots >= 990, f"ECU ran {ecu['cycles']} cycles and missed {ecu['missed_deadlines']} in 1 s at 1 kHz"
assert ecu["cycles"] >= 500, f"ECU ran only {ecu['cycles']} cycles in 1 s at 1 kHz"
assert ecu["stale_cycles"] <= 0.2 * ecu["cycles"], f"{ecu['stale_cycles']} cycles without a fresh frame"
lat = json.load(open(f"{d}/bus_latency.json"))["sensor_to_command_us"]
assert lat["n"] >= 900, f"only {lat['n']} sensor->command pairs on the bus"
m = json.load(open(f"{d}/metrics.json"))
ratio = m["metrics"]["heave"]["rms"] / m["passive"]["heave"]["rms"]
assert ratio < 0.5, f"heave RMS ratio {ratio:.3f}: the real-time loop does not control the body"
print(f"realtime: {ecu['cycles']} cycles, latency p50 {lat['p50']} us, heave ratio {ratio:.3f}")
PY
