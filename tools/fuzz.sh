#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (preset `fuzz`: clang++-14, ASan + UBSan) and runs
# each for a bounded time from its seed corpus tests/fuzz/corpus/<target>/. Fails on any crash,
# sanitizer report, leak, timeout or out-of-memory; the input that did it is left in
# build/fuzz/artifacts/. Usage: tools/fuzz [SECONDS_PER_TARGET (default 20)] [TARGET ...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_candump_line fuzz_asc_line fuzz_dbc fuzz_frame_decoders fuzz_blf fuzz_gzip fuzz_trc)
command -v clang++-14 >/dev/null || { echo "tools/fuzz.sh: clang++-14 is missing (tools/ensure-deps.sh installs it)" >&2; exit 1; }
echo "== configure + build: fuzz" >&2
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${targets[@]}" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
mkdir -p build/fuzz/artifacts
failed=0
for t in "${targets[@]}"; do
  work=build/fuzz/corpus/$t
  mkdir -p "$work"
  echo "== fuzz: $t for ${seconds}s" >&2
  # New inputs go to the build tree's corpus; the checked-in seeds are read only.
  seeds=()
  [ -d "tests/fuzz/corpus/$t" ] && seeds=("tests/fuzz/corpus/$t")
  if ! build/fuzz/tests/fuzz/"$t" "$work" "${seeds[@]}" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 -artifact_prefix="build/fuzz/artifacts/$t-" \
      >"build/fuzz/$t.log" 2>&1; then
    echo "tools/fuzz: $t FAILED (build/fuzz/$t.log, artifacts in build/fuzz/artifacts/):" >&2
    grep -E "ERROR|runtime error|SUMMARY|Test unit written" "build/fuzz/$t.log" | head -20 >&2 || tail -30 "build/fuzz/$t.log" >&2
    failed=1
  else
    runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "build/fuzz/$t.log" | grep -Eo '[0-9]+$' || echo "?")
    rate=$(grep -Eo 'stat::average_exec_per_sec: *[0-9]+' "build/fuzz/$t.log" | grep -Eo '[0-9]+$' || echo "?")
    echo "$t: no crash, no sanitizer report in $runs runs (${seconds}s, $rate/s)"
  fi
done
exit $failed
