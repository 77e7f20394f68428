#!/usr/bin/env bash
# The readiness handshake (bus_harness.cpp): the lockstep plant sends its first frame only once
# the proxy and the ECU are bound, however slowly they start, so --inject's frame indices are
# exact; a child that exits before it is ready is named. Slow start-up (a loaded machine) is made
# deterministic with wrappers: sftc-sil finds its children beside itself, so it runs from a copy
# whose sftc-can-proxy starts 0.5 s late (more than the 200 ms the harness used to wait).
# Usage: ready_handshake.sh SFTC_SIL PYTHON3 WORKDIR
set -euo pipefail
sil=$1 python=$2 work=$3
bin=$(cd "$(dirname "$sil")" && pwd)
rm -rf "$work" && mkdir -p "$work/slow" "$work/dead"
port=$((41000 + ($$ % 1500) * 16))
fail() { echo "ready_handshake: $*" >&2; exit 1; }

# Property: with a proxy that starts 0.5 s late, drop:command@300-309 drops exactly the answers to
# SYNC 300..309: the ECU hears every one of the 1001 sensor frames, and the commands on the
# plant's side of the bus count 0..299 then resume at 310. (The plant's own "missing" count is
# not the check: under load a command can also come after its 50 ms timeout.)
cp "$bin/sftc-sil" "$work/slow/"
ln -s "$bin/sftc-plant" "$bin/sftc-ecu" "$work/slow/"
printf '#!/bin/sh\nsleep 0.5\nexec "%s/sftc-can-proxy" "$@"\n' "$bin" >"$work/slow/sftc-can-proxy"
chmod +x "$work/slow/sftc-can-proxy"
"$work/slow/sftc-sil" run --scenario nominal --controller apid-smc --duration 1 \
  --bus "udp:$port" --inject drop:command@300-309 --out "$work/slow-run" \
  >"$work/slow.out" 2>"$work/slow.err" || { cat "$work/slow.err"; fail "slow-proxy run failed"; }
grep -q "sftc-ecu: 1001 commands, 1001 sensor frames" "$work/slow.err" ||
  { cat "$work/slow.err"; fail "the ECU did not hear every sensor frame from the first"; }
"$python" - "$work/slow-run/bus.log" <<'PY' || fail "the dropped commands are not 300..309"
import sys
alive = []
for line in open(sys.argv[1]):
    ident, _, data = line.split()[2].partition("#")
    if int(ident, 16) == 0x110:
        payload = bytes.fromhex(data[2:] if data.startswith("#") else data)  # "##F...": FD flags
        alive.append(payload[1] & 0x0F)  # byte 0 CRC, low nibble of byte 1 the alive counter
expected = [k % 16 for k in list(range(300)) + list(range(310, 1001))]
if alive != expected:
    first = next(i for i, (a, e) in enumerate(zip(alive + [None] * 2000, expected)) if a != e)
    sys.exit(f"command alive counters differ from 0..299, 310..1000 at command {first}")
PY

# Property: an ECU that exits before binding its endpoint ends the run at once, exit 1, named.
cp "$bin/sftc-sil" "$work/dead/"
ln -s "$bin/sftc-plant" "$bin/sftc-can-proxy" "$work/dead/"
printf '#!/bin/sh\nexit 3\n' >"$work/dead/sftc-ecu"
chmod +x "$work/dead/sftc-ecu"
rc=0
"$work/dead/sftc-sil" run --scenario nominal --controller apid-smc --duration 1 \
  --bus "udp:$((port + 8))" --out "$work/dead-run" >/dev/null 2>"$work/dead.err" || rc=$?
[ "$rc" = 1 ] || { cat "$work/dead.err"; fail "exit $rc, expected 1, for an ECU that never got ready"; }
grep -q "sftc-ecu exited before it was ready (exit 3)" "$work/dead.err" ||
  { cat "$work/dead.err"; fail "the failure does not name sftc-ecu"; }
# Property: a proxy whose exit hangs after it has given its verdict (an ASan exit on a loaded
# machine was seen to) does not hold the run up or fail it: the verdict comes first through
# --verdict-fd, and the run ends within seconds, exit 0. The wrapper forwards the SIGTERM to the
# real proxy, lets it exit, then sleeps a minute in its place.
mkdir -p "$work/hang"
cp "$bin/sftc-sil" "$work/hang/"
ln -s "$bin/sftc-plant" "$bin/sftc-ecu" "$work/hang/"
cat >"$work/hang/sftc-can-proxy" <<WRAPPER
#!/bin/sh
"$bin/sftc-can-proxy" "\$@" &
child=\$!
trap 'kill -TERM \$child; wait \$child; exec sleep 60' TERM
wait \$child
exec sleep 60
WRAPPER
chmod +x "$work/hang/sftc-can-proxy"
start=$(date +%s)
rc=0
"$work/hang/sftc-sil" run --scenario nominal --controller apid-smc --duration 0.3 \
  --bus "udp:$((port + 12))" --inject drop:command@100-101 --out "$work/hang-run" \
  >/dev/null 2>"$work/hang.err" || rc=$?
took=$(($(date +%s) - start))
[ "$rc" = 0 ] || { cat "$work/hang.err"; fail "exit $rc behind a proxy whose exit hangs after its verdict"; }
[ "$took" -lt 20 ] || { cat "$work/hang.err"; fail "the run waited ${took} s for a proxy that had given its verdict"; }

echo "ready handshake: --inject indices exact behind a 0.5 s slow proxy; a dead ECU is named;" \
  "a proxy hanging after its verdict costs ${took} s"
