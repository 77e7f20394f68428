#!/usr/bin/env python3
"""A small DBC reader for the subset sil/protocol/suspension.dbc uses, written so the hand-written
codec can be checked against the DBC without cantools (not in Debian 12).

Reads BO_, SG_ (`name : start|len@order sign (scale,offset) [min|max] "unit" receivers`, no
multiplexing), BA_DEF_ (ENUM values, to name enum attributes), BA_ (global and BO_), VAL_ and CM_.
Usage: dbc_reader.py FILE.dbc [--out FILE.json]   (JSON on stdout without --out)
Also importable: parse(text) -> dict (tools/busload.py uses it).
"""
import argparse
import json
import re
import sys

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_BO = re.compile(r"^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)")
_SG = re.compile(
    r"^SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(\s*(" + _NUM + r")\s*,\s*(" + _NUM +
    r")\s*\)\s*\[\s*(" + _NUM + r")\s*\|\s*(" + _NUM + r")\s*\]\s*\"([^\"]*)\"\s*(.*)$")
_BA_DEF = re.compile(r"^BA_DEF_\s+(?:(BU_|BO_|SG_|EV_)\s+)?\"(\w+)\"\s+(\w+)\s*(.*);\s*$")
_BA_MSG = re.compile(r"^BA_\s+\"(\w+)\"\s+BO_\s+(\d+)\s+(.+?)\s*;\s*$")
_BA_GLOBAL = re.compile(r"^BA_\s+\"(\w+)\"\s+(\"[^\"]*\"|" + _NUM + r")\s*;\s*$")
_VAL = re.compile(r"^VAL_\s+(\d+)\s+(\w+)\s+(.*);\s*$")
_CM = re.compile(r"^CM_\s+(?:(BO_|SG_|BU_)\s+(\w+)\s+(?:(\w+)\s+)?)?\"(.*)\"\s*;\s*$", re.S)

# DBC stores extended ids with bit 31 set.
_EXTENDED_FLAG = 0x80000000


def _value(token):
    token = token.strip()
    if token.startswith('"'):
        return token.strip('"')
    number = float(token)
    return int(number) if number.is_integer() and re.fullmatch(r"[-+]?\d+", token) else number


def _statements(text):
    """Yields one statement per DBC keyword line; CM_ strings may span lines."""
    buffer = ""
    for line in text.splitlines():
        if buffer:
            buffer += "\n" + line
            if buffer.count('"') % 2 == 0:
                yield buffer.strip()
                buffer = ""
            continue
        stripped = line.strip()
        if stripped.startswith("CM_") and stripped.count('"') % 2 == 1:
            buffer = stripped
            continue
        yield stripped


def parse(text):
    messages = {}
    attribute_defs = {}
    attributes = {}
    current = None
    for statement in _statements(text):
        if statement.startswith("BO_ "):
            match = _BO.match(statement)
            if not match:
                raise ValueError(f"bad BO_ line: {statement}")
            raw_id = int(match.group(1))
            current = {
                "id": raw_id & ~_EXTENDED_FLAG,
                "extended": bool(raw_id & _EXTENDED_FLAG),
                "name": match.group(2),
                "length": int(match.group(3)),
                "sender": match.group(4),
                "attributes": {},
                "comment": "",
                "signals": [],
            }
            messages[raw_id] = current
        elif statement.startswith("SG_ "):
            match = _SG.match(statement)
            if not match or current is None:
                raise ValueError(f"bad or orphan SG_ line: {statement}")
            current["signals"].append({
                "name": match.group(1),
                "start_bit": int(match.group(2)),
                "length": int(match.group(3)),
                "byte_order": "little_endian" if match.group(4) == "1" else "big_endian",
                "signed": match.group(5) == "-",
                "scale": float(match.group(6)),
                "offset": float(match.group(7)),
                "min": float(match.group(8)),
                "max": float(match.group(9)),
                "unit": match.group(10),
                "receivers": [r for r in re.split(r"[\s,]+", match.group(11).strip()) if r],
                "values": {},
                "comment": "",
            })
        else:
            if statement == "":
                current = None
            _parse_other(statement, messages, attribute_defs, attributes)
    for message in messages.values():
        for name, value in list(message["attributes"].items()):
            message["attributes"][name] = _enum_name(attribute_defs, name, value)
        cycle = message["attributes"].get("GenMsgCycleTime")
        message["cycle_time_ms"] = cycle
        frame_format = message["attributes"].get("VFrameFormat", "StandardCAN")
        message["fd"] = str(frame_format).endswith("_FD")
    return {
        "attributes": attributes,
        "messages": sorted(messages.values(), key=lambda m: m["id"]),
    }


def _enum_name(attribute_defs, name, value):
    definition = attribute_defs.get(name)
    if definition and definition["type"] == "ENUM" and isinstance(value, int):
        return definition["values"][value]
    return value


def _parse_other(statement, messages, attribute_defs, attributes):
    if statement.startswith("BA_DEF_ "):
        match = _BA_DEF.match(statement)
        if match:
            kind = match.group(3)
            values = [v.strip().strip('"') for v in match.group(4).split(",")] if kind == "ENUM" else []
            attribute_defs[match.group(2)] = {"object": match.group(1) or "", "type": kind,
                                               "values": values}
    elif statement.startswith("BA_ "):
        match = _BA_MSG.match(statement)
        if match:
            messages[int(match.group(2))]["attributes"][match.group(1)] = _value(match.group(3))
            return
        match = _BA_GLOBAL.match(statement)
        if match:
            attributes[match.group(1)] = _value(match.group(2))
    elif statement.startswith("VAL_ "):
        match = _VAL.match(statement)
        if match:
            pairs = re.findall(r"(\d+)\s+\"([^\"]*)\"", match.group(3))
            for signal in messages[int(match.group(1))]["signals"]:
                if signal["name"] == match.group(2):
                    signal["values"] = {int(k): v for k, v in pairs}
    elif statement.startswith("CM_ "):
        match = _CM.match(statement)
        if match and match.group(1) == "BO_":
            messages[int(match.group(2))]["comment"] = match.group(4)
        elif match and match.group(1) == "SG_":
            for signal in messages[int(match.group(2))]["signals"]:
                if signal["name"] == match.group(3):
                    signal["comment"] = match.group(4)


def main(argv=None):
    parser = argparse.ArgumentParser(description="Dump a DBC file as JSON.")
    parser.add_argument("dbc")
    parser.add_argument("--out", help="write JSON here instead of stdout")
    args = parser.parse_args(argv)
    with open(args.dbc, encoding="utf-8") as handle:
        database = parse(handle.read())
    text = json.dumps(database, indent=2, sort_keys=True) + "\n"
    if args.out:
        with open(args.out, "w", encoding="utf-8") as handle:
            handle.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
