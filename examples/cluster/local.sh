#!/bin/sh
# The cluster sweep on this machine: every shard as the Slurm array and the Kubernetes Job
# would run it (with their index variables), then the merge, then a check that the merged
# files are the unsharded sweep's (apart from the *_seconds timing columns). CI runs it.
#
#   sh examples/cluster/local.sh
set -eu
cd "$(dirname "$0")/../.."
. examples/cluster/sweep.env
rm -rf "$WORK"
# The container's command line of the Kubernetes Job, as the manifest gives it.
pod_command=$(sed -n 's/^ *command: \["sh", "-c", "\(.*\)"\]$/\1/p' examples/cluster/k8s-sweep.yaml)
[ -n "$pod_command" ] || { echo "local.sh: no command line in k8s-sweep.yaml" >&2; exit 1; }
i=1
while [ "$i" -le "$SHARDS" ]; do
    if [ $((i % 2)) -eq 1 ]; then
        # Slurm array task $i: the batch script, with the variables Slurm sets.
        SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=$SHARDS SLURM_CPUS_PER_TASK=1 \
            SLURM_SUBMIT_DIR=$PWD bash examples/cluster/slurm-shards.sbatch
    else
        # The Kubernetes pod of completion index $i - 1.
        JOB_COMPLETION_INDEX=$((i - 1)) sh -c "$pod_command"
    fi
    i=$((i + 1))
done
sh examples/cluster/merge.sh
sweep --out "$WORK/whole" --quiet
# The timings differ from run to run; every other column and the heatmap must not.
drop_seconds() {
    python3 -c '
import csv, json, sys
path = sys.argv[1]
if path.endswith(".csv"):
    rows = list(csv.reader(open(path)))
    keep = [i for i, name in enumerate(rows[0]) if not name.endswith("_seconds")]
    for row in rows:
        print(",".join(row[i] for i in keep))
else:
    for line in open(path):
        print(json.dumps({k: v for k, v in json.loads(line).items() if not k.endswith("_seconds")}))
' "$1"
}
for name in sweep.csv sweep.jsonl; do
    drop_seconds "$WORK/merged/$name" >"$WORK/merged.$name.cmp"
    drop_seconds "$WORK/whole/$name" >"$WORK/whole.$name.cmp"
    cmp "$WORK/merged.$name.cmp" "$WORK/whole.$name.cmp"
done
cmp "$WORK/merged/heatmap.svg" "$WORK/whole/heatmap.svg"
cmp "$WORK/merged/heatmap.png" "$WORK/whole/heatmap.png"
echo "local.sh: the $SHARDS shards merged are the whole sweep ($WORK/merged)"
