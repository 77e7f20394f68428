#!/usr/bin/env python3
"""Read trace.bin, the binary trace of `sftc-sil run --trace-format binary`.

Format (sil/experiment/include/experiment/trace.hpp), all little-endian: 8 bytes magic
"SFTCTRB1", uint32 column count C, uint32 header length H, H bytes of comma-separated column
names (trace.csv's header line), then rows of C float64 values to the end of the file: the same
doubles as trace.csv, bit for bit.

  tools/plots/trace_bin.py TRACE.bin [--csv]   # prints the shape, or the trace as CSV (repr)
"""
import struct
import sys

MAGIC = b"SFTCTRB1"


def read_trace_bin(path):
    """(column names, rows as a list of float tuples); ValueError naming the file when malformed."""
    with open(path, "rb") as f:
        blob = f.read()
    if len(blob) < 16 or blob[:8] != MAGIC:
        raise ValueError(f"{path}: not a binary trace (no SFTCTRB1 header)")
    columns, header_bytes = struct.unpack_from("<II", blob, 8)
    names = blob[16:16 + header_bytes].decode("ascii").split(",")
    if len(names) != columns:
        raise ValueError(f"{path}: header names {len(names)} columns, says {columns}")
    body = blob[16 + header_bytes:]
    row_bytes = 8 * columns
    if len(body) % row_bytes:
        raise ValueError(f"{path}: a truncated row after {len(body) // row_bytes} rows")
    fmt = f"<{columns}d"
    return names, [struct.unpack_from(fmt, body, k) for k in range(0, len(body), row_bytes)]


def read_trace_bin_numpy(path):
    """(names, 2-D numpy array) without a per-row Python loop (plot_figures.py)."""
    import numpy as np
    with open(path, "rb") as f:
        head = f.read(16)
        if len(head) < 16 or head[:8] != MAGIC:
            raise ValueError(f"{path}: not a binary trace (no SFTCTRB1 header)")
        columns, header_bytes = struct.unpack_from("<II", head, 8)
        names = f.read(header_bytes).decode("ascii").split(",")
        data = np.fromfile(f, dtype="<f8")
    if len(names) != columns or data.size % columns:
        raise ValueError(f"{path}: {data.size} values do not fill rows of {columns} columns")
    return names, data.reshape(-1, columns)


if __name__ == "__main__":
    names, rows = read_trace_bin(sys.argv[1])
    if "--csv" in sys.argv[2:]:
        print(",".join(names))
        for r in rows:
            print(",".join(repr(v) for v in r))
    else:
        print(f"{sys.argv[1]}: {len(rows)} rows of {len(names)} columns")
