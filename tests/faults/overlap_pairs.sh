#!/usr/bin/env bash
# Concurrent runs on overlapping udp ranges (issue 12 goal): PAIRS times, two lockstep runs on
# udp:P and udp:P+2 (sharing P+2, P+3) at once. No run may exit 0 with a trace that differs from
# its solo run; a run may be refused (bus full, exit != 0).
#   overlap_pairs.sh BIN_DIR WORKDIR PAIRS
set -uo pipefail
bin=$1 work=$2 pairs=$3
sil=$bin/sftc-sil
rm -rf "$work" && mkdir -p "$work"
args=(run --scenario synchronous-faults --seed 2 --controller apid-smc --duration 1)
"$sil" "${args[@]}" --bus inproc --out "$work/solo" >/dev/null 2>&1 || { echo "solo run failed"; exit 1; }
same=0 refused=0 wrong=0 foreign=0
for ((i = 0; i < pairs; i++)); do
  p=$((20000 + (RANDOM % 4000) * 8))
  "$sil" "${args[@]}" --bus "udp:$p" --out "$work/a" >/dev/null 2>"$work/a.err" & a=$!
  "$sil" "${args[@]}" --bus "udp:$((p + 2))" --out "$work/b" >/dev/null 2>"$work/b.err" & b=$!
  wait $a; ra=$?; wait $b; rb=$?
  for x in a b; do
    r=$ra; [[ $x == b ]] && r=$rb
    if [[ $r != 0 ]]; then refused=$((refused + 1))
    elif cmp -s "$work/solo/trace.csv" "$work/$x/trace.csv"; then same=$((same + 1))
    else wrong=$((wrong + 1)); cp -r "$work/$x" "$work/wrong-$i-$x"; fi
    n=$(grep -o '[0-9]* of another session' "$work/$x.err" | awk '{s += $1} END {print s + 0}')
    foreign=$((foreign + n))
  done
done
echo "$pairs overlapping pairs: $same runs exit 0 with the solo trace, $refused refused (exit != 0)," \
     "$wrong exit 0 with a different trace; $foreign foreign datagrams dropped in all"
((wrong == 0))
