#!/usr/bin/env python3
"""No-heap proof of a bare-metal image (issue 4 item 3).

Fails (exit 1) when the linked ELF, after --gc-sections, defines or references any heap or
exception-runtime symbol: malloc, free, calloc, realloc, _sbrk (and the _r reentrant forms),
the global operator new/delete (_Znwj, _Znaj, _ZdlPv, ... in every overload), __cxa_throw or
__cxa_allocate_exception. For each hit it says who pulled it in, from the link map: the archive
member that defines it and the file whose reference brought that member in, and every file the
cross-reference table (-Wl,--cref) lists as using the symbol.

Usage: check-no-heap --elf IMAGE.elf --map IMAGE.map [--nm arm-none-eabi-nm]
Exit: 0 clean, 1 heap symbols found, 2 bad input.
"""
import argparse
import re
import subprocess
import sys

FORBIDDEN_EXACT = {
    "malloc", "free", "calloc", "realloc", "_sbrk", "sbrk", "_malloc_r", "_free_r", "_calloc_r",
    "_realloc_r", "_sbrk_r", "memalign", "_memalign_r", "aligned_alloc", "posix_memalign",
    "__cxa_throw", "__cxa_allocate_exception", "__cxa_rethrow",
}
# Global operator new/new[]/delete/delete[] in every overload (sized, aligned, nothrow): the
# Itanium mangling starts with _Znw, _Zna, _Zdl or _Zda; class-scope ones are _ZN<class>nw...
FORBIDDEN_PREFIXES = ("_Znw", "_Zna", "_Zdl", "_Zda")


def forbidden(name):
    return name in FORBIDDEN_EXACT or name.startswith(FORBIDDEN_PREFIXES)


def elf_symbols(nm, elf):
    try:
        out = subprocess.run([nm, "--no-sort", elf], check=True, capture_output=True, text=True).stdout
    except FileNotFoundError:
        sys.exit(f"check-no-heap: {nm}: not found (pass --nm)")
    except subprocess.CalledProcessError as e:
        print(f"check-no-heap: {elf}: {nm} failed: {e.stderr.strip()}", file=sys.stderr)
        sys.exit(2)
    hits = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and forbidden(parts[-1]):
            # "U name" / "w name": referenced, not defined here; "ADDR T name": defined.
            hits.append((parts[-1], "referenced, undefined" if len(parts) == 2 else
                         f"defined ({parts[-2]})"))
    return hits


def map_provenance(map_text):
    """symbol -> (defining archive member, the file whose reference pulled it in)."""
    pulled = {}
    section = re.search(r"Archive member included to satisfy reference by file \(symbol\)\n\n(.*?)\n\n",
                        map_text, re.S)
    if section:
        lines = section.group(1).splitlines()
        i = 0
        while i < len(lines):
            member = lines[i].strip()
            ref = lines[i + 1].strip() if i + 1 < len(lines) and lines[i + 1].startswith(" ") else ""
            if not lines[i].startswith(" ") and ref == "":
                # member and reference on one line when the member name is short
                m = re.match(r"(\S+)\s+(\S+ \(.*\))$", member)
                if m:
                    member, ref = m.group(1), m.group(2)
                i += 1
            else:
                i += 2
            m = re.match(r"(.*) \((.*)\)$", ref)
            if m:
                pulled.setdefault(m.group(2), (member, m.group(1)))
    return pulled


def cref_users(map_text):
    """symbol -> files listed for it in the cross-reference table (definer first)."""
    users = {}
    idx = map_text.find("Cross Reference Table")
    if idx < 0:
        return users
    current = None
    for line in map_text[idx:].splitlines()[3:]:
        if not line.strip():
            continue
        if not line.startswith(" "):
            parts = line.split()
            current = parts[0]
            users[current] = parts[1:2]
        elif current:
            users[current].append(line.strip())
    return users


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Exit status: 0 no heap symbols, 1 found, 2 bad input.")
    ap.add_argument("--elf", required=True, help="the linked image")
    ap.add_argument("--map", required=True, help="its link map (-Wl,-Map=...,--cref)")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    args = ap.parse_args()
    try:
        map_text = open(args.map, encoding="utf-8", errors="replace").read()
    except OSError as e:
        print(f"check-no-heap: {args.map}: {e.strerror}", file=sys.stderr)
        return 2
    hits = elf_symbols(args.nm, args.elf)
    if not hits:
        print(f"check-no-heap: {args.elf}: no heap or exception-runtime symbols")
        return 0
    pulled = map_provenance(map_text)
    users = cref_users(map_text)
    print(f"check-no-heap: {args.elf}: {len(hits)} forbidden symbol(s):", file=sys.stderr)
    for name, how in hits:
        print(f"  {name}: {how}", file=sys.stderr)
        if name in pulled:
            member, by = pulled[name]
            print(f"    defined by {member}, pulled in by {by}", file=sys.stderr)
        for u in users.get(name, [])[1:]:
            print(f"    used by {u}", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
