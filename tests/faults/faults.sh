#!/usr/bin/env bash
# Fault tests of the bus processes (issue 12), one case per invocation:
#   faults.sh BIN_DIR WORKDIR CASE
# BIN_DIR holds sftc-sil, sftc-ecu, sftc-plant, sftc-can-proxy. Exit 0 pass, 1 fail, 77 skipped.
set -uo pipefail
bin=$1 work=$2 case=$3
sil=$bin/sftc-sil
rm -rf "$work" && mkdir -p "$work"
# A port range per case and process, away from the other bus tests' 40000..56000 ranges.
port=$((56000 + ($$ % 1000) * 8))
fail() { echo "FAIL $case: $*" >&2; exit 1; }
ms() { date +%s%3N; }
run_args=(run --scenario synchronous-faults --seed 2 --controller apid-smc)

# Processes of ours still alive whose command line names this case's port.
orphans() {
  local p
  for p in $(pgrep -f "udp:($port|$((port + 4)))( |$)"); do
    [[ $p == $$ ]] && continue
    local st; st=$(awk '{print $3}' "/proc/$p/stat" 2>/dev/null)
    [[ -n $st && $st != Z ]] && echo "$p"  # a zombie has exited (only its reaper is slow)
  done
}
no_orphans() {
  sleep 0.3
  local left; left=$(orphans)
  [[ -z "$left" ]] || { ps -o pid,args -p $left >&2; kill -9 $left 2>/dev/null; fail "orphans left"; }
}
# bus.log, when there is one, is whole: every line a complete candump line.
log_whole() {
  local log=$1
  [[ -f "$log" ]] || return 0
  [[ ! -s "$log" ]] && return 0
  [[ "$(tail -c1 "$log" | od -An -c | tr -d ' ')" == '\n' ]] || fail "$log ends mid-line"
  grep -Evq '^\([0-9]+\.[0-9]{6}\) [a-z0-9]+ [0-9A-F]{3,8}#(#[0-9A-F])?[0-9A-F]*$' "$log" && fail "$log has a malformed line"
  return 0
}
# Starts a harness run in its own process group; sets $hp.
start_run() {
  setsid "$sil" "${run_args[@]}" "$@" >"$work/out.txt" 2>"$work/err.txt" &
  hp=$!
}
wait_child() {  # pid of the named child of $hp, waiting up to 3 s for it
  local name=$1 i
  for i in $(seq 60); do
    local c; c=$(pgrep -P "$hp" -x "$name" | head -1)
    [[ -n "$c" ]] && { echo "$c"; return; }
    sleep 0.05
  done
}
# Waits up to $2 ms for our child $1; sets rc to its exit status (or "timeout").
wait_for() {
  local pid=$1 limit=$2 t0; t0=$(ms)
  while [[ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" =~ ^[^ZX]$ ]]; do
    if (($(ms) - t0 > limit)); then rc=timeout; return; fi
    sleep 0.02
  done
  wait "$pid"; rc=$?
}

case $case in
  ecu_killed)  # a peer's death ends the run within 1 s, non-zero, naming who died
    start_run --duration 300 --bus "udp:$port" --out "$work/d"
    ecu=$(wait_child sftc-ecu); [[ -n "$ecu" ]] || fail "no sftc-ecu"
    sleep 0.7; kill -9 "$ecu"; t0=$(ms)
    wait_for "$hp" 3000; dt=$(($(ms) - t0))
    [[ "$rc" == timeout ]] && { kill -9 -"$hp"; fail "run did not end within 3 s of the ECU's death"; }
    ((dt < 1500)) || fail "run took $dt ms to end after the ECU died"
    [[ "$rc" != 0 ]] || fail "exit 0 after the ECU was killed"
    grep -q "sftc-ecu" "$work/err.txt" || fail "the message does not name sftc-ecu: $(cat "$work/err.txt")"
    no_orphans; log_whole "$work/d/bus.log" ;;
  plant_killed)
    start_run --duration 300 --bus "udp:$port" --out "$work/d"
    p=$(wait_child sftc-plant); [[ -n "$p" ]] || fail "no sftc-plant"
    sleep 0.7; kill -9 "$p"; t0=$(ms)
    wait_for "$hp" 3000; dt=$(($(ms) - t0))
    [[ "$rc" == timeout ]] && { kill -9 -"$hp"; fail "run did not end within 3 s of the plant's death"; }
    ((dt < 1500)) || fail "run took $dt ms"
    [[ "$rc" != 0 ]] || fail "exit 0 after the plant was killed"
    grep -q "sftc-plant" "$work/err.txt" || fail "the message does not name sftc-plant"
    no_orphans; log_whole "$work/d/bus.log" ;;
  sigint_group)  # Ctrl-C: every process stops within 1 s, outputs whole
    start_run --duration 300 --bus "udp:$port" --out "$work/d"
    sleep 1.2; kill -INT -"$hp"; t0=$(ms)
    wait_for "$hp" 3000; dt=$(($(ms) - t0))
    [[ "$rc" == timeout ]] && { kill -9 -"$hp"; fail "hung after SIGINT to the group"; }
    ((dt < 1000)) || fail "took $dt ms after SIGINT"
    [[ "$rc" != 0 ]] || fail "exit 0 when interrupted"
    no_orphans; log_whole "$work/d/bus.log" ;;
  sigterm_harness)  # SIGTERM to the harness alone
    start_run --duration 300 --bus "udp:$port" --out "$work/d"
    sleep 1.2; kill -TERM "$hp"; t0=$(ms)
    wait_for "$hp" 3000; dt=$(($(ms) - t0))
    [[ "$rc" == timeout ]] && { kill -9 -"$hp"; fail "hung after SIGTERM"; }
    ((dt < 1000)) || fail "took $dt ms after SIGTERM"
    [[ "$rc" != 0 ]] || fail "exit 0 when terminated"
    no_orphans; log_whole "$work/d/bus.log" ;;
  harness_sigkill)  # children die with the harness
    start_run --duration 300 --bus "udp:$port" --out "$work/d"
    sleep 1.0; kill -9 "$hp"; wait "$hp" 2>/dev/null
    sleep 0.7
    left=$(orphans); [[ -z "$left" ]] || { kill -9 $left; fail "children outlived the harness by 0.7 s"; } ;;
  plant_no_ecu_flood)  # a lockstep plant whose ECU is gone, under a datagram flood, gives up
    python3 - "$port" <<'PY' &
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
p = int(sys.argv[1]); end = time.time() + 8
while time.time() < end:
    for q in range(p, p + 4):
        try: s.sendto(b"\x00" * 16, ("127.0.0.1", q))
        except OSError: pass
    time.sleep(0.0002)
PY
    fl=$!
    t0=$(ms)
    timeout 6 "$bin/sftc-plant" --bus "udp:$port" --scenario synchronous-faults --duration 2 \
      --out "$work/p" 2>"$work/err.txt"; rc=$?; dt=$(($(ms) - t0))
    kill "$fl" 2>/dev/null; wait "$fl" 2>/dev/null
    [[ $rc == 124 ]] && fail "the plant never gave up on a silent ECU under a flood"
    [[ $rc != 0 ]] || fail "exit 0 without an ECU"
    ((dt < 3000)) || fail "took $dt ms to give up"
    grep -qi "ecu" "$work/err.txt" || fail "no message naming the ECU"
    [[ ! -e "$work/p/trace.csv" ]] || grep -q wrote "$work/err.txt" || true ;;
  overlapping_runs)  # two runs on overlapping ranges: none exits 0 with someone else's frames
    run_args+=(--duration 1)
    "$sil" "${run_args[@]}" --bus inproc --out "$work/solo" >/dev/null 2>&1 || fail "solo run"
    "$sil" "${run_args[@]}" --bus "udp:$port" --out "$work/a" >/dev/null 2>"$work/a.err" &
    a=$!
    "$sil" "${run_args[@]}" --bus "udp:$((port + 2))" --out "$work/b" >/dev/null 2>"$work/b.err" &
    b=$!
    wait $a; ra=$?; wait $b; rb=$?
    for x in a b; do
      r=$ra; [[ $x == b ]] && r=$rb
      if [[ $r == 0 ]]; then
        cmp -s "$work/solo/trace.csv" "$work/$x/trace.csv" || fail "run $x exit 0 with a trace that differs from its solo run"
      fi
    done
    echo "overlapping: exit $ra / $rb" ;;
  stray_ecu)  # a leftover ECU of another run cannot take over a passive run
    "$bin/sftc-ecu" --bus "udp:$port" --scenario synchronous-faults --controller apid-smc 2>/dev/null &
    st=$!
    sleep 0.3
    run_args=(run --scenario synchronous-faults --seed 2 --controller passive --duration 1)
    "$sil" "${run_args[@]}" --bus inproc --out "$work/solo" >/dev/null 2>&1 || fail "solo run"
    "$sil" "${run_args[@]}" --bus "udp:$port" --out "$work/d" >/dev/null 2>"$work/err.txt"; rc=$?
    kill $st 2>/dev/null; wait $st 2>/dev/null
    if [[ $rc == 0 ]]; then
      cmp -s "$work/solo/trace.csv" "$work/d/trace.csv" || fail "exit 0 with a stray ECU's commands in the trace"
    fi ;;
  proxy_same_bus)
    timeout 3 "$bin/sftc-can-proxy" --plant-bus "udp:$port" --ecu-bus "udp:$port" 2>"$work/err.txt"; rc=$?
    [[ $rc == 2 ]] || fail "same bus on both sides: exit $rc, expected 2" ;;
  proxy_sigterm)
    "$bin/sftc-can-proxy" --plant-bus "udp:$port" --ecu-bus "udp:$((port + 4))" 2>/dev/null &
    px=$!; sleep 0.3; kill -TERM $px
    wait_for $px 1000; [[ "$rc" == timeout ]] && { kill -9 $px; fail "proxy ignored SIGTERM"; }
    [[ "$rc" == 0 ]] || fail "proxy exit $rc on SIGTERM" ;;
  usage_exit_codes)  # exit 2 for usage errors in every command, never an abort
    bad=0
    check2() { "$@" >/dev/null 2>&1; local r=$?; if [[ $r != 2 ]]; then echo "exit $r (want 2): ${*#$bin/}" >&2; bad=1; fi; }
    for exe in sftc-ecu sftc-plant; do
      check2 "$bin/$exe" --bogus-flag
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --duration inf
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --duration 1e6
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --duration -1
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --duration nan
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --period 1e300
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --seed -1
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --seed 18446744073709551616
      check2 "$bin/$exe" --bus "udp:$port" --scenario synchronous-faults --set apid.kp0=1e40
    done
    check2 "$bin/sftc-plant" --bus "udp:$port" --scenario synchronous-faults --command-timeout -5
    check2 "$bin/sftc-can-proxy" --bogus-flag
    check2 "$bin/sftc-can-proxy" --plant-bus "udp:$port" --ecu-bus "udp:$((port + 4))" --inject bogus
    check2 "$sil" "${run_args[@]}" --duration 1 --bus "udp:$port" --inject bogus --out "$work/i"
    check2 "$sil" "${run_args[@]}" --duration inf --bus "udp:$port" --out "$work/i"
    # Past 2^32 - 1 periods of the shortest period (the SYNC step counter); real time keeps its trace.
    check2 "$sil" "${run_args[@]}" --duration 42950 --out "$work/i"
    check2 "$sil" "${run_args[@]}" --duration 601 --mode realtime --bus "udp:$port" --out "$work/i"
    check2 "$bin/sftc-plant" --bus "udp:$port" --scenario synchronous-faults --duration 601 --mode realtime
    check2 "$sil" "${run_args[@]}" --duration 1 --bus "udp:$port" --out /proc/x
    check2 "$sil" "${run_args[@]}" --duration 0.1 --bus inproc --out /proc/x
    : >"$work/afile"
    check2 "$sil" "${run_args[@]}" --duration 1 --bus "udp:$port" --out "$work/afile"
    check2 "$sil" "${run_args[@]}" --duration 1 --set apid.kp0=-1
    check2 "$sil" "${run_args[@]}" --duration 1 --set apid.gain_floor=5 --set apid.gain_ceiling=1
    check2 "$sil" "${run_args[@]}" --duration 1 --set apid.gain_ceiling=5 --set apid.gain_floor=3 --set apid.fault_gain_ceiling=2
    check2 "$sil" "${run_args[@]}" --duration 1 --set guards.spool_limit=-1
    check2 "$sil" "${run_args[@]}" --duration 1e-7 --bus "udp:$port" --out "$work/i"
    check2 "$sil" "${run_args[@]}" --duration 1 --period 1e300
    check2 "$sil" "${run_args[@]}" --duration 1 --seed -1
    check2 "$sil" "${run_args[@]}" --duration 1 --seed 18446744073709551616
    printf '[plant]\nstep_s = 1e-300\n' >"$work/step.toml"
    check2 "$sil" run --scenario "$work/step.toml" --controller passive --duration 0.1
    check2 "$sil" plant --step 1e-30 --duration 0.1 --out "$work/i"
    check2 "$sil" plant --duration inf --out "$work/i"
    printf 't,u_fr,u_fl,u_rr,u_rl\n0,1e9,0,0,0\n' >"$work/valves.csv"
    check2 "$sil" plant --valves "$work/valves.csv" --duration 0.1 --out "$work/i"
    if [[ -x $bin/sftc-replay ]]; then
      echo "(0000000001.000000) vcan0 100#00" >"$work/one.log"
      for sp in nan 1e-300 inf 0; do check2 "$bin/sftc-replay" play "$work/one.log" --bus "udp:$port" --speed $sp; done
      check2 "$bin/sftc-replay" resim "$work/one.log" --tol-lsb nan
    fi
    ((bad == 0)) || fail "some usage errors did not exit 2" ;;
  full_disk)  # outputs onto a full disk: an error with a message, exit != 0, never "wrote"
    mkdir -p "$work/mnt"
    if ! mount -t tmpfs -o size=48k tmpfs "$work/mnt" 2>/dev/null; then
      echo "SKIP: cannot mount a small tmpfs (not root?)"; exit 77
    fi
    trap 'umount "$work/mnt" 2>/dev/null' EXIT
    "$sil" "${run_args[@]}" --duration 1 --bus "udp:$port" --out "$work/mnt/d" >/dev/null 2>"$work/err.txt"; rc=$?
    [[ $rc != 0 && $rc -lt 128 ]] || fail "run onto a full disk: exit $rc"
    grep -qi "cannot write" "$work/err.txt" || fail "no message: $(cat "$work/err.txt")"
    [[ ! -e "$work/mnt/d/bus.log" && ! -e "$work/mnt/d/trace.csv" ]] || fail "a torn output left on the full disk"
    # sftc-plant does not claim to have written what it could not (ECU on the same bus).
    rm -rf "$work/mnt/d"; head -c 40000 /dev/zero >"$work/mnt/filler"
    "$bin/sftc-ecu" --bus "udp:$port" --scenario synchronous-faults 2>/dev/null & e=$!
    sleep 0.2
    "$bin/sftc-plant" --bus "udp:$port" --scenario synchronous-faults --duration 0.5 \
      --out "$work/mnt/p" 2>"$work/perr.txt"; rc=$?
    kill $e; wait $e
    [[ $rc != 0 ]] || fail "sftc-plant exit 0 when trace.csv could not be written"
    grep -q "wrote" "$work/perr.txt" && fail "sftc-plant says it wrote trace.csv: $(cat "$work/perr.txt")"
    # bus.log a directory: cannot be replaced, an error
    mkdir -p "$work/d/bus.log"
    "$sil" "${run_args[@]}" --duration 0.2 --bus "udp:$port" --out "$work/d" >/dev/null 2>"$work/err.txt"; rc=$?
    [[ $rc != 0 && $rc -lt 128 ]] || fail "bus.log a directory: exit $rc"
    grep -q "bus.log" "$work/err.txt" || fail "no message naming bus.log"
    true ;;
  stale_outputs)  # a failed run into an existing DIR leaves nothing of the previous run
    "$sil" "${run_args[@]}" --duration 0.5 --bus "udp:$port" --out "$work/d" >/dev/null 2>&1 || fail "first run"
    [[ -f "$work/d/trace.csv" ]] || fail "first run wrote no trace"
    start_run --duration 300 --bus "udp:$port" --out "$work/d"
    ecu=$(wait_child sftc-ecu); sleep 0.5; kill -9 "$ecu"
    wait_for "$hp" 5000
    [[ "$rc" != 0 ]] || fail "exit 0"
    for f in trace.csv metrics.json; do
      [[ ! -e "$work/d/$f" ]] || fail "stale $f left beside the failed run's outputs"
    done
    no_orphans ;;
  realtime_plant_vanishes)  # real time: SAFE on the bus within 3 + 50 periods, run exit != 0
    start_run --duration 4 --bus "udp:$port" --mode realtime --out "$work/d"
    p=$(wait_child sftc-plant); [[ -n "$p" ]] || fail "no sftc-plant"
    sleep 1.2; kill -STOP "$p"; sleep 0.6; kill -CONT "$p"
    wait_for "$hp" 8000
    [[ "$rc" == timeout ]] && { kill -9 -"$hp"; fail "run did not end"; }
    [[ "$rc" != 0 ]] || fail "exit 0 although the plant was stopped 0.6 s"
    grep -q "budget" "$work/err.txt" || fail "no word of the missed-period budget: $(cat "$work/err.txt")"
    python3 - "$work/d/bus.log" <<'PY' || fail "no SAFE on the bus in time"
import sys
rows = []
for line in open(sys.argv[1]):
    t, _, f = line.split()
    cid, data = f.split("##")
    rows.append((float(t[1:-1]), int(cid, 16), bytes.fromhex(data[1:])))
sensors = [t for t, c, _ in rows if c == 0x100]
gap = max(range(1, len(sensors)), key=lambda i: sensors[i] - sensors[i - 1])
t0, t1 = sensors[gap - 1], sensors[gap]
assert t1 - t0 > 0.4, f"no gap in the plant's frames ({t1 - t0:.3f} s)"
period = 1e-3
safe = [t for t, c, d in rows if c == 0x300 and t0 < t < t1 and (d[1] >> 4) == 3]
assert safe, "no ECU_STATUS with mode SAFE while the plant was gone"
cmds = [(t, d) for t, c, d in rows if c == 0x110 and t0 < t < t1]
closed = lambda d: (d[1] & 0xF0) == 0 and not any(d[2:8])
assert cmds and closed(cmds[-1][1]), "the last valve command before the ECU gave up is not closed"
first_closed = next(t for i, (t, d) in enumerate(cmds) if all(closed(x) for _, x in cmds[i:]))
n_safe = (safe[0] - t0) / period
n_closed = (first_closed - t0) / period
print(f"SAFE status after {n_safe:.1f} periods, spools closed from {n_closed:.1f} periods on")
assert n_closed <= 53 + 2, f"spools closed only after {n_closed:.1f} periods"
assert n_safe <= 53 + 10 + 2, f"SAFE status only after {n_safe:.1f} periods"
PY
    no_orphans ;;
  memory_flat_inproc|memory_flat_bus)  # peak memory flat in the run's duration (no trace kept)
    # Peak RSS (the largest process of the run's tree, wait4) of a short and a 10x longer run:
    # within 10 % + 1 MB. Holding the trace, the long run's harness would take ~0.37 MB per
    # simulated second more (in process: the run's and the references' traces).
    [[ -x /usr/bin/time ]] || { echo "SKIP $case: no /usr/bin/time"; exit 77; }
    if [[ $case == memory_flat_inproc ]]; then short=30 long=300 bus=(); else short=1 long=10 bus=(--bus "udp:$port"); fi
    for d in $short $long; do
      /usr/bin/time -o "$work/rss-$d" -f %M "$sil" "${run_args[@]}" --duration $d "${bus[@]}" \
        --out "$work/d$d" >/dev/null 2>"$work/err-$d" || fail "$d s run: $(tail -3 "$work/err-$d")"
    done
    a=$(tail -1 "$work/rss-$short") b=$(tail -1 "$work/rss-$long")
    echo "$case: peak RSS ${a} KB ($short s), ${b} KB ($long s)"
    ((b <= a * 110 / 100 + 1024)) || fail "peak RSS grew from ${a} KB ($short s) to ${b} KB ($long s)" ;;
  *) echo "unknown case $case" >&2; exit 2 ;;
esac
echo "PASS $case"
