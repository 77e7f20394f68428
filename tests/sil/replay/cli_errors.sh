#!/usr/bin/env bash
# sftc-replay's input and usage errors: exit status 2 and the exact message (file, line, reason).
# Usage: cli_errors.sh SFTC_REPLAY WORKDIR
set -euo pipefail
replay=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
printf '# ok\n(1.000000) vcan0 100#00\n(1.000000) vcan0 100#0\n' >"$work/bad.log"
printf 'date x\n 0.1 1 100 Rx d 1 00\n 0.2 1 100 Rx d 9 00\n' >"$work/bad.asc"
printf '(1.000000) vcan0 100#00\n' >"$work/good.log"
expect() {  # STATUS MESSAGE -- COMMAND...
  local status=$1 message=$2
  shift 3
  local got=0
  "$@" >"$work/out" 2>"$work/err" || got=$?
  if [[ $got -ne $status ]] || ! grep -qxF -- "$message" "$work/err"; then
    echo "FAIL: $* -> exit $got, stderr:"; cat "$work/err"
    echo "expected exit $status and: $message"
    exit 1
  fi
}
expect 2 "sftc-replay: $work/bad.log:3: data '0' has an odd number of hex digits" -- "$replay" decode "$work/bad.log"
expect 2 "sftc-replay: $work/bad.asc:3: classic DLC '9' above 8 is not supported" -- "$replay" resim "$work/bad.asc"
expect 2 "sftc-replay: $work/missing.log: cannot open" -- "$replay" play "$work/missing.log" --bus udp:47990
expect 2 "sftc-replay play: give --bus or at least one --map" -- "$replay" play "$work/good.log"
expect 2 "sftc-replay play: --loop needs a log file (standard input cannot be read again)" -- \
  "$replay" play - --bus udp:47990 --loop 2
expect 2 "sftc-replay convert: --map 1: expected CHANNEL=IFACE (e.g. 1=can0, or vcan0=2)" -- \
  "$replay" convert "$work/good.log" "$work/out.log" --map 1
expect 2 "sftc-replay play: --map vcan0: expected LOGIFACE=BUS (e.g. vcan0=udp:47310)" -- \
  "$replay" play "$work/good.log" --map vcan0
expect 2 "sftc-replay play: 'xyz' is not a hex id or ID:MASK (e.g. 100, 0x110, 100:7F0)" -- \
  "$replay" play "$work/good.log" --bus udp:47990 --id 100,xyz
# The SocketCAN reason depends on the kernel (no AF_CAN here, no such interface there).
status=0
"$replay" play "$work/good.log" --bus nosuch0 2>"$work/err" || status=$?
[[ $status -eq 2 ]] && grep -q '^sftc-replay play: bus nosuch0: socketcan nosuch0: ' "$work/err" || {
  echo "FAIL: play --bus nosuch0 -> exit $status:"; cat "$work/err"; exit 1; }
expect 2 "sftc-replay resim: --tol CMD_SpoolFr: expected SIGNAL=VALUE (e.g. CMD_SpoolFr=1e-5)" -- \
  "$replay" resim "$work/good.log" --tol CMD_SpoolFr
expect 2 "sftc-replay resim: $work/good.log: no SYNC frame the ECU accepted, nothing was resimulated" -- \
  "$replay" resim "$work/good.log"
expect 2 "sftc-replay decode: $work/nosuch.dbc: cannot open" -- "$replay" decode "$work/good.log" --dbc "$work/nosuch.dbc"
# A full device is a write error, not "N frames decoded" with exit 0; nothing half-written stays.
expect 2 "sftc-replay decode: cannot write /dev/full: write failed (No space left on device)" -- \
  "$replay" decode "$work/good.log" --out /dev/full
: >"$work/empty.log"
expect 2 "sftc-replay play: nothing to send: the log holds no CAN frame" -- \
  "$replay" play "$work/empty.log" --bus udp:47990 --no-realtime
# A 2 MiB line names its line number and is not echoed back.
{ echo '(0.000100) vcan0 100#01'; head -c 2097152 /dev/zero | tr '\0' a; echo; } >"$work/long.log"
expect 2 "sftc-replay: $work/long.log:2: longer than 1 MiB (the limit of a log line)" -- \
  "$replay" info "$work/long.log"
echo "sftc-replay: every input and usage error exits 2 with its exact message"
# A UTF-8 byte-order mark before the first line (Windows editors) is not part of it.
printf '\xef\xbb\xbf(0.000100) vcan0 100#0102\n' >"$work/bom.log"
"$replay" info "$work/bom.log" | grep -q "candump, 1 frames" || { echo "FAIL: BOM log"; exit 1; }
echo "sftc-replay: a byte-order mark is skipped"
# convert --map renames channels: ASC channel 2 becomes can1 in candump, the others stay.
printf 'date Wed Jun 15 02:17:52.129 pm 2022\nbase hex  timestamps absolute\n 0.1 1 100 Rx d 1 00\n 0.2 2 101 Rx d 1 01\n' >"$work/two.asc"
"$replay" convert "$work/two.asc" "$work/two.log" --map 2=can1
printf '(0000000000.100000) 1 100#00 R\n(0000000000.200000) can1 101#01 R\n' | diff - "$work/two.log"
"$replay" info "$work/two.asc" | grep -qxF '  start: Wed Jun 15 02:17:52.129 pm 2022'
echo "sftc-replay convert --map: channel 2 -> can1; info shows the ASC start date"
