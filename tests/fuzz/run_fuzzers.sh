#!/bin/sh
# Runs every fuzz target of a fuzz build (tests/fuzz/CMakeLists.txt) on its seed corpus, two at a
# time (this machine's two cores), each for SECONDS of wall time or, with RUNS > 0, for RUNS
# executions. A crash, a hang (-timeout), a leak or a sanitizer report fails the target; its input
# is kept in OUT_DIR/<target>/ as crash-*, timeout-* or leak-*.
#   tests/fuzz/run_fuzzers.sh BUILD_FUZZ CORPUS_DIR OUT_DIR SECONDS [RUNS]
# Prints one line per target: executions, seconds, corpus size. Exits non-zero when any failed.
# FUZZ_TARGETS="a b" runs only those.
set -eu
build=$(realpath "$1")
corpus=$(realpath "$2")
mkdir -p "$3"
out=$(realpath "$3")
seconds=$4
runs=${5:-0}
targets=${FUZZ_TARGETS:-"scenario_yaml set_spec vary_spec reference_csv batch_manifest failure_json samples_csv measurement_log"}

one() {
  t=$1
  # A private working folder: nothing an input names (a plug-in, a relative path) is found there,
  # and what a target might write stays out of the checkout.
  mkdir -p "$out/$t/work" "$out/$t/corpus"
  cp "$corpus/$t"/* "$out/$t/corpus/"
  limit="-max_total_time=$seconds"
  [ "$runs" -gt 0 ] && limit="-runs=$runs"
  if (cd "$out/$t/work" && TMPDIR="$out/$t/work" \
      "$build/tests/fuzz/${t}_fuzz" "$limit" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$out/$t/" "$out/$t/corpus" \
      >"$out/$t/log.txt" 2>&1); then
    status=ok
  else
    status=FAILED
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t/log.txt")
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$out/$t/log.txt")
  echo "$t: $status, ${execs:-?} executions in ${secs:-?} s, corpus $(ls "$out/$t/corpus" | wc -l) inputs"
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
