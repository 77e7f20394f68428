#!/bin/sh
# Cross-check the C++ plant (sftc-sil plant) against the independent Python reference
# (plant_reference.py) on the same deterministic valve commands (make_valves.py).
# Usage: crosscheck.sh PYTHON SFTC_SIL OUT_DIR [--no-road]
# Exit 0 if every state column agrees to 1e-9 of its range (compare_traces.py --strict).
set -eu
if [ "$#" -lt 3 ]; then
  echo "usage: $0 PYTHON SFTC_SIL OUT_DIR [--no-road]" >&2
  exit 2
fi
python=$1
sil=$2
out=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
duration=1.0

rm -rf "$out"
mkdir -p "$out"
"$python" "$here/make_valves.py" --out "$out/valves.csv" --duration "$duration"
"$sil" plant --valves "$out/valves.csv" --duration "$duration" --out "$out/cpp" "$@"
"$python" "$here/plant_reference.py" --valves "$out/valves.csv" --duration "$duration" \
  --out "$out/reference" "$@"
"$python" "$here/compare_traces.py" "$out/cpp/trace.csv" "$out/reference/trace.csv" \
  --rtol 1e-9 --strict
