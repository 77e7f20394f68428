#!/usr/bin/env bash
# Random kill/stop trials over udp (issue 12 goal): for each process of a lockstep run (the harness
# sftc-sil, sftc-ecu, sftc-plant, sftc-can-proxy) TRIALS times: start `sftc-sil run --bus udp:PORT`,
# wait a random 0.1..1.5 s, send a random signal (KILL, TERM, INT or STOP; the harness not STOP)
# and measure: time from the signal to the end of the run (for a killed harness: to the last child
# gone), the exit status, orphans 0.5 s later, and whether bus.log parses to its last line.
#   kill_trials.sh BIN_DIR WORKDIR TRIALS [PROCESS...]
# Exit 1 when any trial breaks a goal: end > 2 s, exit 0 after a kill/stop, an orphan, a torn log.
set -uo pipefail
bin=$1 work=$2 trials=$3; shift 3
procs=("$@"); ((${#procs[@]})) || procs=(sftc-sil sftc-ecu sftc-plant sftc-can-proxy)
sil=$bin/sftc-sil
rm -rf "$work" && mkdir -p "$work"
ms() { date +%s%3N; }
alive() {  # running or stopped, not a zombie waiting for a reaper
  local st; st=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) || return 1
  [[ -n $st && $st != Z && $st != X ]]
}
bad=0
log_ok() {  # whole and parseable to the last line (python-can's reader when installed)
  local f=$1
  [[ -f $f ]] || return 0
  [[ -s $f ]] || return 0
  [[ "$(tail -c1 "$f" | od -An -c | tr -d ' ')" == '\n' ]] || return 1
  python3 - "$f" <<'PY'
import re, sys
pat = re.compile(r"^\(\d+\.\d{6}\) \w+ [0-9A-F]{3,8}#(#[0-9A-F])?[0-9A-F]*$")
n = 0
for line in open(sys.argv[1]):
    if not pat.match(line.rstrip("\n")):
        sys.exit(1)
    n += 1
try:
    import can
    m = sum(1 for _ in can.CanutilsLogReader(sys.argv[1]))
    sys.exit(0 if m == n else 1)
except ImportError:
    pass
PY
}
for proc in "${procs[@]}"; do
  times=() rc_hist="" orphans=0 torn=0 zero=0 early=0 slow=0
  for ((i = 0; i < trials; i++)); do
    port=$((20000 + (RANDOM % 2000) * 8))
    d=$work/$proc-$i
    extra=()
    [[ $proc == sftc-can-proxy ]] && extra=(--inject "drop:status@100000-100001")
    setsid "$sil" run --scenario synchronous-faults --controller apid-smc --duration 40 \
      --bus "udp:$port" --out "$d" "${extra[@]}" >/dev/null 2>"$d.err" &
    hp=$!
    target=""
    if [[ $proc == sftc-sil ]]; then target=$hp; else
      for _ in $(seq 100); do
        target=$(pgrep -P "$hp" -x "$proc" | head -1); [[ -n $target ]] && break; sleep 0.02
      done
    fi
    sigs=(KILL TERM INT STOP); [[ $proc == sftc-sil ]] && sigs=(KILL TERM INT)
    sig=${sigs[RANDOM % ${#sigs[@]}]}
    sleep "0.$((1 + RANDOM % 14))"
    if [[ -z $target ]] || ! kill -0 "$target" 2>/dev/null; then
      early=$((early + 1)); wait "$hp" 2>/dev/null; continue
    fi
    kids=$(pgrep -s "$hp" | grep -vx "$hp" | tr '\n' ' ')
    t0=$(ms); kill -"$sig" "$target"
    if [[ $proc == sftc-sil && $sig == KILL ]]; then
      wait "$hp" 2>/dev/null; rc=137
      while [[ -n "$(for k in $kids; do alive "$k" && echo "$k"; done)" ]]; do
        (($(ms) - t0 > 5000)) && break; sleep 0.01
      done
    else
      while kill -0 "$hp" 2>/dev/null; do (($(ms) - t0 > 10000)) && break; sleep 0.01; done
      if kill -0 "$hp" 2>/dev/null; then kill -9 -"$hp"; fi
      wait "$hp"; rc=$?
    fi
    dt=$(($(ms) - t0)); times+=("$dt")
    ((dt > 2000)) && slow=$((slow + 1))
    [[ $rc == 0 ]] && zero=$((zero + 1))
    rc_hist+="$rc "
    [[ -n ${VERBOSE:-} ]] && echo "  $proc $sig after ${dt} ms: exit $rc; $(tail -1 "$d.err")" >&2
    sleep 0.5
    left=$(for k in $(pgrep -s "$hp" 2>/dev/null; pgrep -f "udp:$port( |$)"); do alive "$k" && echo "$k"; done)
    if [[ -n "$left" ]]; then orphans=$((orphans + 1)); kill -9 $left 2>/dev/null; fi
    log_ok "$d/bus.log" || torn=$((torn + 1))
    rm -rf "$d"
  done
  n=${#times[@]}
  if ((n > 0)); then
    sorted=$(printf '%s\n' "${times[@]}" | sort -n)
    p50=$(echo "$sorted" | sed -n "$(((n + 1) / 2))p"); max=$(echo "$sorted" | tail -1)
  else p50=-; max=-; fi
  codes=$(echo "$rc_hist" | tr ' ' '\n' | grep -v '^$' | sort | uniq -c | awk '{printf "%s x%s, ", $2, $1}')
  echo "$proc: $n trials (+$early ended before the signal): end after signal p50 ${p50} ms max ${max} ms," \
       "$slow over 2 s; exit codes ${codes%, }; exit 0: $zero; orphans: $orphans; torn bus.log: $torn"
  ((slow + zero + orphans + torn > 0)) && bad=1
done
exit $bad
