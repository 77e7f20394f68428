#!/usr/bin/env bash
# Real SocketCAN in a VM (issue 3, item 6): inside tools/vcan-vm.py, `sftc-sil run --bus vcan0` on
# synchronous-faults while candump records vcan0 independently; on the host the same run over
# the loopback transport (udp, lockstep). Checks: the VM really used vcan0 (no fallback to udp);
# the HAL's SocketCAN check passes there; the harness creates a missing vcan1 itself; trace.csv
# is bit-identical between vcan0 and udp; candump's log, the harness's bus.log over vcan0 and its
# bus.log over udp hold the same frames (ids and data; each id's frames in the same order, the
# interleaving of ids within a few places, see compare_frames.py); python-can reads candump's log.
# Prints the VM's boot time, the time of the sftc-sil run inside and of the whole check.
# Also runs two cases of the bus degradation tests (fault-injecting proxy) on vcan0/vcan1, and
# can-utils' canplayer playing our log onto vcan0 against candump (tests/sil/replay).
# Usage: vm_synchronous_faults.sh VCAN_VM BIN_DIR LOOPBACK_CHECK PYTHON3 WORKDIR DEGRADATION_TESTS
#        SFTC_REPLAY
# (BIN_DIR holds sftc-sil, sftc-ecu and sftc-plant: build/default/bin)
# Exits 77 (skipped) when qemu-system-x86_64 is missing.
set -euo pipefail
vcan_vm=$1 bin_dir=$2 loopback_check=$3 python=$4 work=$5 degradation_tests=$6 replay=$7
here=$(cd "$(dirname "$0")" && pwd)
start=$(date +%s.%N)
elapsed() { awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
fail() { echo "FAIL: $*" >&2; exit 1; }

if ! command -v qemu-system-x86_64 >/dev/null; then
  echo "SKIP: qemu-system-x86_64 is missing (tools/ensure-deps.sh installs qemu-system-x86)"
  exit 77
fi
scenario=synchronous-faults controller=apid-smc
rm -rf "$work" && mkdir -p "$work/vm"

# Host: the loopback transport in lockstep (the default mode).
port=$((30000 + ($$ % 1200) * 8))  # a range no other test of this run uses
"$bin_dir/sftc-sil" run --scenario $scenario --controller $controller --bus "udp:$port" \
  --out "$work/udp" >"$work/udp.out" 2>"$work/udp.err" || { cat "$work/udp.err"; fail "udp run"; }

# VM: vcan0 (a failing step inside makes vcan-vm exit non-zero). /out is $work/vm.
cp "$here/../sil/replay/vm_canplayer_roundtrip.sh" "$work/vm/"
status=0
"$vcan_vm" --bin-dir "$bin_dir" --bin "$loopback_check" --bin "$degradation_tests" --bin "$replay" --out "$work/vm" --timeout 400 \
  --script "$here/guest_synchronous_faults.sh" -- $scenario $controller || status=$?
vm=$work/vm
echo "--- sftc-sil in the VM (stderr):"; cat "$vm/sil.err" 2>/dev/null || true
echo "--- HAL SocketCAN check in the VM:"; cat "$vm/loopback_check.txt" 2>/dev/null || true
[ "$status" -eq 0 ] || fail "the run inside the VM failed (vcan-vm exit $status)"

[ "$(cat "$vm/loopback_check.status")" = 0 ] || fail "sftc_socketcan_loopback_check vcan0 failed in the VM"
if grep -q "loopback transport" "$vm/sil.err"; then
  fail "sftc-sil fell back to the loopback transport inside the VM instead of using vcan0"
fi
[ -s "$vm/vcan/bus.log" ] || fail "no bus.log from the VM"
if awk '$2 != "vcan0" { bad = 1 } END { exit !bad }' "$vm/vcan/bus.log"; then
  fail "bus.log from the VM has frames from an interface other than vcan0"
fi

cmp "$work/udp/trace.csv" "$vm/vcan/trace.csv" || fail "trace.csv differs between udp and vcan0"

# Same frames: candump (minus the probe 0x7FE and end 0x7FF frames the guest script sent around
# the run) against the harness's recorder over vcan0, and that against the harness over udp. Each
# id's frames in the same order; frames of different ids sent at the same moment from two CPUs
# may reach two sockets in either order (compare_frames.py says why), a move of a few places.
grep -q ' 7FF#' "$vm/candump.log" || fail "candump's log lacks the end marker (it did not catch up)"
awk '$2 != "vcan0" { bad = 1 } END { exit !bad }' "$vm/candump.log" && fail "candump saw another interface"
"$python" "$here/compare_frames.py" "$vm/candump.log" "$vm/vcan/bus.log" --ignore-id 7FE --ignore-id 7FF \
  --max-shift 8 || fail "candump's log and the harness's bus.log hold different frames"
"$python" "$here/compare_frames.py" "$vm/vcan/bus.log" "$work/udp/bus.log" --max-shift 8 ||
  fail "the frames over vcan0 and over udp differ"
grep -v -E ' 7F[EF]#' "$vm/candump.log" >"$work/candump.clean.log"
cycles=$(awk '$3 ~ /^040#/ { n++ } END { print n + 0 }' "$vm/vcan/bus.log")
py_status=0
"$python" "$here/../sil/bus/check_bus_log.py" "$work/candump.clean.log" --expect-cycles 10001 || py_status=$?
[ "$py_status" -eq 0 ] || [ "$py_status" -eq 77 ] || fail "python-can check of candump's log"

# The bus degradation cases over SocketCAN (fault-injecting proxy between vcan0 and vcan1).
[ "$(cat "$vm/degradation.status")" = 0 ] || { cat "$vm/degradation.txt"; fail "bus degradation tests over vcan0"; }
grep -q "All tests passed" "$vm/degradation.txt" || { cat "$vm/degradation.txt"; fail "bus degradation tests over vcan0"; }
grep -h "All tests passed" "$vm/degradation.txt" | sed 's/^/degradation over vcan0: /'

[ "$(cat "$vm/canplayer.status")" = 0 ] || { cat "$vm/canplayer.txt"; fail "canplayer -> candump round trip on vcan0"; }
tail -n 1 "$vm/canplayer.txt" | sed 's/^/canplayer over vcan0: /'

# The harness made vcan1 itself (it was not there) and ran over it.
[ "$(cat "$vm/vcan1.status")" = 0 ] || { cat "$vm/vcan1.err"; fail "sftc-sil --bus vcan1 (created by the harness)"; }
grep -q "loopback transport" "$vm/vcan1.err" && fail "sftc-sil --bus vcan1 fell back instead of creating vcan1"
awk '$2 != "vcan1" { bad = 1 } END { exit !(bad || NR == 0) }' "$vm/vcan1.bus.log" && fail "no vcan1 frames"

read -r t0 t1 <"$vm/sil.uptime"
timing=$("$python" -c 'import json, sys; t = json.load(open(sys.argv[1]))
print("VM boot %.1f s, VM up %.1f s" % (t["boot_s"], t["vm_s"]))' "$vm/.vcan-vm/timing.json")
echo "PASS: synchronous-faults over real vcan0: trace.csv identical to udp, $(wc -l <"$vm/vcan/bus.log") frames ($cycles cycles) the same in candump's log, bus.log (vcan0) and bus.log (udp)"
echo "timing: $timing, sftc-sil run inside $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s, whole check $(elapsed) s"
