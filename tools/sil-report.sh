#!/usr/bin/env bash
# The main job: build, run one scenario for every controller, write the report with its figures.
# Usage: tools/sil-report.sh [SCENARIO] [OUT_DIR]   (default: synchronous-faults, out/SCENARIO)
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-synchronous-faults}
out=${2:-out/$scenario}
tools/ensure-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target sftc-sil
build/default/bin/sftc-sil campaign --scenarios "$scenario" --out "$out"
echo "report: $out/report.md"
