#!/usr/bin/env bash
# Log-reader benchmark (issue 14): generates N-frame logs (70 % classic, 30 % FD, ~2 % remote,
# ~2 % error frames) as candump, converts them with sftc-replay to ASC and BLF, and reports the
# median of 3 full reads by `sftc-replay info` against python-can's LogReader / BLFReader
# (Debian's python3-can, /usr/bin/python3) on the same files, plus our peak RSS (/usr/bin/time -v)
# at N and at 10 N frames. Usage: tools/bench-logs.sh [BUILD_DIR (build/default)] [N (1000000)]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/default}
n=${2:-1000000}
replay=$build/bin/sftc-replay
work=$build/bench-logs
mkdir -p "$work"
py=/usr/bin/python3
gen() {  # N OUT
  "$py" - "$1" "$2" <<'PY'
import random, sys
n, out = int(sys.argv[1]), sys.argv[2]
r = random.Random(1)
t = 1700000000.0
with open(out, "w") as f:
    for i in range(n):
        t += 0.0001
        k = r.random()
        if k < 0.02:
            f.write("(%.6f) vcan0 20000080#0000000000000000\n" % t)
        elif k < 0.04:
            f.write("(%.6f) vcan0 %03X#R%d\n" % (t, r.randrange(0x800), r.randrange(9)))
        elif k < 0.70:
            d = bytes(r.randrange(256) for _ in range(r.randrange(9)))
            f.write("(%.6f) vcan0 %03X#%s\n" % (t, r.randrange(0x800), d.hex().upper()))
        else:
            d = bytes(r.randrange(256) for _ in range(r.choice([0, 1, 8, 12, 16, 24, 32, 48, 64])))
            f.write("(%.6f) vcan1 %08X##%d%s\n" % (t, r.randrange(1 << 29), r.choice([0, 1, 3]), d.hex().upper()))
PY
}
median3() { sort -n | sed -n 2p; }
ours() {  # FILE -> seconds
  for _ in 1 2 3; do
    s=$(date +%s.%N); "$replay" info "$1" >/dev/null; e=$(date +%s.%N)
    echo "$e - $s" | bc
  done | median3
}
theirs() {  # FILE -> seconds
  for _ in 1 2 3; do
    "$py" - "$1" <<'PY'
import sys, time
import can
path = sys.argv[1]
t = time.perf_counter()
reader = can.BLFReader(path) if path.endswith(".blf") else can.LogReader(path)
n = sum(1 for _ in reader)
print(f"{time.perf_counter() - t:.3f}")
PY
  done | median3
}
rss() { /usr/bin/time -v "$replay" info "$1" 2>&1 >/dev/null | awk '/Maximum resident/ {printf "%.1f", $6 / 1024}'; }
for size in "$n" "$((10 * n))"; do
  base=$work/bench-$size
  [ -s "$base.log" ] || gen "$size" "$base.log"
  [ -s "$base.asc" ] || "$replay" convert "$base.log" "$base.asc"
  [ -s "$base.blf" ] || "$replay" convert "$base.log" "$base.blf"
  [ -s "$base.log.gz" ] || gzip -k1 "$base.log"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores"
printf "%-8s %10s %12s %12s %8s %10s %10s\n" format frames "ours [s]" "python-can" speedup "RSS N MB" "RSS 10N MB"
for fmt in log asc blf log.gz; do
  f=$work/bench-$n.$fmt
  a=$(ours "$f")
  if [ "$fmt" = log.gz ]; then b="-"; speed="-"; else b=$(theirs "$f"); speed=$(echo "scale=1; $b / $a" | bc); fi
  printf "%-8s %10s %12s %12s %8s %10s %10s\n" "$fmt" "$n" "$a" "$b" "${speed}x" "$(rss "$f")" \
    "$(rss "$work/bench-$((10 * n)).$fmt")"
done
