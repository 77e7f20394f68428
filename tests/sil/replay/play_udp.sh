#!/usr/bin/env bash
# `sftc-replay play` onto the loopback transport: a receiver on the bus (sftc_bench_playback) must
# get every frame of the log, in order, with the same id and payload; also with --map, with
# --speed, and with --id (then exactly the selected frames). Timing is measured, not asserted here
# (tools/bench-replay.sh reports it). Usage: play_udp.sh SFTC_REPLAY SFTC_BENCH_PLAYBACK WORKDIR
set -euo pipefail
replay=$1 bench=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
port=$((28000 + ($$ % 500) * 8))
# 300 ms of lockstep-shaped traffic at 1 kHz (SENSORS, SYNC, VALVE_CMD; ECU_STATUS every 10 ms).
log=$work/traffic.log
awk 'BEGIN {
  for (k = 0; k < 300; k++) {
    t = 5 + k * 0.001
    printf "(%.6f) vcan0 100##1%048X\n", t, k
    printf "(%.6f) vcan0 040##1%012X\n", t + 0.00002, k
    printf "(%.6f) vcan1 110##1%016X\n", t + 0.0003, k
    if (k % 10 == 9) printf "(%.6f) vcan1 300##1%024X\n", t + 0.0003, k
  }
}' >"$log"
run() {  # EXPECTED_LOG RECEIVER_ARGS -- PLAY_ARGS
  local expected=$1; shift
  local rargs=() pargs=()
  while [[ $1 != -- ]]; do rargs+=("$1"); shift; done
  shift
  pargs=("$@")
  rm -f "$work/ready"
  "$bench" "$expected" --bus "udp:$port" --ready-file "$work/ready" --idle-timeout 3 "${rargs[@]}" >"$work/bench.out" &
  local pid=$!
  for _ in $(seq 100); do [[ -e $work/ready ]] && break; sleep 0.02; done
  "$replay" play "$log" "${pargs[@]}"
  wait "$pid" || { cat "$work/bench.out"; exit 1; }
  cat "$work/bench.out"
}
run "$log" -- --bus "udp:$port"
run "$log" -- --map "vcan0=udp:$port" --map "vcan1=udp:$port"
run "$log" --speed 3 -- --bus "udp:$port" --speed 3
grep -E ' (100|040)##' "$log" >"$work/selected.log"
out=$(run "$work/selected.log" -- --bus "udp:$port" --id 100,040)
echo "$out"
grep -q 'not sent per loop: 330 filtered by id' <<<"$out"
grep -q '^sftc-replay play: 600 frames sent, 1 loop' <<<"$out"
out=$(run "$work/selected.log" -- --map "vcan0=udp:$port")
grep -q '330 of unmapped interfaces (vcan1)' <<<"$out"
# --loop 2: the log is re-opened and streamed again (play_stream); every frame arrives twice.
cat "$log" "$log" >"$work/twice.log"
out=$(run "$work/twice.log" -- --bus "udp:$port" --loop 2 --speed 3)
echo "$out"
grep -q '^sftc-replay play: 1860 frames sent, 2 loops' <<<"$out"
echo "play onto udp: every frame arrived in order (plain, mapped, 3x speed, id-filtered, unmapped skipped, 2 loops)"
