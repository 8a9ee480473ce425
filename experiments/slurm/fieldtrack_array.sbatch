#!/bin/bash
# One shard of a fieldtrack batch per task of a Slurm job array (docs/design.md, section 10).
# Submitted by submit_batch.sh as
#   sbatch --array=1-N fieldtrack_array.sbatch FIELDTRACK N BATCH_ARGS...
# Task I runs `FIELDTRACK batch BATCH_ARGS... --shard I/N --jobs <the task's CPUs>` into the batch
# directory that all tasks share. A shard exits 0 when its runs have ended, failed ones included:
# they are recorded in the batch directory, and the merge job names them.
#SBATCH --job-name=fieldtrack-batch
#SBATCH --cpus-per-task=1
set -euo pipefail

fieldtrack=$1
shards=$2
shift 2
exec "$fieldtrack" batch "$@" --shard "${SLURM_ARRAY_TASK_ID}/${shards}" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
