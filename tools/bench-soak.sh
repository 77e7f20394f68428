#!/usr/bin/env bash
# Soak benchmark of a long lockstep run over udp (issue 12): one `sftc-sil run` of the nominal
# scenario, --duration S simulated seconds (the goal's soak: --duration 3600), or sized from a 5 s
# probe run to --wall seconds of wall time (default 3600), sampling every process's resident memory
# (VmRSS, and its high-water mark VmHWM) every --every seconds (default 5). Prints each process's
# peak RSS in the first --ref seconds (default 60) and over the whole run; exit 1 if any grew >10 %.
#   tools/bench-soak.sh [--duration S | --wall S] [--every S] [--ref S] [--port P] [--build DIR]
set -euo pipefail
wall=3600 port=47700 build=build/default duration='' every=5 ref=60
while [ $# -gt 0 ]; do
  case $1 in
    --duration) duration=$2; shift 2;;
    --every) every=$2; shift 2;;
    --ref) ref=$2; shift 2;;
    --wall) wall=$2; shift 2;;
    --port) port=$2; shift 2;;
    --build) build=$2; shift 2;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0;;
    *) echo "bench-soak: unknown argument '$1' (see --help)" >&2; exit 2;;
  esac
done
[[ $ref =~ ^[0-9]+$ && $ref -ge 1 ]] || { echo "bench-soak: --ref needs whole seconds >= 1" >&2; exit 2; }
[[ $every =~ ^[0-9]+$ && $every -ge 1 ]] || { echo "bench-soak: --every needs whole seconds >= 1" >&2; exit 2; }
[[ -z $duration || $duration =~ ^[0-9]+$ ]] || { echo "bench-soak: --duration needs whole seconds" >&2; exit 2; }
[[ $wall =~ ^[0-9]+$ && $wall -gt $ref ]] || { echo "bench-soak: --wall needs whole seconds > --ref ($ref, the reference)" >&2; exit 2; }
cd "$(dirname "$0")/.."
sil="$build/bin/sftc-sil"
[[ -x $sil ]] || { echo "bench-soak: $sil not built (cmake --build --preset default)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
if [[ -z $duration ]]; then
  # Probe: how many simulated seconds one wall second holds here, now.
  t0=$(date +%s.%N)
  "$sil" run --scenario nominal --controller apid-smc --duration 5 --bus "udp:$port" --out "$out/probe" >/dev/null 2>&1
  t1=$(date +%s.%N)
  duration=$(python3 -c "print(max(60, round(5 * $wall / ($t1 - $t0))))")
  echo "bench-soak: ${duration} s simulated (~${wall} s wall) on udp:$port; memory sampled every ${every} s ..." >&2
else
  echo "bench-soak: ${duration} s simulated on udp:$port; memory sampled every ${every} s ..." >&2
fi
"$sil" run --scenario nominal --controller apid-smc --duration "$duration" --bus "udp:$port" \
  --out "$out/run" >"$out/stdout.txt" 2>"$out/stderr.txt" &
harness=$!
start=$(date +%s)
samples=${SOAK_SAMPLES:-$out/samples.txt}  # SOAK_SAMPLES=FILE keeps the samples (written as they come)
: >"$samples"
while kill -0 "$harness" 2>/dev/null; do
  now=$(($(date +%s) - start))
  for pid in $harness $(pgrep -P "$harness" || true); do
    name=$(cat "/proc/$pid/comm" 2>/dev/null) || continue
    # VmHWM: the peak between samples too (the harness's last moments, reading the trace back).
    rss=$(awk '/^VmRSS:/ {r=$2} /^VmHWM:/ {h=$2} END {if (r != "") print r, h}' "/proc/$pid/status" 2>/dev/null) || continue
    [[ -n $rss ]] && echo "$now $name $rss" >>"$samples"
  done
  sleep "$every"
done
rc=0
wait "$harness" || rc=$?
[[ $rc -eq 0 ]] || { echo "bench-soak: the run failed (exit $rc):" >&2; tail -5 "$out/stderr.txt" >&2; exit 1; }
python3 - "$samples" "$ref" <<'PY'
import collections, sys
ref = int(sys.argv[2])
first, peak, last_t = collections.defaultdict(int), collections.defaultdict(int), 0
for line in open(sys.argv[1]):
    t, name, kb, hwm = line.split()
    t, kb, hwm = int(t), int(kb), int(hwm)
    last_t = max(last_t, t)
    peak[name] = max(peak[name], kb, hwm)
    if t <= ref:
        first[name] = max(first[name], kb, hwm)
ok = True
print(f"{'process':<16} {f'peak RSS, first {ref} s [MB]':>26} {'peak RSS, whole run [MB]':>26} {'ratio':>7}  goal <= 1.10 (over {last_t} s wall)")
for name in sorted(peak):
    if first[name] == 0:
        continue
    ratio = peak[name] / first[name]
    ok &= ratio <= 1.10
    print(f"{name:<16} {first[name] / 1024:>26.1f} {peak[name] / 1024:>26.1f} {ratio:>7.3f}  {'ok' if ratio <= 1.10 else 'MISSED'}")
sys.exit(0 if ok else 1)
PY
