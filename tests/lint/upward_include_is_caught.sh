#!/usr/bin/env bash
# tools/check-layers.py on a copy of the tree with one upward include (the plant including the
# firmware app) and one upward link: it must exit 1 and name both.
# Usage: upward_include_is_caught.sh PYTHON SOURCE_DIR WORKDIR
set -euo pipefail
python=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
for d in hal firmware plant sil tools; do cp -r "$src/$d" "$work/"; done
echo '#include "app/ecu_app.hpp"' >>"$work/plant/src/road.cpp"
sed -i 's/sftc_vehicle PRIVATE/sftc_vehicle sftc_ecu_app PRIVATE/' "$work/plant/CMakeLists.txt"
set +e
out=$("$python" "$work/tools/check-layers.py" "$work")
rc=$?
set -e
echo "$out"
[ "$rc" = 1 ] || { echo "FAIL: exit $rc, expected 1"; exit 1; }
grep -q "plant/src/road.cpp:.*plant includes app/ecu_app.hpp" <<<"$out" || { echo "FAIL: include not named"; exit 1; }
grep -q "sftc_plant (plant) links sftc_ecu_app" <<<"$out" || { echo "FAIL: link not named"; exit 1; }
echo "PASS: the upward include and link are reported"
