#!/bin/sh
# Every run of a campaign (its cell's road sampled once, its references shared, rows streamed
# where no trace is kept) writes the very metrics.json and trace.csv bytes that the single
# `sftc-sil run` of its reproduce line writes: paper and ISO roads, conventional and passive
# reused, a fault scenario (kept traces, recovery against the nominal run), two workers.
# Usage: campaign_single.sh SFTC_SIL WORKDIR
set -eu
sil=$1; work=$2
rm -rf "$work"; mkdir -p "$work"; cd "$work"
cat > c.toml <<'TOML'
scenarios = ["uncertain", "iso-c-20", "fault-rl"]
controllers = ["passive", "conventional", "apid-smc", "smc"]
seeds = "3..4"
duration_s = 1.0
[keep]
traces = ["apid-smc/iso-c-20/*", "smc/fault-rl/seed-3"]
TOML
"$sil" campaign c.toml --out out --no-plots --no-progress --jobs 2 >/dev/null 2>campaign.err || {
  cat campaign.err; echo "FAIL: the campaign failed"; exit 1; }
sqlite3 out/campaign.sqlite 'select run_id, reproduce from runs order by ord' > runs.txt
n=0
while IFS='|' read -r id cmd; do
  n=$((n + 1))
  # shellcheck disable=SC2086  # the reproduce line's words
  "$sil" ${cmd#sftc-sil } --out "single/$id" >/dev/null 2>&1 || { echo "FAIL: $cmd"; exit 1; }
  cmp "single/$id/metrics.json" "out/runs/$id/metrics.json" || {
    diff "single/$id/metrics.json" "out/runs/$id/metrics.json" | head; echo "FAIL: $id metrics"; exit 1; }
  if [ -f "out/runs/$id/trace.csv" ]; then
    cmp "single/$id/trace.csv" "out/runs/$id/trace.csv" || { echo "FAIL: $id trace"; exit 1; }
  fi
done < runs.txt
[ "$n" -eq 24 ] || { echo "FAIL: $n runs in the campaign, 24 planned"; exit 1; }
[ "$(find out/runs -name trace.csv | wc -l)" -eq 3 ] || { echo "FAIL: not the 3 kept traces"; exit 1; }
echo "ok: $n campaign runs byte-identical to their single runs (3 traces)"
