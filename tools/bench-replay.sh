#!/usr/bin/env bash
# Benchmarks of sftc-replay (reported, not asserted; README "Replaying CAN logs"):
#   resim  a 10 s lockstep SIL log (sftc-sil run --bus udp, 31 003 frames) resimulated N times;
#          median speed against the simulated 10 s and against the log's own time span
#   play   3 s of 1 kHz SIL traffic (sftc-sil --bus inproc, simulated timestamps) played onto the
#          loopback transport while sftc_bench_playback (bench/) timestamps the arrivals: the
#          player's own send-time error and the receiver's arrival error (median / p99 / max),
#          with the defaults (SCHED_FIFO when permitted, 300 us spin) and as a plain sleeping
#          thread (--no-realtime --spin-us 0)
# Usage: tools/bench-replay.sh [BUILD_DIR (default build/default)] [RUNS (default 7)]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/default}
runs=${2:-7}
sil=$build/bin/sftc-sil replay=$build/bin/sftc-replay bench=$build/bin/sftc_bench_playback
for b in "$sil" "$replay" "$bench"; do [[ -x $b ]] || { echo "bench-replay: $b not built" >&2; exit 2; }; done
work=$(mktemp -d /tmp/sftc-replay-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
port=$((36000 + ($$ % 500) * 8))
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"

"$sil" run --scenario nominal --controller apid-smc --duration 10 --bus "udp:$port" --out "$work/run" >"$work/sil.out" 2>&1 ||
  { cat "$work/sil.out" >&2; exit 1; }
log=$work/run/bus.log
wall=()
for _ in $(seq "$runs"); do
  line=$("$replay" resim "$log" --quiet | grep '^speed:')
  span=$(sed -E 's/.*log span ([0-9.]+) s.*/\1/' <<<"$line")
  wall+=("$(sed -E 's/.* in ([0-9.]+) s \(read.*/\1/' <<<"$line")")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
w=$(median "${wall[@]}")
awk -v w="$w" -v span="$span" -v n="$(wc -l <"$log")" -v runs="$runs" 'BEGIN {
  printf "resim: 10 s lockstep log (%d frames; recorded in %.2f s): median %.4f s over %d runs = %.0fx real time\n",
         n, span, w, runs, 10 / w }'

"$sil" run --scenario nominal --controller apid-smc --duration 3 --bus inproc --out "$work/inproc" >"$work/sil.out" 2>&1 ||
  { cat "$work/sil.out" >&2; exit 1; }
traffic=$work/inproc/bus.log
play_once() {
  rm -f "$work/ready"
  "$bench" "$traffic" --bus "udp:$port" --ready-file "$work/ready" >"$work/bench.out" &
  local pid=$!
  for _ in $(seq 100); do [[ -e $work/ready ]] && break; sleep 0.02; done
  echo "play $* ($(wc -l <"$traffic") frames, 3 s):"
  echo "  $("$replay" play "$traffic" --bus "udp:$port" "$@")"
  wait "$pid" || true
  echo "  $(cat "$work/bench.out")"
}
play_once
play_once --no-realtime --spin-us 0
