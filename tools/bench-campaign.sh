#!/usr/bin/env bash
# Campaign overhead and memory (issue 13's goals): CPU time per simulation of a campaign against
# the in-process benchmark (sftc_bench_in_process, the same simulations without the campaign),
# and peak RSS of a 1 000- and a 10 000-run campaign.
# Usage: tools/bench-campaign.sh [BUILD_DIR] [DURATION_S]   (default build/default, 10 s runs)
set -euo pipefail
build=${1:-build/default}; duration=${2:-10}
sil=$build/bin/sftc-sil; bench=$build/tests/sftc_bench_in_process
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cpu() { awk -F': ' '/User time/{u=$2} /System time/{s=$2} END{printf "%.2f", u+s}' "$1"; }
rss() { awk -F': ' '/Maximum resident/{printf "%.0f", $2/1024}' "$1"; }
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
# The benchmark: 6 configurations x 15 runs of 10 s (90 simulations, 900 simulated s).
/usr/bin/time -v "$bench" 15 >"$work/bench.txt" 2>"$work/bench.time"
bench_per_sim_s=$(awk -v c="$(cpu "$work/bench.time")" 'BEGIN{printf "%.5f", c/900}')
# A campaign of the same kind: uncertain vehicles, passive + apid-smc; a cell simulates each once
# (the passive run is its own reference): one simulation per run.
mk() { printf 'scenarios = ["uncertain"]\ncontrollers = ["passive", "apid-smc"]\nseeds = "1..%s"\nduration_s = %s\n' "$1" "$2" >"$work/c$1.toml"; }
mk 100 "$duration"
/usr/bin/time -v "$sil" campaign "$work/c100.toml" --out "$work/o200" --jobs 1 --no-plots --no-progress 2>"$work/c200.time"
camp_per_sim_s=$(awk -v c="$(cpu "$work/c200.time")" -v d="$duration" 'BEGIN{printf "%.5f", c/(200*d)}')
echo "CPU per simulated second: benchmark $bench_per_sim_s s, campaign (200 runs, 1 thread) $camp_per_sim_s s," \
     "overhead $(awk -v a="$camp_per_sim_s" -v b="$bench_per_sim_s" 'BEGIN{printf "%+.1f %%", 100*(a/b-1)}')"
# Memory: 1 000 and 10 000 runs of 1 s on 2 threads.
for n in 500 5000; do
  mk "$n" 1
  /usr/bin/time -v "$sil" campaign "$work/c$n.toml" --out "$work/o$n" --jobs 2 --no-plots --no-progress 2>"$work/m$n.time"
  echo "$((2 * n)) runs of 1 s, 2 threads: peak RSS $(rss "$work/m$n.time") MB, wall $(awk -F': ' '/Elapsed/{print $2}' "$work/m$n.time"), CPU $(cpu "$work/m$n.time") s"
done
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
