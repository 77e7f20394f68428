#!/usr/bin/env bash
# Style and static checks of all C++: clang-format (the top-level .clang-format) on every C++ file
# of firmware, hal, plant, sil and tests, and clang-tidy on every translation unit of the host build
# (the top-level .clang-tidy for firmware/ and hal/; the host folders' .clang-tidy relax the
# embedded-only rules). The MCU-only sources (hal/cortex_m, the target images) are checked by the
# same configs through their headers. Usage: tools/lint.sh BUILD_DIR (with compile_commands.json)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: tools/lint.sh BUILD_DIR (with compile_commands.json)}
[ -f "$build/compile_commands.json" ] || { echo "lint: $build/compile_commands.json missing" >&2; exit 2; }
mapfile -t formatted < <(git ls-files '*.cpp' '*.hpp' 2>/dev/null | grep -v '^tests/fuzz/corpus/' ||
  find firmware hal plant sil tests -name '*.cpp' -o -name '*.hpp' | sort)
clang-format --dry-run --Werror "${formatted[@]}"
# Every source the host build compiles (compile_commands.json), bar the libFuzzer entry points.
mapfile -t units < <(python3 - "$build/compile_commands.json" "$PWD" <<'PY'
import json, os, sys
root = sys.argv[2]
seen = set()
for entry in json.load(open(sys.argv[1])):
    path = os.path.relpath(os.path.join(entry["directory"], entry["file"]), root)
    if path.startswith(("..", "build/")) or path in seen:
        continue
    seen.add(path)
    print(path)
PY
)
jobs=$(nproc)
printf '%s\n' "${units[@]}" | sort |
  xargs -P "$jobs" -n 4 clang-tidy --quiet -p "$build" 2> >(grep -v "warnings generated" >&2)
echo "lint: clean (${#formatted[@]} files formatted, ${#units[@]} translation units tidied)"
