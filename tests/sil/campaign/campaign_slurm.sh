#!/bin/sh
# The same >= 200-run campaign locally and as a Slurm job array on a one-node Slurm
# (tools/slurm-local.sh): the merged report is the local one byte for byte (timing line aside).
# First a SIGKILLed `slurm-local.sh run` leaves its daemons running: the next one must stop them
# (they hold the fixed ports) and start.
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
state=${SFTC_SLURM_LOCAL_STATE:-/tmp/sftc-slurm-local-$(id -u)}
"$src/tools/slurm-local.sh" run -- sleep 600 >stale.out 2>stale.err &
stale=$!
i=0
until pgrep -P "$stale" -xf "sleep 600" >/dev/null; do  # (not start's own short sleeps)
  if ! kill -0 "$stale" 2>/dev/null; then
    rc=0; wait "$stale" || rc=$?
    cat stale.err
    [ "$rc" -eq 77 ] && { echo "SKIP: Slurm cannot start here"; exit 77; }
    echo "FAIL: slurm-local.sh run exited $rc"; exit 1
  fi
  i=$((i + 1)); [ "$i" -lt 1200 ] || { echo "FAIL: slurm-local did not come up in 120 s"; exit 1; }
  sleep 0.1
done
old_ctld=$(awk '$1 == "slurmctld" {print $2}' "$state/pids")
sleeper=$(pgrep -P "$stale" -xf "sleep 600")
kill -9 "$stale"; kill "$sleeper" 2>/dev/null || true; wait "$stale" 2>/dev/null || true
[ "$(cat "/proc/$old_ctld/comm" 2>/dev/null)" = slurmctld ] || {
  echo "FAIL: the SIGKILLed instance's slurmctld is not running (nothing to test)"; exit 1; }
"$src/tools/slurm-local.sh" run -- "$sil" campaign c.toml --out slurm --slurm --tasks 4 --no-plots \
  2>slurm.err || { rc=$?; cat slurm.err; exit "$rc"; }
grep -v '^Timing:' local/report.md > a.md; grep -v '^Timing:' slurm/report.md > b.md
cmp a.md b.md || { diff a.md b.md | head; echo "FAIL: the Slurm report differs"; exit 1; }
grep -q 'stopping the daemons of an earlier instance' slurm.err || {
  cat slurm.err; echo "FAIL: the earlier instance's daemons were not stopped"; exit 1; }
[ "$(cat "/proc/$old_ctld/comm" 2>/dev/null)" != slurmctld ] || {
  echo "FAIL: the earlier slurmctld ($old_ctld) still runs"; exit 1; }
echo "ok: $runs runs; the Slurm job array's merged report equals the local one; a SIGKILLed" \
  "slurm-local's daemons were stopped by the next start"
