#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (preset `fuzz`: clang++-14, ASan + UBSan) and runs
# them from their seed corpora tests/fuzz/corpus/<target>/, `nproc` targets at a time. Fails on any
# crash, sanitizer report, leak, timeout or out-of-memory (the input that did it is left in
# build/fuzz/artifacts/), and when a log reader (fuzz_blf, fuzz_trc, fuzz_gzip: issue 14's goal)
# ran fewer than its required executions.
#   tools/fuzz.sh [SECONDS (default 20)] [TARGET ...]
# The line-level targets run SECONDS each. The log readers run until MIN_RUNS executions
# (SFTC_FUZZ_MIN_RUNS, default 1000000), capped at 9 × SECONDS: a CI machine of this kind does
# that in 20-50 s a target.
set -euo pipefail
cd "$(dirname "$0")/.."
case ${1:-} in -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0;; esac
seconds=${1:-20}
shift || true
[[ $seconds =~ ^[1-9][0-9]*$ ]] || { echo "tools/fuzz.sh: SECONDS must be a positive integer, not '$seconds'" >&2; exit 2; }
min_runs=${SFTC_FUZZ_MIN_RUNS:-1000000}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_candump_line fuzz_asc_line fuzz_dbc fuzz_frame_decoders fuzz_blf fuzz_gzip fuzz_trc
  fuzz_udp_datagram)
command -v clang++-14 >/dev/null || { echo "tools/fuzz.sh: clang++-14 is missing (tools/ensure-deps.sh installs it)" >&2; exit 1; }
echo "== configure + build: fuzz" >&2
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${targets[@]}" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
mkdir -p build/fuzz/artifacts

is_reader() { case $1 in fuzz_blf|fuzz_trc|fuzz_gzip) return 0;; esac; return 1; }

fuzz_one() {  # TARGET: runs it, its log in build/fuzz/TARGET.log
  local t=$1 work=build/fuzz/corpus/$1 seeds=() limit=(-max_total_time="$seconds")
  mkdir -p "$work"
  # New inputs go to the build tree's corpus; the checked-in seeds are read only.
  [ -d "tests/fuzz/corpus/$t" ] && seeds=("tests/fuzz/corpus/$t")
  is_reader "$t" && limit=(-runs="$min_runs" -max_total_time=$((9 * seconds)))
  build/fuzz/tests/fuzz/"$t" "$work" "${seeds[@]}" "${limit[@]}" -timeout=10 \
    -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 -artifact_prefix="build/fuzz/artifacts/$t-" \
    >"build/fuzz/$t.log" 2>&1
}

# Run nproc targets at a time; each one's exit status goes to build/fuzz/TARGET.rc.
slots=$(nproc)
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$slots" ]; do wait -n || true; done
  echo "== fuzz: $t" >&2
  ( fuzz_one "$t" && echo 0 >"build/fuzz/$t.rc" || echo $? >"build/fuzz/$t.rc" ) &
done
wait

failed=0
for t in "${targets[@]}"; do
  log=build/fuzz/$t.log
  runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo 0)
  rate=$(grep -Eo 'stat::average_exec_per_sec: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo "?")
  time=$(grep -Eo 'Done [0-9]+ runs in [0-9]+ second' "$log" | grep -Eo '[0-9]+ second' || echo "? second")
  if [ "$(cat "build/fuzz/$t.rc")" != 0 ]; then
    echo "tools/fuzz: $t FAILED ($log, artifacts in build/fuzz/artifacts/):" >&2
    grep -E "ERROR|runtime error|SUMMARY|Test unit written" "$log" | head -20 >&2 || tail -30 "$log" >&2
    failed=1
  elif is_reader "$t" && [ "$runs" -lt "$min_runs" ]; then
    echo "tools/fuzz: $t ran only $runs of its $min_runs executions in $((9 * seconds)) s ($rate/s)" >&2
    failed=1
  else
    echo "$t: no crash, no sanitizer report in $runs runs (${time}s, $rate/s)"
  fi
done
exit $failed
