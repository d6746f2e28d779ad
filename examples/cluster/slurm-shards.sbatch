#!/bin/bash
# The sweep in sweep.env as a Slurm job array: array task I runs shard I. Submit it with
# slurm-submit.sh, which sets the array's size to SHARDS and queues the merge after it:
#
#   sh examples/cluster/slurm-submit.sh
#
# Run from the repository root on a filesystem the nodes share (sbatch starts the tasks in
# the folder it was called from). Each task uses the cores Slurm gives it.
#SBATCH --job-name=scriber-sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --time=00:30:00
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
# The array's size is the number of shards (slurm-submit.sh sets --array=1-SHARDS).
export SHARDS=${SLURM_ARRAY_TASK_COUNT:-${SHARDS:-4}}
export JOBS=${SLURM_CPUS_PER_TASK:-1}
sh examples/cluster/shard.sh "$SLURM_ARRAY_TASK_ID"
