#!/bin/sh
# The same >= 200-run campaign locally and as a Slurm job array on a one-node Slurm
# (tools/slurm-local.sh): the merged report is the local one byte for byte (timing line aside).
# Exit 77 (skipped) where Slurm cannot start. Usage: campaign_slurm.sh SFTC_SIL SOURCE_DIR WORKDIR
set -eu
sil=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work"
cat > c.toml <<'TOML'
scenarios = ["nominal", "fault-rl", "synchronous-faults", "iso-c-20"]
controllers = ["passive", "apid-smc", "smc"]
seeds = "1..25"
duration_s = 0.5
TOML
"$sil" campaign c.toml --out local --no-plots --no-progress 2>local.err
runs=$(sqlite3 local/campaign.sqlite 'select count(*) from runs')
[ "$runs" -ge 200 ] || { echo "FAIL: only $runs runs"; exit 1; }
"$src/tools/slurm-local.sh" run -- "$sil" campaign c.toml --out slurm --slurm --tasks 4 --no-plots \
  2>slurm.err || { rc=$?; cat slurm.err; exit "$rc"; }
grep -v '^Timing:' local/report.md > a.md; grep -v '^Timing:' slurm/report.md > b.md
cmp a.md b.md || { diff a.md b.md | head; echo "FAIL: the Slurm report differs"; exit 1; }
echo "ok: $runs runs; the Slurm job array's merged report equals the local one"
