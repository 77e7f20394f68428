#!/usr/bin/env bash
# The speed a user feels (issue 15's goal table), in one run: each figure as the median of N runs
# (default 5) beside its goal.
#   tools/bench.sh [--runs N] [--port P] [--build DIR] [--bin DIR]   (exit 1 if a goal is missed)
# Figures: `sftc-sil run --scenario nominal --controller apid-smc --bus udp:P` whole command (10 s
# scenario) as x real time; the lockstep loop alone over udp (the plant's own "x real time"
# line); `sftc-sil run` in process, whole command; campaign throughput per core
# (`sftc-sil campaign --scenarios uncertain --quick --no-plots --no-traces --jobs 1`, runs / wall second).
# Quiet machine wanted: it prints the load average before and after, and each command's CPU
# time (user + sys, all its processes), which other load changes least.
set -euo pipefail
runs=5 port=47900 build=build/default bin=
while [ $# -gt 0 ]; do
  case $1 in
    --runs) runs=$2; shift 2;;
    --port) port=$2; shift 2;;
    --build) build=$2; shift 2;;
    --bin) bin=$2; shift 2;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0;;
    *) echo "bench: unknown argument '$1' (see --help)" >&2; exit 2;;
  esac
done
cd "$(dirname "$0")/.."
bin=${bin:-$build/bin}
[ -x "$bin/sftc-sil" ] || { echo "bench: no $bin/sftc-sil (build first)" >&2; exit 2; }
/usr/bin/python3 - "$bin" "$runs" "$port" <<'PY'
import os, re, resource, statistics, subprocess, sys, tempfile, time
bin_dir, runs, port = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
sil = os.path.join(bin_dir, "sftc-sil")
work = tempfile.mkdtemp(prefix="sftc-bench-")
cpu = {}  # figure -> CPU seconds (user + sys of the command and its children) per run
def cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime
def timed(args, figure=None):
    t0, c0 = time.perf_counter(), cpu_s()
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if figure:
        cpu.setdefault(figure, []).append(cpu_s() - c0)
    if p.returncode != 0:
        sys.exit(f"bench: {' '.join(args)} failed ({p.returncode}):\n{p.stderr}")
    return wall, p.stdout + p.stderr
duration_s = 10.0
print(f"bench: {runs} runs per figure, medians; load average before: {os.getloadavg()}")
udp_whole, udp_loop, inproc_whole, campaign = [], [], [], []
for i in range(runs):
    wall, out = timed([sil, "run", "--scenario", "nominal", "--controller", "apid-smc",
                       "--bus", f"udp:{port + 8 * (i % 4)}", "--out", f"{work}/udp"], "udp")
    udp_whole.append(duration_s / wall)
    m = re.search(r"sftc-plant: .* simulated in ([0-9.e+-]+) s \(([0-9.e+-]+)x real time\)", out)
    udp_loop.append(float(m.group(2)))
    wall, _ = timed([sil, "run", "--scenario", "nominal", "--controller", "apid-smc",
                     "--out", f"{work}/inproc"], "inproc")
    inproc_whole.append(duration_s / wall)
for i in range(runs):
    wall, out = timed([sil, "campaign", "--scenarios", "uncertain", "--quick", "--no-plots", "--no-traces",
                       "--jobs", "1", "--out", f"{work}/campaign"], "campaign")
    n = int(re.search(r"campaign: (\d+) runs", out).group(1))
    campaign.append(n / wall)
    cpu["campaign"][-1] /= n  # per run
rows = [
    ("sftc-sil run ... --bus udp:PORT, whole command, 10 s [x real time]", udp_whole, 20, 40, "udp"),
    ("lockstep loop alone over udp [x real time]", udp_loop, 30, 60, None),
    ("sftc-sil run in process, whole command [x real time]", inproc_whole, 120, 300, "inproc"),
    (f"campaign throughput per core (--jobs 1, {n} runs of 10 s) [runs/s]", campaign, 30, 100,
     "campaign"),
]
ok = True
# cpu s: the median CPU time of the command (all its processes and threads; the campaign's per
# run), the figure a loaded machine changes least.
print(f"{'figure':<74} {'median':>8} {'min':>8} {'max':>8} {'goal':>6} {'moon':>6} {'cpu s':>7}")
for name, v, goal, moon, key in rows:
    med = statistics.median(v)
    verdict = "moonshot" if med >= moon else "pass" if med >= goal else "NOT MET"
    ok &= med >= goal
    c = f"{statistics.median(cpu[key]):7.3f}" if key else f"{'':>7}"
    print(f"{name:<74} {med:8.1f} {min(v):8.1f} {max(v):8.1f} {goal:>6} {moon:>6} {c}  {verdict}")
print(f"bench: load average after: {os.getloadavg()}")
sys.exit(0 if ok else 1)
PY
