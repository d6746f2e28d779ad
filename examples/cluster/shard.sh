#!/bin/sh
# Shard I of the sweep in sweep.env, into $WORK/shard-I:
#
#   sh examples/cluster/shard.sh I          (1 <= I <= SHARDS)
#
# The Slurm script passes $SLURM_ARRAY_TASK_ID, the Kubernetes manifest
# $JOB_COMPLETION_INDEX + 1 (Kubernetes counts from 0, scriber's --shard from 1). Set JOBS
# to the cores the shard may use (default: every core it sees).
set -eu
cd "$(dirname "$0")/../.."
. examples/cluster/sweep.env
i=${1:?usage: shard.sh I, with 1 <= I <= SHARDS}
mkdir -p "$WORK"
# Shard I runs the grid's runs (I-1)*R/N up to I*R/N (R runs, N shards): equal slices, in
# grid order. Its folder holds sweep.csv and sweep.jsonl of those runs and shard.json, what
# it ran. A shard that is run again replaces its folder as a whole.
sweep --shard "$i/$SHARDS" ${JOBS:+--jobs "$JOBS"} --out "$WORK/shard-$i" --quiet
