#!/usr/bin/env python3
"""Figures 5-19 of Moradi & Fekih 2014 from an `sftc-sil campaign` folder.

Reads the results of the runs from DIR/campaign.sqlite (README "Campaigns": whether a run stayed
finite, the ride criteria) and the kept traces DIR/runs/<controller>/<scenario>/seed-<N>/trace.csv,
and writes PNGs into FIGDIR (default DIR/figs). A folder without campaign.sqlite (a single
`sftc-sil run`, the test fixture) is read from each run's metrics.json instead; the strut travel
histograms, which the database does not hold, always come from metrics.json.  A figure whose runs are missing is skipped with
one line on stderr; unreadable input stops the tool with exit status 2.

Seed choice: every scenario uses seed-<N> if --seed N is given and that folder exists,
else its only seed folder if it has exactly one (deterministic scenarios: seed-0);
without --seed the lowest seed present is used.
Spectra (figs 18, 19): single-sided amplitude spectrum 2|FFT(w.y)|/sum(w) with a Hann
window w, over the run after discarding the first 1 s, mean removed.

Road scenarios (runs whose metrics.json has a "ride" block, README "Metrics"):
- road_comfort_vs_holding.png: Wk-weighted RMS at the CG against the worst corner's dynamic
  tyre load rms, one point per controller (median over the road seeds), one panel per road;
  the conventional car and the locked car marked;
- road_psd_<scenario>.png (ISO roads): Welch PSDs (Hann, 2048-sample segments, half overlap,
  t >= 1 s) of the body acceleration z'' and of the front-left tyre deflection z_r - z_u
  (the dynamic tyre load over k_u), each controller against the conventional car, seed 1;
- road_travel_histogram.png: the strut travel z_s - z_u of all corners and road seeds pooled
  (the in-run histogram of metrics.json), one panel per road.
"""
import argparse
import json
import os
import sqlite3
import sys
import warnings

try:
    import matplotlib
    import numpy as np
except ImportError:  # e.g. a pyenv python3 first on PATH: retry with Debian's interpreter
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") \
            and not os.environ.get("SFTC_PLOTS_REEXEC"):
        os.environ["SFTC_PLOTS_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])
    sys.exit("plot_figures.py: needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib)")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402,F401

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trace_bin import read_trace_bin_numpy  # noqa: E402

CORNERS = ("fr", "fl", "rr", "rl")
CORE = ("passive", "smc", "apid-smc")
NICE = {"passive": "passive", "smc": "SMC", "apid-smc": "APID-SMC"}
COLOR = {"passive": "0.35", "smc": "tab:blue", "apid-smc": "tab:red"}
EXTRA_COLORS = ("tab:green", "tab:purple", "tab:brown", "tab:olive", "tab:cyan", "tab:pink")
CORNER_COLOR = {"fr": "tab:blue", "fl": "tab:orange", "rr": "tab:green", "rl": "tab:purple"}
REF = dict(color="k", ls=":", lw=1.3)  # the nominal / fault-free reference curve
# quantity -> ((displacement column, symbol, unit), (acceleration column, symbol, unit),
#              (unit relative to road height: displacement, acceleration))
QTY = {"heave": (("x17", "heave $z$", "m"), ("acc_z", "heave acc. $\\ddot{z}$", "m/s²"), ("m/m", "1/s²")),
       "pitch": (("x19", "pitch $\\theta$", "rad"), ("acc_theta", "pitch acc. $\\ddot{\\theta}$", "rad/s²"),
                 ("rad/m", "rad/(m·s²)")),
       "roll": (("x21", "roll $\\phi$", "rad"), ("acc_phi", "roll acc. $\\ddot{\\phi}$", "rad/s²"),
                ("rad/m", "rad/(m·s²)"))}
RHOHAT = r"$\hat{\rho}$"
T_SKIP = 1.0
DPI = 110
SPECTRUM_METHOD = f"|FFT|, Hann window, t ≥ {T_SKIP:g} s, mean removed"


class InputError(Exception):
    """Unreadable input file; str() names the file."""


class Results:
    """DIR/campaign.sqlite read-only, or None-like (`bool(results)` False) without one."""

    def __init__(self, root):
        path = os.path.join(root, "campaign.sqlite")
        self.con = None
        if os.path.exists(path):
            try:
                self.con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
                self.con.execute("SELECT run_id, finite FROM runs LIMIT 1").fetchall()
            except sqlite3.Error as e:
                raise InputError(f"{path}: {e}") from None
        self.path = path

    def __bool__(self):
        return self.con is not None

    def finite(self, run_id):
        """The run's `finite` column, or None if it has no row."""
        row = self.con.execute("SELECT finite FROM runs WHERE run_id = ?", (run_id,)).fetchone()
        return None if row is None else bool(row[0])

    def ride(self, names):
        """{scenario: {controller: [{"id", "finite", "ride": {"criteria": {name: value}}}]}} of
        the road runs without a sweep point, criteria `names` only (NULL, i.e. NaN, as nan)."""
        out, by_id = {}, {}
        marks = ",".join("?" * len(names))
        q = ("SELECT r.run_id, r.scenario, r.controller, r.finite, c.name, c.value FROM runs r "
             "JOIN criteria c USING (run_id) WHERE r.has_ride = 1 AND r.point = '' AND c.name IN "
             f"({marks}) ORDER BY r.ord, c.k")
        try:
            for run_id, scen, ctrl, finite, name, value in self.con.execute(q, tuple(names)):
                meta = by_id.get(run_id)
                if meta is None:
                    meta = by_id[run_id] = {"id": run_id, "finite": bool(finite), "ride": {"criteria": {}}}
                    out.setdefault(scen, {}).setdefault(ctrl, []).append(meta)
                meta["ride"]["criteria"][name] = float("nan") if value is None else value
        except sqlite3.Error as e:
            raise InputError(f"{self.path}: {e}") from None
        return out


class Run:
    def __init__(self, folder, finite=None):
        """`finite`: from the database; None reads metrics.json (only its "finite")."""
        self.folder = folder
        self.trace = os.path.join(folder, "trace.csv")
        binary = os.path.join(folder, "trace.bin")  # sftc-sil run --trace-format binary
        try:
            if not os.path.exists(self.trace) and os.path.exists(binary):
                self.trace = binary
                names, data = read_trace_bin_numpy(binary)
            else:
                with open(self.trace, encoding="utf-8-sig") as f, warnings.catch_warnings():
                    warnings.simplefilter("ignore")  # "input contained no data" -> caught below
                    names = [h.strip().strip('"') for h in f.readline().split(",")]
                    data = np.loadtxt(f, delimiter=",", ndmin=2)
        except (OSError, ValueError) as e:
            raise InputError(f"{self.trace}: {e}") from None
        if data.shape[0] < 2 or data.shape[1] != len(names):
            raise InputError(f"{self.trace}: {data.shape[0]} data rows of {data.shape[1]} values, "
                             f"header has {len(names)} columns (need >= 2 rows, matching widths)")
        self.index = {n: i for i, n in enumerate(names)}
        self.data = data
        self.meta = {}
        mpath = os.path.join(folder, "metrics.json")
        if finite is not None:
            self.meta = {"finite": finite}
        elif os.path.exists(mpath):
            try:
                with open(mpath) as f:
                    self.meta = json.load(f)
            except (OSError, ValueError) as e:
                raise InputError(f"{mpath}: {e}") from None
            if not isinstance(self.meta, dict):
                raise InputError(f"{mpath}: not a JSON object")

    def __getitem__(self, name):
        """Column by name, non-finite values as NaN (so diverged runs still plot)."""
        if name not in self.index:
            raise InputError(f"{self.trace}: no column '{name}'")
        y = self.data[:, self.index[name]]
        return np.where(np.isfinite(y), y, np.nan)

    def label(self, text):
        return text + (" (diverged)" if self.meta.get("finite", True) is False else "")


class Campaign:
    def __init__(self, root, seed=None):
        self.root, self.seed, self.cache = root, seed, {}
        self.results = Results(root)
        runs = os.path.join(root, "runs")
        if not os.path.isdir(runs):
            raise InputError(f"{runs}: no such directory (not a campaign folder)")
        present = sorted(d for d in os.listdir(runs) if os.path.isdir(os.path.join(runs, d)))
        self.extras = [c for c in present if c not in CORE]

    def folder(self, ctrl, scen):
        """Run folder for (ctrl, scen) following the seed rule, existing or not."""
        sdir = os.path.join(self.root, "runs", ctrl, scen)
        try:
            seeds = sorted(int(n[5:]) for n in os.listdir(sdir) if n.startswith("seed-") and n[5:].isdigit())
        except OSError:
            seeds = []
        if self.seed is not None and (self.seed in seeds or not seeds):
            pick = self.seed
        elif len(seeds) == 1 or (self.seed is None and seeds):
            pick = seeds[0]
        else:
            pick = self.seed
        return os.path.join(sdir, f"seed-{pick if pick is not None else 0}")

    def run(self, ctrl, scen):
        """Run or None if its trace.csv does not exist."""
        folder = self.folder(ctrl, scen)
        if folder not in self.cache:
            ok = any(os.path.exists(os.path.join(folder, n)) for n in ("trace.csv", "trace.bin"))
            finite = None
            if ok and self.results:
                finite = self.results.finite(os.path.relpath(folder, os.path.join(self.root, "runs")))
            self.cache[folder] = Run(folder, finite) if ok else None
        return self.cache[folder]

    def require(self, figs, pairs):
        """Runs for pairs, or None after one 'skip' line naming the missing ones."""
        runs = [self.run(c, s) for c, s in pairs]
        missing = [os.path.relpath(self.folder(c, s), self.root) for (c, s), r in zip(pairs, runs) if r is None]
        if missing:
            print(f"skip {', '.join(figs)}: missing run {', '.join(missing)}", file=sys.stderr)
            return None
        return runs

    def style(self, ctrl):
        if ctrl in COLOR:
            return dict(color=COLOR[ctrl])
        return dict(color=EXTRA_COLORS[self.extras.index(ctrl) % len(EXTRA_COLORS)], ls="--")


def ylab(q):
    """Time-history axis label of the displacement quantity q."""
    _, sym, unit = QTY[q][0]
    return f"{sym} [{unit}]"


def nice(ctrl):
    return NICE.get(ctrl, ctrl)


def fault_spans(runs):
    """Merged time intervals where any corner has rho < 1 in any of the runs."""
    spans = []
    for r in runs:
        t = r["t"]
        bad = np.min([r[f"rho_{c}"] for c in CORNERS], axis=0) < 1 - 1e-9
        edges = np.flatnonzero(np.diff(np.r_[0, bad.astype(int), 0]))
        spans += [(t[a], t[min(b, len(t) - 1)]) for a, b in zip(edges[::2], edges[1::2])]
    merged = []
    for a, b in sorted(spans):
        if merged and a <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(b, merged[-1][1]))
        else:
            merged.append((a, b))
    return merged


def outside(ax, src, size):
    """Legend of src's curves placed to the right of ax (constrained layout makes room)."""
    ax.legend(*src.get_legend_handles_labels(), fontsize=size, loc="upper left", bbox_to_anchor=(1.02, 1),
              borderaxespad=0)


def time_figure(path, title, panels, shade=(), strip=(), ncols=1):
    """Time histories. panels / strip: lists of (ylabel, curves[, subtitle]) with curves
    (label, run, column, style).  strip panels are drawn as a small row under the main ones."""
    nrows = -(-len(panels) // ncols)
    fig = plt.figure(figsize=(10 if ncols == 1 else 12, 1.2 + 3.0 * nrows + (2.2 if strip else 0)),
                     layout="constrained")
    outer = fig.add_gridspec(2 if strip else 1, 1, height_ratios=[3.0 * nrows, 1.9] if strip else None)
    main = outer[0].subgridspec(nrows, ncols)
    axes = [fig.add_subplot(main[i // ncols, i % ncols]) for i in range(len(panels))]
    if strip:
        row = outer[1].subgridspec(1, len(strip))
        axes += [fig.add_subplot(row[0, i], sharex=axes[0]) for i in range(len(strip))]
    for k, (ax, panel) in enumerate(zip(axes, list(panels) + list(strip))):
        small = k >= len(panels)
        for i, (a, b) in enumerate(shade):
            ax.axvspan(a, b, color="0.88", zorder=0, label=None if i or small else "fault active (ρ<1)")
        for label, run, col, kw in panel[1]:
            ax.plot(run["t"], run[col], label=label, **{"lw": 1.0 if small else 1.3, **kw})
        ax.set_ylabel(panel[0], fontsize="small" if small else None)
        if len(panel) > 2:
            ax.set_title(panel[2], fontsize="small" if small else "medium")
        if ax.get_subplotspec().is_last_row():
            ax.set_xlabel("time t [s]", fontsize="small" if small else None)
        ax.grid(alpha=0.3)
        if not small:
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
        if small:
            ax.set_ylim(-0.03, 1.05)  # strip panels hold fault factors in 0..1
            ax.tick_params(labelsize="x-small")
    # one legend for the main panels (right of the first row), one for the strip (right of it)
    outside(axes[min(ncols, len(panels)) - 1], axes[0], "small")
    if strip:
        outside(axes[-1], axes[len(panels)], "x-small")
    fig.suptitle(title)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def spectrum(t, y):
    """(f, A): single-sided amplitude spectrum of y over t >= t0 + T_SKIP, Hann window."""
    keep = t >= t[0] + T_SKIP
    y = y[keep] - np.mean(y[keep])
    w = np.hanning(y.size)
    return np.fft.rfftfreq(y.size, np.median(np.diff(t[keep]))), 2 * np.abs(np.fft.rfft(w * y)) / w.sum()


def spectrum_figure(path, title, panels, relative=False):
    """Amplitude spectra, one row per panel (ylabel, curves) with curves (label, run, column, style);
    relative divides by the spectrum of the front-left road zr_fl of the same run."""
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 1.2 + 2.7 * len(panels)), sharex=True,
                             layout="constrained")
    axes = np.atleast_1d(axes)
    for ax, (ylabel, curves) in zip(axes, panels):
        for label, run, col, kw in curves:
            t, y = run["t"], run[col]
            if not np.all(np.isfinite(y)) or np.sum(t >= t[0] + T_SKIP) < 16:
                if ax is axes[0]:
                    print(f"note: {os.path.basename(path)}: no spectrum of {run.trace} "
                          "(non-finite values or under 16 samples after the transient)", file=sys.stderr)
                ax.plot([], [], label=f"{label}: no spectrum", **kw)
                continue
            f, amp = spectrum(t, y)
            if relative:
                amp = amp / np.where((r := spectrum(t, run["zr_fl"])[1]) > 0, r, np.nan)
            band = (f >= 0.1) & (f <= 50)
            ax.loglog(f[band], amp[band], label=label, lw=1.2, **kw)
        ax.set_xlim(0.1, 50)
        ax.set_ylabel(ylabel)
        ax.grid(which="both", alpha=0.3)
    outside(axes[0], axes[0], "small")
    ax.set_xlabel("frequency f [Hz]")
    fig.suptitle(title)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def plot_all(root, out=None, seed=None, relative=False):
    """Write every figure whose runs exist; return the written PNG paths."""
    camp = Campaign(root, seed)
    out = out or os.path.join(root, "figs")
    os.makedirs(out, exist_ok=True)
    written = []
    q3 = ("heave", "pitch", "roll")

    def emit(name, fn, *args, **kw):
        path = os.path.join(out, name)
        fn(path, *args, **kw)
        written.append(path)

    # Figs 5-7: nominal, all controllers.
    names = ["fig05_heave.png", "fig06_pitch.png", "fig07_roll.png"]
    nominal = None  # (controller, run) pairs on nominal, reused by figs 18-19
    if (core := camp.require(names + ["fig18_freq_acc.png", "fig19_freq_disp.png"],
                             [(c, "nominal") for c in CORE])) is not None:
        nominal = ctrls = list(zip(CORE, core)) + [(c, r) for c in camp.extras if (r := camp.run(c, "nominal"))]
        for name, q in zip(names, q3):
            curves = [(r.label(nice(c)), r, QTY[q][0][0], camp.style(c)) for c, r in ctrls]
            emit(name, time_figure, f"{q.capitalize()} response, nominal scenario", [(ylab(q), curves)])

    # Fig 8: spool commands of the active controllers on nominal.
    if (act := camp.require(["fig08_inputs.png"], [(c, "nominal") for c in CORE[1:]])) is not None:
        ctrls = list(zip(CORE[1:], act)) + [(c, r) for c in camp.extras if (r := camp.run(c, "nominal"))]
        panels = [(f"$u_{{{k}}}$ [m]", [(r.label(nice(c)), r, f"u_{k}", camp.style(c)) for c, r in ctrls],
                   f"corner {k}") for k in CORNERS]
        emit("fig08_inputs.png", time_figure, "Spool-valve commands u, nominal scenario", panels, ncols=2)

    # Figs 9-11: APID-SMC nominal vs uncertain (+ extra controllers under uncertainty).
    names = ["fig09_heave_uncertain.png", "fig10_pitch_uncertain.png", "fig11_roll_uncertain.png"]
    if (pair := camp.require(names, [("apid-smc", "nominal"), ("apid-smc", "uncertain")])) is not None:
        nom, unc = pair
        extra = [(c, r) for c in camp.extras if (r := camp.run(c, "uncertain"))]
        for name, q in zip(names, q3):
            col = QTY[q][0][0]
            curves = [(nom.label("APID-SMC, nominal"), nom, col, dict(REF)),
                      (unc.label("APID-SMC, uncertain"), unc, col, camp.style("apid-smc"))]
            curves += [(r.label(f"{nice(c)}, uncertain"), r, col, camp.style(c)) for c, r in extra]
            emit(name, time_figure, f"{q.capitalize()} response of APID-SMC, nominal vs parametric uncertainty",
                 [(ylab(q), curves)])

    # Figs 12-14: APID-SMC under single-corner faults (extras dashed, nominal as reference).
    names = ["fig12_heave_faults.png", "fig13_pitch_faults.png", "fig14_roll_faults.png"]
    if (faults := camp.require(names, [("apid-smc", f"fault-{k}") for k in CORNERS])) is not None:
        nom = camp.run("apid-smc", "nominal")
        extra = [(c, k, r) for c in camp.extras for k in CORNERS if (r := camp.run(c, f"fault-{k}"))]
        for name, q in zip(names, q3):
            col = QTY[q][0][0]
            curves = [(r.label(f"APID-SMC, fault {k}"), r, col, dict(color=CORNER_COLOR[k]))
                      for k, r in zip(CORNERS, faults)]
            curves += [(r.label(f"{nice(c)}, fault {k}"), r, col, dict(color=CORNER_COLOR[k], ls="--", lw=1.0))
                       for c, k, r in extra]
            if nom:
                curves.append((nom.label("APID-SMC, no fault"), nom, col, dict(REF)))
            emit(name, time_figure, f"{q.capitalize()} response of APID-SMC, single-actuator faults",
                 [(ylab(q), curves)], shade=fault_spans(faults))

    # Figs 15-17: APID-SMC synchronous faults vs fault-free, with rho / rhohat strip.
    names = ["fig15_heave_sync.png", "fig16_pitch_sync.png", "fig17_roll_sync.png"]
    if (pair := camp.require(names, [("apid-smc", "synchronous-faults"), ("apid-smc", "nominal")])) is not None:
        syn, nom = pair
        tag = os.path.basename(syn.folder)
        extra = [(c, r) for c in camp.extras if (r := camp.run(c, "synchronous-faults"))]
        strip = [("ρ, " + RHOHAT + " [–]" if k == "fr" else "", [("ρ true", syn, f"rho_{k}", dict(color="k")),
                                    (RHOHAT + " APID-SMC", syn, f"rhohat_{k}", camp.style("apid-smc"))]
                  + [(RHOHAT + f" {nice(c)}", r, f"rhohat_{k}", camp.style(c)) for c, r in extra], f"corner {k}")
                 for k in CORNERS]
        for name, q in zip(names, q3):
            col = QTY[q][0][0]
            curves = [(syn.label(f"APID-SMC, synchronous faults ({tag})"), syn, col, camp.style("apid-smc"))]
            curves += [(r.label(f"{nice(c)}, synchronous faults"), r, col, camp.style(c)) for c, r in extra]
            curves.append((nom.label("APID-SMC, no fault"), nom, col, dict(REF)))
            emit(name, time_figure, f"{q.capitalize()} response of APID-SMC, synchronous actuator faults ({tag})",
                 [(ylab(q), curves)], shade=fault_spans([syn]), strip=strip)

    # Figs 18-19: spectra of the nominal runs of figs 5-7.
    if nominal:
        sub = ", relative to road $z_{r,fl}$" if relative else ""
        for name, kind in (("fig18_freq_acc.png", "acceleration"), ("fig19_freq_disp.png", "displacement")):
            panels = []
            for q in q3:
                (col, sym, unit), ru = QTY[q][kind == "acceleration"], QTY[q][2][kind == "acceleration"]
                lab = f"|{sym}|/|$z_{{r,fl}}$| [{ru}]" if relative else f"|{sym}| [{unit}]"
                panels.append((lab, [(r.label(nice(c)), r, col, camp.style(c)) for c, r in nominal]))
            emit(name, spectrum_figure, f"{kind.capitalize()} amplitude spectra, nominal{sub}\n"
                 f"({SPECTRUM_METHOD})", panels, relative=relative)

    written += road_figures(camp, out)
    return written


ROAD_STYLE = {"passive": dict(marker="x", color="0.35", s=70), "conventional": dict(marker="s", color="k", s=60)}
ROAD_ORDER = ("passive", "conventional", "smc", "apid-smc", "apid-smc-realloc", "apid-smc-nofa")


def road_nice(ctrl):
    return {"passive": "locked struts (paper's passive)", "conventional": "conventional"}.get(ctrl, nice(ctrl))


def road_color(camp, ctrl):
    return ROAD_STYLE[ctrl]["color"] if ctrl in ROAD_STYLE else camp.style(ctrl)["color"]


RIDE_CRITERIA = ("dtl_rms_max", "wk_rms_cg_mps2")


def ride_runs(camp):
    """{scenario: {controller: [runs over seeds]}} of the runs with a ride block: from the
    database when there is one, else each metrics.json."""
    if camp.results:
        return camp.results.ride(RIDE_CRITERIA)
    return ride_runs_json(camp.root)


def travel_histogram(root, meta):
    """The run's in-run travel histogram (metrics.json "ride"."travel_histogram")."""
    if "travel_histogram" in meta["ride"]:
        return meta["ride"]["travel_histogram"]
    mpath = os.path.join(root, "runs", meta["id"], "metrics.json")
    try:
        with open(mpath) as f:
            return json.load(f)["ride"]["travel_histogram"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise InputError(f"{mpath}: {e}") from None


def ride_runs_json(root):
    """{scenario: {controller: [metrics.json dicts over seeds]}} of the runs with a ride block."""
    out = {}
    runs = os.path.join(root, "runs")
    subdirs = lambda d: sorted(n for n in os.listdir(d) if os.path.isdir(os.path.join(d, n)))  # noqa: E731
    for ctrl in subdirs(runs):
        for scen in subdirs(os.path.join(runs, ctrl)):
            sdir = os.path.join(runs, ctrl, scen)
            for seed in subdirs(sdir):
                mpath = os.path.join(sdir, seed, "metrics.json")
                if not os.path.exists(mpath):
                    continue
                try:
                    with open(mpath) as f:
                        meta = json.load(f)
                except (OSError, ValueError) as e:
                    raise InputError(f"{mpath}: {e}") from None
                if isinstance(meta, dict) and isinstance(meta.get("ride"), dict):
                    out.setdefault(scen, {}).setdefault(ctrl, []).append(meta)
    return out


def road_scenario_order(name):
    kind, _, rest = name.partition("-")
    return (kind != "iso", name)


def welch(y, fs, nseg=2048):
    y = y[np.isfinite(y)]
    y = y - y.mean()
    if len(y) < nseg:
        nseg = max(16, len(y))
    w = np.hanning(nseg)
    step = nseg // 2
    acc = np.zeros(nseg // 2 + 1)
    k = 0
    for i in range(0, len(y) - nseg + 1, step):
        acc += np.abs(np.fft.rfft(w * y[i:i + nseg])) ** 2
        k += 1
    psd = 2.0 * acc / (max(k, 1) * fs * np.sum(w ** 2))
    return np.fft.rfftfreq(nseg, 1.0 / fs), psd


def road_figures(camp, out):
    rides = ride_runs(camp)
    if not rides:
        return []
    written = []
    scens = sorted(rides, key=road_scenario_order)
    ncols = min(4, len(scens))
    nrows = (len(scens) + ncols - 1) // ncols

    # Comfort versus road holding.
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols, 3.1 * nrows), squeeze=False)
    for ax, scen in zip(axes.flat, scens):
        for ctrl in [c for c in ROAD_ORDER if c in rides[scen]] + [c for c in rides[scen] if c not in ROAD_ORDER]:
            metas = [m for m in rides[scen][ctrl] if m.get("finite", True)]
            if not metas:
                continue
            x = float(np.median([m["ride"]["criteria"]["dtl_rms_max"] for m in metas]))
            y = float(np.median([m["ride"]["criteria"]["wk_rms_cg_mps2"] for m in metas]))
            st = dict(ROAD_STYLE.get(ctrl, dict(marker="o", color=road_color(camp, ctrl), s=45)))
            ax.scatter([x], [y], label=road_nice(ctrl), zorder=3, **st)
        ax.set_title(scen, fontsize=9)
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):  # decade labels only: minor labels overlap on short ranges
            axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("DTL rms, worst corner [–]", fontsize=8)
        ax.set_ylabel("Wk RMS at CG [m/s²]", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(scens):]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(6, len(labels)), fontsize=8)
    fig.suptitle("Comfort (ISO 2631-1 Wk RMS at the CG) versus road holding (dynamic tyre load rms)\n"
                 "medians over road seeds, log axes, lower-left is better", fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.96))
    path = os.path.join(out, "road_comfort_vs_holding.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)

    # PSDs against the conventional car, ISO roads, seed 1 (the run with a trace).
    for scen in [s for s in scens if s.startswith("iso-")]:
        ctrls = [c for c in ROAD_ORDER if c in rides[scen] and c != "passive"]
        runs = [(c, camp.run(c, scen)) for c in ctrls]
        runs = [(c, r) for c, r in runs if r is not None]
        if not any(c == "conventional" for c, _ in runs):
            print(f"skip road_psd_{scen}.png: no conventional trace", file=sys.stderr)
            continue
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        for c, r in runs:
            t = r["t"]
            keep = t >= T_SKIP
            fs = 1.0 / float(np.median(np.diff(t)))
            st = dict(color=road_color(camp, c), lw=1.6 if c == "conventional" else 1.1,
                      ls="-" if c != "conventional" else "--")
            f, p = welch(r["acc_z"][keep], fs)
            axes[0].loglog(f[1:], p[1:], label=r.label(road_nice(c)), **st)
            f, p = welch((r["zr_fl"] - r["x5"])[keep], fs)
            axes[1].loglog(f[1:], p[1:], label=r.label(road_nice(c)), **st)
        axes[0].set_ylabel("PSD of body acceleration $\\ddot z$ [(m/s²)²/Hz]")
        axes[1].set_ylabel("PSD of tyre deflection $z_r - z_u$, fl [m²/Hz]")
        for ax in axes:
            top = max(line.get_ydata().max() for line in ax.get_lines())
            ax.set_ylim(top * 1e-8, top * 3)  # eight decades: the road band ends at 2.83 cycle/m · v
            ax.set_xlabel("frequency [Hz]")
            ax.set_xlim(0.3, 100)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        fig.suptitle(f"{scen}: spectra against the conventional car (Welch, Hann 2.048 s, t ≥ {T_SKIP:g} s, "
                     f"{os.path.basename(runs[0][1].folder)})")
        fig.tight_layout()
        path = os.path.join(out, f"road_psd_{scen}.png")
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        written.append(path)

    # Travel histograms.
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols, 3.0 * nrows), squeeze=False)
    for ax, scen in zip(axes.flat, scens):
        for ctrl in [c for c in ROAD_ORDER if c in rides[scen]]:
            metas = rides[scen][ctrl]
            hists = [travel_histogram(camp.root, m) for m in metas]
            h = hists[0]
            counts = np.sum([g["counts"] for g in hists], axis=0).astype(float)
            edges = np.linspace(h["low_m"], h["high_m"], len(counts) + 1) * 1e3
            if counts.sum() > 0:
                counts /= counts.sum()
            ax.stairs(counts, edges, label=road_nice(ctrl), color=road_color(camp, ctrl),
                      lw=1.6 if ctrl in ROAD_STYLE else 1.1)
        ax.axvline(-80, color="0.6", ls=":", lw=1)
        ax.axvline(80, color="0.6", ls=":", lw=1)
        ax.set_yscale("log")
        ax.set_title(scen, fontsize=9)
        ax.set_xlabel("strut travel $z_s - z_u$ [mm]", fontsize=8)
        ax.set_ylabel("fraction of samples", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(scens):]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(6, len(labels)), fontsize=8)
    fig.suptitle("Strut travel histograms, all corners and road seeds (dotted: the ±80 mm bump stops)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.96))
    path = os.path.join(out, "road_travel_histogram.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)
    return written


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="campaign folder (holds runs/<controller>/<scenario>/seed-<N>/)")
    ap.add_argument("--out", metavar="FIGDIR", help="output folder (default DIR/figs)")
    ap.add_argument("--seed", type=int, help="seed of the stochastic scenarios (default: lowest present)")
    ap.add_argument("--relative", action="store_true",
                    help="figs 18-19: divide each spectrum by the front-left road spectrum |Z_r,fl(f)|")
    ap.add_argument("--list", action="store_true",
                    help="print only the written figures, one per line, relative to DIR")
    a = ap.parse_args(argv)
    try:
        written = plot_all(a.dir, a.out, a.seed, a.relative)
    except InputError as e:
        print(f"plot_figures.py: error: cannot read {e}", file=sys.stderr)
        return 2
    for p in written:
        print(os.path.relpath(p, a.dir) if a.list else f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
