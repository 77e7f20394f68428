#!/usr/bin/env bash
# Fault detection and isolation (issue 11): ρ̂ detection latency per fault scenario, false alarms on
# fault-free uncertain vehicles × every built-in road, and the robustness goals vs locked passive.
# Report seeds only (never the tuning seeds 1–100). Usage:
#   tools/fdi-report.sh [FIRST] [LAST] [both|model|residual] [OUT_DIR]   (default 1001 2000 both out/fdi)
set -euo pipefail
cd "$(dirname "$0")/.."
first=${1:-1001}
last=${2:-2000}
source=${3:-both}
out=${4:-out/fdi}
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target sftc_fdi_report
mkdir -p "$out"
for what in latency false-alarms robustness; do
  build/default/tests/sftc_fdi_report "$what" "$first" "$last" "$source" | tee "$out/$what-$source.txt"
done
