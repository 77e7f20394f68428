#!/usr/bin/env bash
# Soak benchmark of a long lockstep run over udp (issue 12): one `sftc-sil run` of the nominal
# scenario for --wall seconds of wall time (default 3600; the simulated duration is sized from a
# 5 s probe run), sampling every process's resident memory (VmRSS) every 5 s. Prints each process's
# peak RSS in the first minute and over the whole run; exit 1 if any grew by more than 10 %.
#   tools/bench-soak.sh [--wall S] [--port P] [--build DIR]
set -euo pipefail
wall=3600 port=47700 build=build/default
while [ $# -gt 0 ]; do
  case $1 in
    --wall) wall=$2; shift 2;;
    --port) port=$2; shift 2;;
    --build) build=$2; shift 2;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0;;
    *) echo "bench-soak: unknown argument '$1' (see --help)" >&2; exit 2;;
  esac
done
[[ $wall =~ ^[0-9]+$ && $wall -ge 70 ]] || { echo "bench-soak: --wall needs whole seconds >= 70 (one minute is the reference)" >&2; exit 2; }
cd "$(dirname "$0")/.."
sil="$build/bin/sftc-sil"
[[ -x $sil ]] || { echo "bench-soak: $sil not built (cmake --build --preset default)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Probe: how many simulated seconds one wall second holds here, now.
t0=$(date +%s.%N)
"$sil" run --scenario nominal --controller apid-smc --duration 5 --bus "udp:$port" --out "$out/probe" >/dev/null 2>&1
t1=$(date +%s.%N)
duration=$(python3 -c "print(max(60, round(5 * $wall / ($t1 - $t0))))")
echo "bench-soak: ${duration} s simulated (~${wall} s wall) on udp:$port; memory sampled every 5 s ..." >&2
"$sil" run --scenario nominal --controller apid-smc --duration "$duration" --bus "udp:$port" \
  --out "$out/run" >"$out/stdout.txt" 2>"$out/stderr.txt" &
harness=$!
start=$(date +%s)
: >"$out/samples.txt"
while kill -0 "$harness" 2>/dev/null; do
  now=$(($(date +%s) - start))
  for pid in $harness $(pgrep -P "$harness" || true); do
    name=$(cat "/proc/$pid/comm" 2>/dev/null) || continue
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null) || continue
    [[ -n $rss ]] && echo "$now $name $rss" >>"$out/samples.txt"
  done
  sleep 5
done
rc=0
wait "$harness" || rc=$?
[[ $rc -eq 0 ]] || { echo "bench-soak: the run failed (exit $rc):" >&2; tail -5 "$out/stderr.txt" >&2; exit 1; }
python3 - "$out/samples.txt" <<'PY'
import collections, sys
first, peak, last_t = collections.defaultdict(int), collections.defaultdict(int), 0
for line in open(sys.argv[1]):
    t, name, kb = line.split()
    t, kb = int(t), int(kb)
    last_t = max(last_t, t)
    peak[name] = max(peak[name], kb)
    if t <= 60:
        first[name] = max(first[name], kb)
ok = True
print(f"{'process':<16} {'peak RSS, 1st min [MB]':>24} {'peak RSS, whole run [MB]':>26} {'ratio':>7}  goal <= 1.10 (over {last_t} s)")
for name in sorted(peak):
    if first[name] == 0:
        continue
    ratio = peak[name] / first[name]
    ok &= ratio <= 1.10
    print(f"{name:<16} {first[name] / 1024:>24.1f} {peak[name] / 1024:>26.1f} {ratio:>7.3f}  {'ok' if ratio <= 1.10 else 'MISSED'}")
sys.exit(0 if ok else 1)
PY
