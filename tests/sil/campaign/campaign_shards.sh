#!/bin/sh
# A campaign in 3 shards, merged, gives the one-machine report byte for byte (timing line aside);
# a campaign killed mid-way finishes with --resume and runs no run twice; a campaign file with a key
# of 100 000 dotted parts fails at FILE:LINE:COL with exit 2 before any run (no stack overflow);
# --no-traces writes no trace.csv where the shorthand flags would keep seed 1's.
# Usage: campaign_shards.sh SFTC_SIL WORKDIR
set -eu
sil=$1; work=$2
rm -rf "$work"; mkdir -p "$work"; cd "$work"
{ printf 'scenarios = ["nominal"]\ncontrollers = ["passive"]\nx'
  i=0; while [ $i -lt 1000 ]; do printf '.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x.x'; i=$((i + 1)); done
  printf ' = 1\n'; } > deep.toml
rc=0; "$sil" campaign deep.toml --out deep --no-plots --no-progress 2>deep.err || rc=$?
[ "$rc" -eq 2 ] || { cat deep.err; echo "FAIL: a deep key gave exit $rc, not 2"; exit 1; }
grep -q '^error: deep.toml:3:1: a key of more than 64 dotted parts' deep.err || {
  cat deep.err; echo "FAIL: no FILE:LINE:COL for the deep key"; exit 1; }
[ ! -e deep ] || { echo "FAIL: a run started (deep/ exists) despite the bad file"; exit 1; }
for t in kept none; do
  flag=; [ $t = none ] && flag=--no-traces
  "$sil" campaign --scenarios nominal --controllers passive --quick --no-plots --no-progress \
    --jobs 1 --out "traces-$t" $flag 2>/dev/null
done
[ -n "$(find traces-kept -name trace.csv)" ] || { echo "FAIL: the flags kept no trace"; exit 1; }
[ -z "$(find traces-none -name trace.csv)" ] || { echo "FAIL: --no-traces kept a trace"; exit 1; }
cat > c.toml <<'TOML'
scenarios = ["nominal", "fault-rl", "synchronous-faults", "iso-c-20"]
controllers = ["passive", "apid-smc", "smc"]
seeds = "3..6"
duration_s = 1.0
[sweep]
"apid.kp0" = [13210, 9000]
TOML
"$sil" campaign c.toml --out local --no-plots --no-progress 2>local.err
for k in 1 2 3; do "$sil" campaign c.toml --out "s$k" --shard "$k/3" --no-progress 2>/dev/null; done
"$sil" campaign merge s1 s2 s3 --out merged --no-plots 2>/dev/null
grep -v '^Timing:' local/report.md > a.md; grep -v '^Timing:' merged/report.md > b.md
cmp a.md b.md || { diff a.md b.md | head -20; echo "FAIL: merged report differs"; exit 1; }
grep -q '^## Failing runs' a.md || { echo "FAIL: no failing-runs section"; exit 1; }
planned=$(sqlite3 local/campaign.sqlite 'select count(*) from runs')
# Kill a worker mid-campaign (SIGKILL: no chance to clean up), then resume.
"$sil" campaign c.toml --out killed --no-plots --no-progress --jobs 1 2>/dev/null &
pid=$!
# (The worker holds its results file locked; its metrics.json files show how far it is.)
until [ "$(find killed/runs -name metrics.json 2>/dev/null | wc -l)" -ge 5 ]; do sleep 0.02; done
kill -9 "$pid"; wait "$pid" 2>/dev/null || true
before=$(sqlite3 killed/results/shard-1-of-1.sqlite 'select count(*) from runs')
[ "$before" -lt "$planned" ] || { echo "FAIL: the worker finished before the kill"; exit 1; }
"$sil" campaign c.toml --out killed --resume --no-plots --no-progress 2>resume.err
grep -q "$before had results, $((planned - before)) run now" resume.err || {
  cat resume.err; echo "FAIL: resume did not run exactly the missing runs"; exit 1; }
grep -v '^Timing:' killed/report.md > c.md
cmp a.md c.md || { echo "FAIL: resumed report differs"; exit 1; }
echo "ok: $planned runs; merged and resumed (killed at $before) reports identical"
