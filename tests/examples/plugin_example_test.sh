#!/bin/bash
# The out-of-tree plug-in example end to end, as a user meets it: install fieldtrack into a fresh
# prefix, build examples/plugin_controller against the installed package alone, and run the
# installed fieldtrack with the plug-in: its keys listed, a small batch beside the NMPC.
#   plugin_example_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" > "$work/install.log"
# No absolute path of the build or source tree in the installed package.
if grep -rlF -e "$build" -e "$source" "$prefix/lib/cmake" "$prefix/include"; then
  echo "FAIL: the installed package names the build or source tree (files above)"
  exit 1
fi

cmake -S "$source/examples/plugin_controller" -B "$work/carrot" -DCMAKE_PREFIX_PATH="$prefix" \
  > "$work/configure.log"
cmake --build "$work/carrot" > "$work/build.log"
plugin=$work/carrot/libcarrot.so
fieldtrack=$prefix/bin/fieldtrack

"$fieldtrack" keys --plugin "$plugin" > "$work/keys.txt"
grep -q '^carrot.distance_m ' "$work/keys.txt" ||
  { echo "FAIL: fieldtrack keys does not list the plug-in's keys"; exit 1; }
"$fieldtrack" components --plugin "$plugin" > "$work/components.txt"
grep -qF "[$(realpath "$plugin")]" "$work/components.txt" ||
  { echo "FAIL: fieldtrack components does not list the plug-in's controller"; exit 1; }

"$fieldtrack" batch --plugin "$plugin" --set plant=kinematic --set duration_s=60 --runs 2 \
  --jobs 2 --vary controller=nmpc,carrot --out "$work/batch" > "$work/batch.log"
python3 - "$work/batch/batch_summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
alts = {a["label"]: a for a in s["alternatives"]}
for name in ("controller=nmpc", "controller=carrot"):
    a = alts[name]
    assert a["ok"] == 2, (name, a["ok"])
print("batch beside the NMPC:", ", ".join(sorted(alts)))
PY
echo "plug-in example: installed, built out of tree, loaded, batch of 4 runs complete"
