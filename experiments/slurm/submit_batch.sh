#!/bin/bash
# Submits a fieldtrack batch to Slurm: a job array with one shard per task, then the merge as a
# job that depends on the whole array with afterany (with afterok one failed task would cancel
# the merge). Few coarse shards are best: a freed slot takes 1-3 s to start the next task.
#
#   submit_batch.sh --shards N [--cpus-per-task C] [--fieldtrack PATH] [--parsable]
#                   [--sbatch "OPTIONS"] -- BATCH_ARGS...
#
# BATCH_ARGS are those of `fieldtrack batch` (a scenario or --preset, --runs, --vary, --set,
# --seed, --plugin FILE, --out DIR) without --shard and --jobs, which each task sets: --jobs is the
# task's CPUs.
# Logs go to DIR/slurm/. Prints the two job ids (with --parsable: "ARRAY_ID MERGE_ID").
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
shards=""
cpus=1
fieldtrack=$(command -v fieldtrack || true)
parsable=0
sbatch_options=""

usage() {
  sed -n '2,/^set -euo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//' >&2
  exit 2
}

while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --cpus-per-task) cpus=$2; shift 2 ;;
    --fieldtrack) fieldtrack=$2; shift 2 ;;
    --parsable) parsable=1; shift ;;
    --sbatch) sbatch_options=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "submit_batch.sh: unknown option '$1'" >&2; usage ;;
  esac
done

case "$shards" in
  '' | *[!0-9]* | 0) echo "submit_batch.sh: --shards N needs a positive integer" >&2; usage ;;
esac
if [ -z "$fieldtrack" ] || [ ! -x "$fieldtrack" ]; then
  echo "submit_batch.sh: no fieldtrack executable: give --fieldtrack PATH" >&2
  exit 2
fi
fieldtrack=$(cd "$(dirname "$fieldtrack")" && pwd)/$(basename "$fieldtrack")

# The batch directory, made absolute: the tasks may start in another working directory.
args=("$@")
out=""
out_index=0
for ((i = 0; i < ${#args[@]}; ++i)); do
  case "${args[i]}" in
    --shard | --shard=* | --jobs | --jobs=* | --merge | --merge=*)
      echo "submit_batch.sh: ${args[i]%%=*} is set by the job array, leave it out" >&2
      exit 2 ;;
    --out)
      [ $((i + 1)) -lt ${#args[@]} ] || usage
      out=${args[i + 1]}
      out_index=$((i + 1)) ;;
    --plugin | --plugin=*)
      # Made absolute too; the plug-in must be readable where the tasks run.
      if [ "${args[i]}" = --plugin ]; then
        [ $((i + 1)) -lt ${#args[@]} ] || usage
        args[i]=--plugin=${args[i + 1]}
        unset 'args[i + 1]'
        args=("${args[@]}")
      fi
      file=${args[i]#--plugin=}
      [ -f "$file" ] || { echo "submit_batch.sh: no plug-in file '$file'" >&2; exit 2; }
      args[i]=--plugin=$(cd "$(dirname "$file")" && pwd)/$(basename "$file") ;;
  esac
done
[ -n "$out" ] || { echo "submit_batch.sh: the batch arguments need --out DIR" >&2; exit 2; }
# Created only now that every argument checked out.
mkdir -p "$out/slurm"
out=$(cd "$out" && pwd)
args[out_index]=$out

# shellcheck disable=SC2086  # sbatch_options is a list of words
array_id=$(sbatch --parsable $sbatch_options --array="1-$shards" --cpus-per-task="$cpus" \
  --output="$out/slurm/shard-%a.out" "$here/fieldtrack_array.sbatch" "$fieldtrack" "$shards" \
  "${args[@]}")
array_id=${array_id%%;*}
# shellcheck disable=SC2086
merge_id=$(sbatch --parsable $sbatch_options --dependency="afterany:$array_id" \
  --output="$out/slurm/merge.out" "$here/fieldtrack_merge.sbatch" "$fieldtrack" "$out")
merge_id=${merge_id%%;*}

if [ "$parsable" = 1 ]; then
  echo "$array_id $merge_id"
else
  echo "submitted job array $array_id ($shards shards) and merge job $merge_id (afterany)"
  echo "results: $out/batch_summary.json; logs: $out/slurm/"
fi
