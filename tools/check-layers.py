#!/usr/bin/env python3
"""The layering rule (README "Layout"), checked on every #include "..." and every
target_link_libraries of the tree: a layer includes and links only the layers below it.

  hal (interfaces) <- hal/inmemory <- hal/linux, hal/cortex_m
  firmware: vehicle <- control, protocol <- app <- image (with hal/cortex_m)
  plant (on vehicle only)
  sil: canlog (on hal) <- experiment (plant, control) <- bus (app, hal/linux) <- report
       <- campaign <- cli;
       replay (canlog, experiment, app, hal/linux)
tests/ may use anything; tools/ holds scripts only (no C++).

Usage: check-layers.py [SOURCE_DIR]. Exit 0 clean, 1 a violation (each printed as file:line).
"""
import os
import re
import sys

# Layer of a source file: the longest matching folder.
FOLDERS = {
    "hal/include": "hal", "hal/inmemory": "hal/inmemory", "hal/linux": "hal/linux",
    "hal/cortex_m": "hal/cortex_m",
    "firmware/vehicle": "vehicle", "firmware/control": "control", "firmware/protocol": "protocol",
    "firmware/app": "app", "firmware/image": "image",
    "plant": "plant",
    "sil/canlog": "canlog", "sil/experiment": "experiment", "sil/bus": "bus", "sil/report": "report",
    "sil/campaign": "campaign", "sil/cli": "cli", "sil/replay": "replay",
}
# Layer of an include: its first path component(s).
INCLUDE_PREFIXES = [
    ("hal/inmemory/", "hal/inmemory"), ("hal/linux/", "hal/linux"), ("hal/cortex_m/", "hal/cortex_m"),
    ("hal/", "hal"), ("vehicle/", "vehicle"), ("control/", "control"), ("protocol/", "protocol"),
    ("app/", "app"), ("plant/", "plant"), ("canlog/", "canlog"), ("experiment/", "experiment"),
    ("bus/", "bus"), ("report/", "report"), ("campaign/", "campaign"), ("replay/", "replay"),
]
# What each layer may use directly (besides itself).
ALLOWED = {
    "hal": set(),
    "hal/inmemory": {"hal"},
    "hal/linux": {"hal", "hal/inmemory"},
    "hal/cortex_m": {"hal", "hal/inmemory"},
    "vehicle": set(),
    "control": {"vehicle"},
    "protocol": {"vehicle"},
    "app": {"control", "protocol", "vehicle", "hal"},
    "image": {"app", "control", "protocol", "vehicle", "hal", "hal/cortex_m"},
    "plant": {"vehicle"},
    "canlog": {"hal"},
    "experiment": {"plant", "control", "vehicle"},
    "bus": {"experiment", "canlog", "app", "control", "protocol", "plant", "vehicle", "hal",
            "hal/inmemory", "hal/linux"},
    "report": {"experiment", "control", "plant", "vehicle"},
    "campaign": {"report", "experiment", "control", "plant", "vehicle"},
    "cli": {"bus", "report", "campaign", "experiment", "canlog", "app", "control", "protocol", "plant",
            "vehicle", "hal", "hal/inmemory", "hal/linux"},
    "replay": {"canlog", "experiment", "app", "control", "protocol", "plant", "vehicle", "hal",
               "hal/linux"},
}
# CMake targets of each layer (what target_link_libraries may name).
TARGETS = {
    "sftc_hal": "hal", "sftc_hal_inmemory": "hal/inmemory", "sftc_hal_linux": "hal/linux",
    "sftc_hal_cortex_m": "hal/cortex_m", "sftc_vehicle": "vehicle", "sftc_control": "control",
    "sftc_protocol": "protocol", "sftc_ecu_app": "app", "sftc_ecu_skeleton": "image",
    "sftc_plant": "plant", "sftc_canlog": "canlog", "sftc_experiment": "experiment",
    "sftc_bus": "bus", "sftc_report": "report", "sftc_campaign": "campaign", "sftc_cli": "cli", "sftc-sil": "cli",
    "sftc-ecu": "cli", "sftc-plant": "cli", "sftc-can-proxy": "cli", "sftc_replay": "replay",
    "sftc-replay": "replay", "sftc_bench_playback": "replay",
}


def layer_of(path):
    best = None
    for folder, layer in FOLDERS.items():
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(best[0]):
                best = (folder, layer)
    return best[1] if best else None


def include_layer(name, own):
    for prefix, layer in INCLUDE_PREFIXES:
        if name.startswith(prefix):
            return layer
    return own  # a private header beside the file


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    problems = []
    files = checked = 0
    for top in ("hal", "firmware", "plant", "sil", "tools"):
        for dirpath, _, names in os.walk(os.path.join(root, top)):
            for n in sorted(names):
                full = os.path.join(dirpath, n)
                rel = os.path.relpath(full, root)
                if top == "tools" and n.endswith((".cpp", ".hpp", ".h", ".cc")):
                    problems.append(f"{rel}:1: C++ in tools/ (tools/ holds scripts only)")
                    continue
                layer = layer_of(rel)
                if layer is None:
                    continue
                if n.endswith((".cpp", ".hpp")):
                    files += 1
                    with open(full, encoding="utf-8") as f:
                        for lineno, line in enumerate(f, 1):
                            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                            if not m:
                                continue
                            checked += 1
                            used = include_layer(m.group(1), layer)
                            if used != layer and used not in ALLOWED[layer]:
                                problems.append(f"{rel}:{lineno}: {layer} includes {m.group(1)} "
                                                f"({used}: not below {layer})")
                elif n == "CMakeLists.txt":
                    text = open(full, encoding="utf-8").read()
                    for m in re.finditer(r"target_link_libraries\(\s*(\S+)([^)]*)\)", text):
                        target, deps = m.group(1), m.group(2).split()
                        own = TARGETS.get(target)
                        if own is None:
                            continue
                        lineno = text[:m.start()].count("\n") + 1
                        for d in deps:
                            used = TARGETS.get(d)
                            if used and used != own and used not in ALLOWED[own]:
                                problems.append(f"{rel}:{lineno}: {target} ({own}) links {d} "
                                                f"({used}: not below {own})")
    for p in problems:
        print(p)
    print(f"check-layers: {files} files, {checked} includes: "
          f"{'clean' if not problems else str(len(problems)) + ' violations'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
