#!/bin/sh
# The sanitizer and fuzz half of CI (docs/design.md, "Sanitizer and fuzz builds"): one clang build
# with ASan + UBSan (build-san, Debug, -O1) that holds both the test suite and the libFuzzer
# targets, so the libraries are compiled once for the two. Then
#   1. the test suite under ASan, UBSan and LeakSanitizer — any report fails its test — but for
#      the python label (the module would need ASan's runtime preloaded into the interpreter) and,
#      with SANITIZE_LABELS unset, the accuracy label: its closed-loop runs take 13.5 minutes of
#      CPU under the sanitizers, more than CI's budget holds (docs/results.md, "Sanitizers and
#      fuzzing"). SANITIZE_LABELS=all runs every label but python;
#   2. every fuzz target for SECONDS on a seed corpus made by the Release build's executable.
#   scripts/sanitize.sh RELEASE_FIELDTRACK SECONDS [WORK_DIR]
# RELEASE_FIELDTRACK: build/experiments/fieldtrack of the Release build (it writes the corpus
# faster than the sanitized one). WORK_DIR (default build-san/fuzz-work) receives the corpus and
# each target's log; a failing target's input is kept there as crash-*, timeout-* or leak-*.
set -eu
cd "$(dirname "$0")/.."
release_ft=$(realpath "$1")
seconds=$2
work=${3:-build-san/fuzz-work}
jobs=$(nproc)

CC=clang CXX=clang++ cmake -S . -B build-san -DCMAKE_BUILD_TYPE=Debug -DFIELDTRACK_FUZZ=ON \
  -DFIELDTRACK_BUILD_BENCHMARKS=OFF -DFIELDTRACK_PYTHON=OFF
cmake --build build-san -j"$jobs"

# LeakSanitizer's suppressions are for libraries that are not ours; tests/sanitize/lsan.supp says
# why each is there.
exclude='python|accuracy'
[ "${SANITIZE_LABELS:-}" = all ] && exclude=python
LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp" \
  ctest --test-dir build-san --output-on-failure -j"$jobs" -LE "$exclude"

rm -rf "$work"
mkdir -p "$work"
tests/fuzz/make_corpus.sh "$release_ft" "$work/corpus"
tests/fuzz/run_fuzzers.sh build-san "$work/corpus" "$work/findings" "$seconds"
