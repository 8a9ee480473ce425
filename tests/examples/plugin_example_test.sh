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

# A plug-in may call any function of the installed libraries: each of their objects must be in the
# installed executable, which exports its symbols.
nm -D --defined-only "$prefix/bin/fieldtrack" | awk '{print $3}' | sort -u > "$work/exported.txt"
mkdir -p "$work/objects"
for lib in "$prefix"/lib/libft_*.a; do
  (cd "$work/objects" && rm -f ./*.o && ar x "$lib")
  for o in "$work/objects"/*.o; do
    nm --defined-only -g "$o" | awk '$2 == "T" || $2 == "W" {print $3}' > "$work/defined.txt"
    [ -s "$work/defined.txt" ] || continue
    grep -qxFf "$work/defined.txt" "$work/exported.txt" ||
      { echo "FAIL: $(basename "$lib") $(basename "$o") is not in the executable"; exit 1; }
  done
done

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
# Both alternatives complete on both seeds (the batch's summary lines, from batch_summary.json).
for alternative in controller=nmpc controller=carrot; do
  grep -q "^  $alternative: 2 ok;" "$work/batch.log" ||
    { echo "FAIL: $alternative did not complete on both seeds:"; cat "$work/batch.log"; exit 1; }
done
[ -f "$work/batch/batch_summary.json" ] || { echo "FAIL: no batch_summary.json"; exit 1; }
echo "plug-in example: installed, built out of tree, loaded, batch of 4 runs complete"
