#!/usr/bin/env bash
# A lockstep SIL run over the loopback transport (sftc-plant and sftc-ecu in their own processes)
# writes bus.log; `sftc-replay resim` must reproduce every VALVE_CMD and ECU_STATUS bit for bit,
# from our log and from python-can's rewrites of it (.log via can.Logger, .asc via ASCWriter), and
# `decode` must agree with an independent Python decoder and be the same for all three files.
# Usage: resim_lockstep.sh SFTC_SIL SFTC_REPLAY PYTHON3 WORKDIR SCENARIO
set -euo pipefail
sil=$1 replay=$2 python=$3 work=$4 scenario=$5
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
port=$((20000 + ($$ % 1000) * 8))  # a range the other bus tests of this run do not use
"$sil" run --scenario "$scenario" --controller apid-smc --seed 2 --duration 3 --bus "udp:$port" \
  --out "$work/run" >"$work/run.out" 2>&1 || { cat "$work/run.out"; exit 1; }
log=$work/run/bus.log
check() {  # LOG: resim must be bit-identical and exit 0
  "$replay" resim "$1" --scenario "$scenario" --json "$1.resim.json" >"$1.resim.txt" || { cat "$1.resim.txt"; exit 1; }
  grep -q '^result: bit-identical (3301 of 3301 frames byte-equal)$' "$1.resim.txt" || { cat "$1.resim.txt"; exit 1; }
  echo "$(basename "$1"): $(grep '^result' "$1.resim.txt"); $(grep '^speed' "$1.resim.txt")"
}
check "$log"
# python-can rewrites the log; exit 77 (skip) when python-can is not installed.
"$python" "$here/python_can_rewrite.py" "$log" "$work/pycan.log" "$work/pycan.asc"
check "$work/pycan.log"
check "$work/pycan.asc"
for f in "$log" "$work/pycan.log" "$work/pycan.asc"; do
  "$replay" decode "$f" --format long --out "$f.long.csv" 2>/dev/null
  "$replay" decode "$f" --out "$f.wide.csv" 2>/dev/null
done
"$python" "$here/check_decode.py" "$log" "$log.long.csv"
cmp "$log.long.csv" "$work/pycan.log.long.csv"
cmp "$log.long.csv" "$work/pycan.asc.long.csv"
cmp "$log.wide.csv" "$work/pycan.asc.wide.csv"
echo "resim $scenario: bit-identical from bus.log, python-can .log and .asc; decode agrees with the Python decoder"
