#!/bin/sh
# Runs inside tools/vcan-vm.py (vcan0 up, /out shared with the host, the project binaries on PATH):
# the HAL's SocketCAN check, the harness creating an interface itself, then
# `sftc-sil run --bus vcan0` while candump records the bus independently.
# Usage (in the VM): sh guest_synchronous_faults.sh SCENARIO CONTROLLER
# The run and candump write to /tmp (the guest's RAM) and are copied to /out afterwards: every
# write over 9p is a round trip through the emulator, and candump flushes each line.
set -u
scenario=$1 controller=$2
uptime_s() { cut -d' ' -f1 /proc/uptime; }

sftc_socketcan_loopback_check vcan0 >/out/loopback_check.txt 2>&1
echo $? >/out/loopback_check.status

# The harness creates and raises a vcan it does not find (root, vcan module loaded).
sftc-sil run --scenario "$scenario" --controller "$controller" --duration 0.05 --bus vcan1 \
  --out /tmp/vcan1 >/out/vcan1.out 2>/out/vcan1.err
echo $? >/out/vcan1.status
cp /tmp/vcan1/bus.log /out/vcan1.bus.log 2>/dev/null

# candump flushes every line, so a probe frame showing up in its log proves it is recording.
# Probe (0x7FE) and end marker (0x7FF) use ids the protocol does not; the host drops them.
candump -L -r 8388608 vcan0 >/tmp/candump.log 2>/out/candump.err &
candump_pid=$!
tries=0
until grep -q ' 7FE#' /tmp/candump.log 2>/dev/null; do
  tries=$((tries + 1))
  [ $tries -le 100 ] || { echo "candump never recorded the probe frame" >&2; exit 1; }
  cansend vcan0 7FE#01
  sleep 0.1
done

t0=$(uptime_s)
sftc-sil run --scenario "$scenario" --controller "$controller" --bus vcan0 --out /tmp/vcan \
  >/out/sil.out 2>/out/sil.err
rc=$?
t1=$(uptime_s)
echo "sftc-sil exit $rc after $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s" >&2
echo "$t0 $t1" >/out/sil.uptime

# Everything sent is already queued on candump's socket; the end marker shows it has all been read.
cansend vcan0 7FF#01
tries=0
until grep -q ' 7FF#' /tmp/candump.log 2>/dev/null; do
  tries=$((tries + 1))
  [ $tries -le 300 ] || { echo "candump did not catch up within 30 s" >&2; break; }
  sleep 0.1
done
kill "$candump_pid"

# The fault-injection cases of the bus degradation tests, on SocketCAN (plant on vcan0, the ECU
# behind sftc-can-proxy on vcan1): the state machine walk and the CRC rejection.
SFTC_TEST_BUS=vcan0 SFTC_SIL_EXE=sftc-sil SFTC_TEST_WORKDIR=/tmp sftc_bus_degradation_tests \
  --warn NoTests "[vm]" >/out/degradation.txt 2>&1
echo $? >/out/degradation.status

# can-utils' canplayer plays our log onto vcan0, candump records it: the same frames (issue 5).
sh /out/vm_canplayer_roundtrip.sh "" /tmp/canplayer >/out/canplayer.txt 2>&1
echo $? >/out/canplayer.status
wait "$candump_pid" 2>/dev/null
cp /tmp/candump.log /out/candump.log || rc=1
cp -r /tmp/vcan /out/vcan || rc=1
exit $rc
