#!/bin/sh
# Runs every fuzz target of a fuzz build (tests/fuzz/CMakeLists.txt) on its seed corpus, two at a
# time (this machine's two cores), each for SECONDS of wall time or, with RUNS > 0, for RUNS
# executions. A crash, a hang (-timeout), a leak or a sanitizer report fails the target; its input
# is kept in OUT_DIR/<target>/ as crash-*, timeout-* or leak-*.
#   tests/fuzz/run_fuzzers.sh BUILD_FUZZ CORPUS_DIR OUT_DIR SECONDS [RUNS]
# Prints one line per target: executions, seconds, executions per second of the target's own CPU
# time (the machine may be shared), corpus size. Exits non-zero when any failed.
# FUZZ_TARGETS="a b" runs only those.
set -eu
build=$(realpath "$1")
corpus=$(realpath "$2")
mkdir -p "$3"
out=$(realpath "$3")
seconds=$4
runs=${5:-0}
targets=${FUZZ_TARGETS:-"scenario_yaml set_spec vary_spec reference_csv batch_manifest failure_json samples_csv measurement_log"}

# The targets write every input to a file for the reader that takes a path: on a disk file system
# (ext4) rewriting a file in place starts its writeback at every close, which costs as much as the
# parse. Their scratch folder is in memory where the machine has one (/dev/shm).
shm=/dev/shm
[ -d "$shm" ] && [ -w "$shm" ] || shm=$out
scratch=$(mktemp -d "$shm/fieldtrack-fuzz-XXXXXX")
trap 'rm -rf "$scratch"' EXIT
# ASan keeps freed memory in a quarantine (256 MB by default) to catch a use after free; cycling
# through that much memory per few thousand inputs costs a page fault per fresh page. 16 MB still
# holds the frees of hundreds of inputs of these readers (kilobytes each), so a use after free
# within an input is caught as before. An ASAN_OPTIONS of the caller's own is kept as given.
export ASAN_OPTIONS="${ASAN_OPTIONS:-quarantine_size_mb=16}"
# Each target's CPU time (GNU time, scripts/setup.sh): the rate per CPU second is the figure that
# does not depend on what else the machine runs.
timer="/usr/bin/time -f cpu_s:%U:%S -o"

one() {
  t=$1
  # A private working folder: nothing an input names (a plug-in, a relative path) is found there,
  # and what a target might write stays out of the checkout.
  mkdir -p "$out/$t/work" "$out/$t/corpus" "$scratch/$t"
  cp "$corpus/$t"/* "$out/$t/corpus/"
  limit="-max_total_time=$seconds"
  [ "$runs" -gt 0 ] && limit="-runs=$runs"
  if (cd "$out/$t/work" && TMPDIR="$scratch/$t" \
      $timer "$out/$t/time.raw" "$build/tests/fuzz/${t}_fuzz" "$limit" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$out/$t/" "$out/$t/corpus" \
      >"$out/$t/log.txt" 2>&1); then
    status=ok
  else
    status=FAILED
  fi
  awk -F: '/^cpu_s:/ { printf "cpu_s: %.1f\n", $2 + $3 }' "$out/$t/time.raw" >"$out/$t/time.txt" 2>/dev/null || :
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t/log.txt")
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$out/$t/log.txt")
  cpu=$(sed -n 's/^cpu_s: *//p' "$out/$t/time.txt")
  rate=$(awk -v n="${execs:-0}" -v c="${cpu:-0}" 'BEGIN { if (c > 0) printf "%.0f", n / c; else print "?" }')
  echo "$t: $status, ${execs:-?} executions in ${secs:-?} s, ${rate}/s of CPU (${cpu:-?} s), corpus $(ls "$out/$t/corpus" | wc -l) inputs"
  [ "$status" = ok ] || { tail -n 30 "$out/$t/log.txt"; return 1; }
}

failed=0
set -- $targets
while [ $# -gt 0 ]; do
  one "$1" >"$out/$1.result" 2>&1 &
  first=$!
  second=""
  if [ $# -gt 1 ]; then
    one "$2" >"$out/$2.result" 2>&1 &
    second=$!
  fi
  wait "$first" || failed=1
  [ -z "$second" ] || wait "$second" || failed=1
  cat "$out/$1.result"
  [ $# -gt 1 ] && cat "$out/$2.result" && shift
  shift
done
exit $failed
