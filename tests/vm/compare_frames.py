#!/usr/bin/env python3
"""Compare the frames of two candump -L logs (timestamps and interface names ignored).

Strict: the same frames (id and data) the same number of times, and every CAN id's frames in the
same order. Measured, bounded: the interleaving of different ids. On vcan with more than one CPU
the kernel hands a frame to the receiving sockets one after another, so a frame sent at the same
moment on another CPU can reach one socket before and another socket after it; on one real CAN
bus there is a single order. Such a swap moves a frame by a few places (lockstep: within a
control cycle); --max-shift bounds it. --ignore-id drops frames (e.g. a probe) from the first log.

The FD flags nibble after '##' is compared without CANFD_FDF (0x4): the kernel sets that bit on
every FD frame and candump prints it ('5' = FDF|BRS), the harness writes BRS alone ('1').
Exit 0 same, 1 different (the first differences printed)."""
import argparse
import collections
import sys


def frames(path, ignore):
    out = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            if len(parts) != 3 or "#" not in parts[2]:
                sys.exit(f"{path}:{number}: not a candump -L line: {line.rstrip()}")
            frame = parts[2].upper()
            can_id, sep, rest = frame.partition("#")
            if can_id in ignore:
                continue
            if rest.startswith("#"):  # FD: '##' FLAGS DATA
                flags = int(rest[1], 16) & ~0x4
                frame = f"{can_id}##{flags:X}{rest[2:]}"
            out.append((can_id, frame))
    return out


def keyed(seq):
    """(frame, k): the k-th time this exact frame appears, so equal frames can be matched."""
    seen = collections.Counter()
    keys = []
    for _, frame in seq:
        keys.append((frame, seen[frame]))
        seen[frame] += 1
    return keys


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("first")
    p.add_argument("second")
    p.add_argument("--ignore-id", action="append", default=[], help="hex id to drop from FIRST")
    p.add_argument("--max-shift", type=int, default=0, help="largest allowed move of a frame [places]")
    a = p.parse_args()
    x = frames(a.first, {i.upper() for i in a.ignore_id})
    y = frames(a.second, set())
    label = f"{a.first} vs {a.second}"
    if collections.Counter(f for _, f in x) != collections.Counter(f for _, f in y):
        only_x = collections.Counter(f for _, f in x) - collections.Counter(f for _, f in y)
        only_y = collections.Counter(f for _, f in y) - collections.Counter(f for _, f in x)
        print(f"{label}: different frames ({len(x)} vs {len(y)}); only in the first "
              f"{sum(only_x.values())}, e.g. {list(only_x)[:3]}; only in the second "
              f"{sum(only_y.values())}, e.g. {list(only_y)[:3]}")
        return 1
    by_id_x, by_id_y = collections.defaultdict(list), collections.defaultdict(list)
    for can_id, f in x:
        by_id_x[can_id].append(f)
    for can_id, f in y:
        by_id_y[can_id].append(f)
    for can_id in sorted(by_id_x):
        if by_id_x[can_id] != by_id_y[can_id]:
            i = next(i for i, (u, v) in enumerate(zip(by_id_x[can_id], by_id_y[can_id])) if u != v)
            print(f"{label}: id {can_id}: frame {i} differs in order: {by_id_x[can_id][i]} vs "
                  f"{by_id_y[can_id][i]}")
            return 1
    position = {k: i for i, k in enumerate(keyed(y))}
    shifts = [abs(position[k] - i) for i, k in enumerate(keyed(x))]
    moved, worst = sum(1 for s in shifts if s), max(shifts, default=0)
    verdict = f"{len(x)} frames identical; every id in order; {moved} frames interleaved differently"
    verdict += f" across ids (largest move {worst} places)" if moved else ""
    print(f"{label}: {verdict}")
    if worst > a.max_shift:
        print(f"{label}: a frame moved {worst} places, more than --max-shift {a.max_shift}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
