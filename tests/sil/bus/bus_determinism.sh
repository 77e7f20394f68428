#!/usr/bin/env bash
# Lockstep determinism across transports: `sftc-sil run --bus udp:PORT` (plant and ECU in their own
# processes) must write a trace.csv bit-identical to `--bus inproc` (one process, same codec), and
# both bus logs must hold the same frames. Usage: bus_determinism.sh SFTC_SIL PYTHON3 WORKDIR
set -euo pipefail
sil=$1 python=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
port=$((40000 + ($$ % 2000) * 8))  # a range no other test of this run uses
args=(run --scenario synchronous-faults --seed 2 --controller apid-smc --duration 3)
"$sil" "${args[@]}" --bus inproc --out "$work/inproc" >/dev/null
"$sil" "${args[@]}" --bus "udp:$port" --out "$work/udp" >/dev/null 2>"$work/udp.err" || { cat "$work/udp.err"; exit 1; }
cmp "$work/inproc/trace.csv" "$work/udp/trace.csv"
# Same frames in the same order (timestamps and interface names differ by transport).
diff <(cut -d' ' -f3 "$work/inproc/bus.log") <(cut -d' ' -f3 "$work/udp/bus.log")
"$python" "$(dirname "$0")/check_bus_log.py" "$work/udp/bus.log" --expect-cycles 3001 --monotonic
echo "bus determinism: trace.csv identical, $(wc -l <"$work/udp/bus.log") frames identical"
