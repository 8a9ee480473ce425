#!/bin/bash
# The merge of a fieldtrack batch run as a Slurm job array (docs/design.md, section 10): batch.csv
# and batch_summary.json from every shard's runs. Submitted by submit_batch.sh with
# --dependency=afterany:<array job>, so it runs even when a shard failed, and names what is missing.
#   sbatch fieldtrack_merge.sbatch FIELDTRACK BATCH_DIR
#SBATCH --job-name=fieldtrack-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

exec "$1" batch --merge "$2"
