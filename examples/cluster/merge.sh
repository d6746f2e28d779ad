#!/bin/sh
# Joins the shards of the sweep in sweep.env into $WORK/merged: exactly the sweep.csv,
# sweep.jsonl and heatmap the unsharded sweep writes. Refuses (exit status 2) when a shard
# is missing, given twice, cut short, or of another sweep.
#
#   sh examples/cluster/merge.sh
set -eu
cd "$(dirname "$0")/../.."
. examples/cluster/sweep.env
# The folders may come in any order; the merge puts them in shard order.
"$scriber" sweep merge "$WORK"/shard-* --out "$WORK/merged"
