#!/usr/bin/env python3
"""Plot signals of a `sftc-replay decode` CSV against time, one panel per signal.

  tools/plots/plot_signals.py CSV [--signals A,B,...] [--out PNG] [--list]

Reads both layouts: wide (t + a column per signal; empty cells are frames of other messages) and
long (t,id,message,signal,value). Without --signals every signal that varies is drawn (at most 12
panels). --list prints the signal names and exits. Exit 0 ok, 2 unreadable CSV or unknown signal.
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib
except ImportError:  # e.g. a pyenv python3 first on PATH: retry with Debian's interpreter
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") \
            and not os.environ.get("SFTC_PLOT_REEXEC"):
        os.environ["SFTC_PLOT_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])
    sys.exit("plot_signals.py: needs matplotlib (Debian: python3-matplotlib)")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_PANELS = 12


def read_series(path):
    """{signal: ([t], [value])} from a wide or long CSV."""
    with open(path, newline="", encoding="utf-8") as handle:
        rows = csv.reader(handle)
        header = next(rows, None)
        if not header or header[0] != "t":
            raise ValueError(f"{path}: the first column must be t")
        series = {}
        long_format = header == ["t", "id", "message", "signal", "value"]
        for number, row in enumerate(rows, start=2):
            try:
                t = float(row[0])
                if long_format:
                    ts, vs = series.setdefault(row[3], ([], []))
                    ts.append(t)
                    vs.append(float(row[4]))
                    continue
                for name, cell in zip(header[1:], row[1:]):
                    if cell != "":
                        ts, vs = series.setdefault(name, ([], []))
                        ts.append(t)
                        vs.append(float(cell))
            except (ValueError, IndexError) as err:
                raise ValueError(f"{path}:{number}: {err}") from err
        if not long_format:
            for name in header[1:]:
                series.setdefault(name, ([], []))
    return series


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv")
    parser.add_argument("--signals", help="comma-separated signal names (default: every signal that varies)")
    parser.add_argument("--out", help="PNG to write (default: CSV with .png)")
    parser.add_argument("--list", action="store_true", help="print the signal names and exit")
    args = parser.parse_args()
    try:
        series = read_series(args.csv)
    except (OSError, ValueError) as err:
        print(f"plot_signals.py: {err}", file=sys.stderr)
        return 2
    if args.list:
        print("\n".join(series))
        return 0
    if args.signals:
        names = [s for s in args.signals.split(",") if s]
        unknown = [s for s in names if s not in series]
        if unknown:
            print(f"plot_signals.py: {args.csv}: no signal {', '.join(unknown)}", file=sys.stderr)
            return 2
    else:
        names = [s for s, (_, v) in series.items() if len(set(v)) > 1][:MAX_PANELS]
    if not names:
        print(f"plot_signals.py: {args.csv}: nothing to plot", file=sys.stderr)
        return 2
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(9, 1.8 * len(names) + 0.6), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        t, v = series[name]
        ax.plot(t, [x if math.isfinite(x) else float("nan") for x in v], lw=0.8)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(True, lw=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(os.path.basename(args.csv), fontsize=9)
    fig.tight_layout()
    out = args.out or os.path.splitext(args.csv)[0] + ".png"
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
