#!/usr/bin/env python3
"""Compare two trace CSVs (header t,<col>,...) column by column.

Compared: the column names present in both files (other than t), at the times
present in both files (times matched to 1e-9 s). For each column

    err = max_t |a - b|,   scale = max(max|a|, max|b|, atol_scale)

and the column passes if err <= rtol * scale. The worst column (largest
err/scale) is printed with its max error and the time where it occurs.

Exit status: 0 all columns within tolerance, 1 some column out of tolerance,
2 bad input (missing/unreadable file, missing t column, bad line, nothing in common;
with --strict also a column present in only one file).
"""
import argparse
import csv
import math
import sys


class BadInput(Exception):
    pass


def read_trace(path):
    """Return (column names without t, {time_key: (t, [values])})."""
    try:
        fh = open(path, newline="")
    except OSError as exc:
        raise BadInput("%s: cannot open (%s)" % (path, exc.strerror))
    with fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise BadInput("%s: empty file, no header" % path)
        if "t" not in header:
            raise BadInput("%s: missing column 't' in header" % path)
        it = header.index("t")
        names = [h for j, h in enumerate(header) if j != it]
        rows = {}
        for lineno, rec in enumerate(reader, start=2):
            if not rec or all(not f.strip() for f in rec):
                continue
            if len(rec) != len(header):
                raise BadInput("%s:%d: %d fields, header has %d"
                               % (path, lineno, len(rec), len(header)))
            vals = []
            for name, field in zip(header, rec):
                try:
                    vals.append(float(field))
                except ValueError:
                    raise BadInput("%s:%d: column %s: non-numeric value %r"
                                   % (path, lineno, name, field))
            bad = [header[j] for j, v in enumerate(vals) if not math.isfinite(v)]
            if bad:
                raise BadInput("%s:%d: non-finite value in column %s" % (path, lineno, bad[0]))
            t = vals[it]
            rows[round(t * 1e9)] = (t, [v for j, v in enumerate(vals) if j != it])
    if not rows:
        raise BadInput("%s: no data rows" % path)
    return names, rows


def compare(path_a, path_b, rtol, atol_scale, strict, verbose):
    names_a, rows_a = read_trace(path_a)
    names_b, rows_b = read_trace(path_b)
    only_a = [n for n in names_a if n not in names_b]
    only_b = [n for n in names_b if n not in names_a]
    for path, only in ((path_a, only_a), (path_b, only_b)):
        if only:
            msg = "%s: column(s) not in the other file: %s" % (path, ",".join(only))
            if strict:
                raise BadInput(msg)
            print("warning: " + msg, file=sys.stderr)
    common = [n for n in names_a if n in names_b]
    if not common:
        raise BadInput("no common columns besides t in %s and %s" % (path_a, path_b))
    keys = sorted(set(rows_a) & set(rows_b))
    if not keys:
        raise BadInput("no common times in %s and %s" % (path_a, path_b))
    if len(keys) != len(rows_a) or len(keys) != len(rows_b):
        print("warning: %d common times (%s has %d rows, %s has %d)"
              % (len(keys), path_a, len(rows_a), path_b, len(rows_b)), file=sys.stderr)

    ia = [names_a.index(n) for n in common]
    ib = [names_b.index(n) for n in common]
    results = []   # (ratio, name, err, t_err, scale, ok)
    for n, ja, jb in zip(common, ia, ib):
        err, t_err, scale = 0.0, rows_a[keys[0]][0], atol_scale
        for k in keys:
            t, va = rows_a[k]
            a, b = va[ja], rows_b[k][1][jb]
            scale = max(scale, abs(a), abs(b))
            if abs(a - b) > err:
                err, t_err = abs(a - b), t
        ratio = err / scale
        results.append((ratio, n, err, t_err, scale, err <= rtol * scale))
    if verbose:
        for ratio, n, err, t_err, scale, ok in results:
            print("%-8s max|a-b| = %.3e at t = %-8g scale %.3e rel %.3e %s"
                  % (n, err, t_err, scale, ratio, "ok" if ok else "FAIL"))
    worst = max(results)
    failed = [r[1] for r in results if not r[5]]
    print("worst column %s: max|a-b| = %.6e at t = %g (%.3e of max|col| = %.6e; rtol %g)"
          % (worst[1], worst[2], worst[3], worst[0], worst[4], rtol))
    print("%d columns, %d times compared: %s"
          % (len(common), len(keys), "PASS" if not failed else "FAIL in " + ",".join(failed)))
    return 0 if not failed else 1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] + " Exit 0 pass, "
                                 "1 out of tolerance, 2 bad input.")
    ap.add_argument("a", help="first trace CSV")
    ap.add_argument("b", help="second trace CSV")
    ap.add_argument("--rtol", type=float, default=1e-6,
                    help="tolerance relative to the column's max |value| (default 1e-6)")
    ap.add_argument("--atol-scale", type=float, default=1e-30,
                    help="floor for a column's scale, so that columns that are ~0 in both "
                         "files compare with absolute tolerance rtol*S (default 1e-30)")
    ap.add_argument("--strict", action="store_true",
                    help="a column present in only one file is bad input (exit 2)")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every column")
    args = ap.parse_args(argv)
    try:
        return compare(args.a, args.b, args.rtol, args.atol_scale, args.strict, args.verbose)
    except BadInput as exc:
        print("error: %s" % exc, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
