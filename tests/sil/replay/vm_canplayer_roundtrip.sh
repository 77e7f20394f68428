#!/bin/sh
# Inside a Linux VM with real SocketCAN (tools/vcan-vm.py; POSIX sh, so dash/busybox will do):
# can-utils' canplayer plays our log onto vcan0 while candump -L records it; the recording must
# hold the same frames in the same order (ids, kinds, flags, payloads; timestamps and interface
# names differ by nature).
# Expects: vcan0 up (CAN FD needs MTU 72; set here when root), canplayer and candump on PATH, and
# the project's binaries (sftc-replay, and sftc-sil when no LOG is given) on PATH.
# Usage: vm_canplayer_roundtrip.sh [LOG] [WORKDIR]
#   LOG      a candump or ASC log (default: 1 s of lockstep SIL traffic, sftc-sil --bus inproc)
#   WORKDIR  default /tmp/vm-canplayer
# Exit 0 same frames, 1 different, 2 setup missing.
# From the host, e.g.: tools/vcan-vm.py --bin-dir build/default --script tests/sil/replay/vm_canplayer_roundtrip.sh
set -eu
log=${1:-}
work=${2:-/tmp/vm-canplayer}
for tool in canplayer candump sftc-replay; do
  command -v "$tool" >/dev/null 2>&1 || { echo "vm_canplayer_roundtrip: $tool is not on PATH" >&2; exit 2; }
done
ip link show vcan0 >/dev/null 2>&1 || { echo "vm_canplayer_roundtrip: no vcan0" >&2; exit 2; }
rm -rf "$work" && mkdir -p "$work"
if [ -z "$log" ]; then
  command -v sftc-sil >/dev/null 2>&1 || { echo "vm_canplayer_roundtrip: give a LOG or put sftc-sil on PATH" >&2; exit 2; }
  sftc-sil run --scenario nominal --controller apid-smc --duration 1 --bus inproc --out "$work/sil" >/dev/null
  log=$work/sil/bus.log
fi
# Our log, normalized by our own writer (what canplayer reads).
sftc-replay convert "$log" "$work/played.log"
mtu=$(cat /sys/class/net/vcan0/mtu)
if [ "$mtu" -lt 72 ] && grep -q '##' "$work/played.log"; then
  if [ "$(id -u)" -eq 0 ]; then
    ip link set vcan0 down && ip link set vcan0 mtu 72 && ip link set vcan0 up
  else
    echo "vm_canplayer_roundtrip: vcan0 MTU $mtu cannot carry the log's CAN FD frames (needs 72)" >&2
    exit 2
  fi
fi
# Every interface of the log goes to vcan0 (canplayer's assignment is WRITE-IF=LOG-IF).
assign=$(awk '$1 ~ /^\(/ {print "vcan0=" $2}' "$work/played.log" | sort -u | tr '\n' ' ')
candump -L vcan0 >"$work/recorded.raw.log" &
dump=$!
sleep 1  # candump binds before the first frame
# shellcheck disable=SC2086  # one word per assignment
canplayer -I "$work/played.log" $assign
sleep 1  # the last frames reach candump
kill "$dump"
wait "$dump" 2>/dev/null || true
# Through our reader and writer: candump prints FD flags with FDF (##5), we write ##1.
sftc-replay convert "$work/recorded.raw.log" "$work/recorded.log"
awk '{print $3}' "$work/played.log" >"$work/played.frames"
awk '{print $3}' "$work/recorded.log" >"$work/recorded.frames"
played=$(wc -l <"$work/played.frames")
recorded=$(wc -l <"$work/recorded.frames")
if ! cmp -s "$work/played.frames" "$work/recorded.frames"; then
  echo "vm_canplayer_roundtrip: candump recorded different frames ($recorded vs $played played); first differences:" >&2
  diff "$work/played.frames" "$work/recorded.frames" 2>&1 | head -20 >&2 || true
  exit 1
fi
echo "vm_canplayer_roundtrip: canplayer played $played frames onto vcan0, candump recorded the same $recorded frames"
