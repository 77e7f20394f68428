#!/usr/bin/env bash
# Benchmark of the real-time mode on the loopback transport (issue 3's goals): runs
# `sftc-sil run --mode realtime` for 60 s (default) and prints the control-period jitter (ECU wake
# lateness against its absolute deadlines), the sensor-frame -> command-frame latency as the bus
# recorder saw it, and the deadlines missed by either process.
#   tools/bench-realtime.sh [--duration S] [--port P] [--build DIR]   (exit 1 if a goal is missed)
set -euo pipefail
duration=60 port=47600 build=build/default
while [ $# -gt 0 ]; do
  case $1 in
    --duration) duration=$2; shift 2;;
    --port) port=$2; shift 2;;
    --build) build=$2; shift 2;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0;;
    *) echo "bench-realtime: unknown argument '$1' (see --help)" >&2; exit 2;;
  esac
done
cd "$(dirname "$0")/.."
out=$(mktemp -d)
echo "bench-realtime: ${duration} s of nominal in real time on udp:$port ..." >&2
"$build/bin/sftc-sil" run --scenario nominal --controller apid-smc --duration "$duration" \
  --bus "udp:$port" --mode realtime --out "$out" >/dev/null 2>"$out/stderr.txt" || { cat "$out/stderr.txt" >&2; exit 1; }
grep -E "not fully permitted" "$out/stderr.txt" >&2 || true
/usr/bin/python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
ecu = json.load(open(f"{d}/ecu_timing.json"))
plant = json.load(open(f"{d}/plant_timing.json"))
lat = json.load(open(f"{d}/bus_latency.json"))["sensor_to_command_us"]
w, p = ecu["wake_lateness_us"], ecu["period_us"]
missed = ecu["missed_deadlines"] + plant["missed_deadlines"]
rows = [
    ("ECU wake lateness (jitter) p50 / p99 / max [us]", f"{w['p50']:.1f} / {w['p99']:.1f} / {w['max']:.1f}", w["p99"] < 100),
    ("ECU period p50 / p99 / max [us]", f"{p['p50']:.1f} / {p['p99']:.1f} / {p['max']:.1f}", None),
    ("plant wake lateness p50 / p99 / max [us]", f"{plant['wake_lateness_us']['p50']:.1f} / {plant['wake_lateness_us']['p99']:.1f} / {plant['wake_lateness_us']['max']:.1f}", None),
    ("sensor -> command latency p50 / p99 / max [us]", f"{lat['p50']:.0f} / {lat['p99']:.0f} / {lat['max']:.0f}", lat["p99"] < 300),
    ("missed deadlines ECU + plant", f"{ecu['missed_deadlines']} + {plant['missed_deadlines']} over {ecu['cycles']} cycles", missed == 0),
    ("ECU cycles without a fresh sensor frame", f"{ecu['stale_cycles']}", None),
]
ok = True
for name, value, goal in rows:
    mark = "" if goal is None else ("  pass" if goal else "  MISS")
    ok = ok and goal is not False
    print(f"{name:50s} {value}{mark}")
sys.exit(0 if ok else 1)
PY
