#!/usr/bin/env bash
# Campaign overhead and memory (issue 13's goals).
# Overhead: the same simulations with and without the campaign, both pinned to one core, run
# interleaved back to back REPS times: `sftc_bench_in_process campaign uncertain 1 SEEDS DURATION`
# (each seed's passive and apid-smc runs, in-process, nothing else) against `sftc-sil campaign` of
# uncertain × {passive, apid-smc} over the same seeds and duration on 1 thread (the passive run is
# the cell's reference: one simulation per run). Reports CPU time (user+sys) of each process,
# their medians and the ratio, and the load average. Both run with the same malloc tunables
# (ALLOC, default: no trimming, no mmap below 32 MB): with glibc's defaults the benchmark's main
# thread unmaps each run's trace and faults it back in (~18 000 page faults per 20 runs, 10 % of its
# CPU), while the campaign's worker thread keeps its arena; ALLOC=default measures without.
# Memory: peak RSS of a 1 000- and a 10 000-run campaign (1 s runs, 2 threads, glibc defaults).
# Usage: tools/bench-campaign.sh [BUILD_DIR] [DURATION_S] [SEEDS] [REPS] [CPU]
#        (defaults build/default, 10 s runs, 100 seeds = 200 runs, 5 repetitions, core 0;
#         MEMORY=0 skips the memory part, OVERHEAD=0 the overhead part)
set -euo pipefail
alloc=(env)
[ "${ALLOC:-}" = default ] ||
  alloc=(env "GLIBC_TUNABLES=${ALLOC:-glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=4294967295}")
build=${1:-build/default}; duration=${2:-10}; seeds=${3:-100}; reps=${4:-5}; core=${5:-0}
sil=$build/bin/sftc-sil; bench=$build/tests/sftc_bench_in_process
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cpu() { awk -F': ' '/User time/{u=$2} /System time/{s=$2} END{printf "%.2f", u+s}' "$1"; }
rss() { awk -F': ' '/Maximum resident/{printf "%.1f", $2/1024}' "$1"; }
median() { sort -g | awk '{v[NR]=$1} END{printf "%.2f", NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
mk() { printf 'scenarios = ["uncertain"]\ncontrollers = ["passive", "apid-smc"]\nseeds = "1..%s"\nduration_s = %s\n' "$1" "$2" >"$work/c$1.toml"; }
echo "load: $(cut -d' ' -f1-3 /proc/loadavg); overhead runs under: ${alloc[*]}"
if [ "${OVERHEAD:-1}" != 0 ]; then
  mk "$seeds" "$duration"
  : >"$work/b.cpu"; : >"$work/c.cpu"
  for i in $(seq 1 "$reps"); do
    /usr/bin/time -v "${alloc[@]}" taskset -c "$core" "$bench" campaign uncertain 1 "$seeds" "$duration" \
      >"$work/b.out" 2>"$work/b$i.time"
    /usr/bin/time -v "${alloc[@]}" taskset -c "$core" "$sil" campaign "$work/c$seeds.toml" --out "$work/o" \
      --jobs 1 --no-plots --no-progress 2>"$work/c$i.time"
    b=$(cpu "$work/b$i.time"); c=$(cpu "$work/c$i.time")
    echo "$b" >>"$work/b.cpu"; echo "$c" >>"$work/c.cpu"
    echo "  pass $i: in-process $b s, campaign $c s CPU (load $(cut -d' ' -f1 /proc/loadavg))"
  done
  bm=$(median <"$work/b.cpu"); cm=$(median <"$work/c.cpu")
  echo "overhead ($((2 * seeds)) runs of $duration s, one core, median of $reps interleaved):" \
       "in-process $bm s, campaign $cm s CPU, ratio $(awk -v a="$cm" -v b="$bm" 'BEGIN{printf "%.3f (%+.1f %%)", a/b, 100*(a/b-1)}')"
fi
if [ "${MEMORY:-1}" != 0 ]; then
  for n in 500 5000; do
    mk "$n" 1
    /usr/bin/time -v "$sil" campaign "$work/c$n.toml" --out "$work/o$n" --jobs 2 --no-plots --no-progress 2>"$work/m$n.time"
    echo "$((2 * n)) runs of 1 s, 2 threads: peak RSS $(rss "$work/m$n.time") MB, wall $(awk -F': ' '/Elapsed/{print $2}' "$work/m$n.time"), CPU $(cpu "$work/m$n.time") s"
  done
fi
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
