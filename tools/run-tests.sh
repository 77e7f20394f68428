#!/usr/bin/env bash
# Every test: builds the Release (default) and ASan+UBSan (debug) presets and runs ctest on both,
# then the cross presets (cortex-m4f, cortex-m7, aarch64-linux) with their target tests.
# The closed-loop goal tests (label "closed-loop") and the fault tests (label "faults",
# tests/faults) run in Release only: under the sanitizers they
# prove nothing more and take ten times as long.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/ensure-deps.sh
jobs=$(nproc)
for preset in default debug; do
  echo "== configure + build: $preset" >&2
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
done
echo "== fuzz: libFuzzer targets under ASan + UBSan, 20 s each, log readers to 1 M runs (tools/fuzz.sh)" >&2
tools/fuzz.sh 20
echo "== tests: default (Release)" >&2
ctest --preset default -j "$jobs"
echo "== tests: debug (ASan + UBSan, Eigen runtime no-malloc)" >&2
# The fault tests (label faults) time how fast processes stop: Release only, like closed-loop.
# The campaign and slurm labels run hundreds of simulations through sftc-sil (8 min under the
# sanitizers for the shard test alone); the campaign code's unit tests run here.
ctest --preset debug -j "$jobs" -LE "closed-loop|lint|vm|baseline|faults|campaign|slurm"
# Cross targets (tests/target): Cortex-M4F/M7 images under qemu-system-arm (golden vectors, costs,
# no-heap proof, CAN port skeleton) and the firmware tests under qemu-aarch64. The golden vectors
# come from the Release host tree built above.
for preset in cortex-m4f cortex-m7 aarch64-linux; do
  echo "== configure + build + tests: $preset" >&2
  cmake --preset "$preset" -DSFTC_HOST_BUILD_DIR="$PWD/build/default" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done
