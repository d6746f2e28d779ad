#!/bin/sh
# Queues the sweep's shards as a Slurm job array and the merge to run when every shard has
# succeeded (afterok): the merged sweep lands in $WORK/merged.
#
#   sh examples/cluster/slurm-submit.sh
set -eu
cd "$(dirname "$0")/../.."
. examples/cluster/sweep.env
mkdir -p "$WORK/logs"
array=$(sbatch --parsable --array="1-$SHARDS" --output="$WORK/logs/shard-%a.out" \
    examples/cluster/slurm-shards.sbatch)
sbatch --parsable --dependency="afterok:${array%%;*}" --job-name=scriber-merge \
    --output="$WORK/logs/merge.out" --wrap "sh examples/cluster/merge.sh"
echo "queued the $SHARDS shards as job $array and the merge after them; results in $WORK/merged"
