#!/usr/bin/env bash
# Style and static checks of the firmware core: clang-format (the top-level .clang-format) and
# clang-tidy (the top-level .clang-tidy) on firmware/. Usage: tools/lint.sh BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: tools/lint.sh BUILD_DIR (with compile_commands.json)}
files=$(find firmware -name '*.cpp' -o -name '*.hpp' | sort)
clang-format --dry-run --Werror $files
clang-tidy --quiet -p "$build" $(find firmware -path "*/src/*.cpp" | sort) 2> >(grep -v "warnings generated" >&2)
echo "lint: clean ($(echo "$files" | wc -l) files)"
