#!/usr/bin/env bash
# How well `scriber sweep` uses its cores: a 200-run sweep of the founding report's scenario
# (examples/report.toml, the pressing force from 1 to 200 N) on one job and on every core,
# with a release build. Prints, for each, the wall time, the sum of the runs' simulate
# time (the `simulate_seconds` column), their ratio (the sweep's overhead on one job: reading
# each cell's scenario, the verdict, the rows) and the speed-up of all cores over one.
#
#   bash scripts/sweep-scaling.sh [RUNS]        (default 200)
#
# Run it on an idle machine: other work on the cores shows up as a smaller speed-up.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-200}
cargo build --release -q -p scriber-cli
scriber=target/release/scriber
cores=$(nproc)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
sweep() {
    local jobs=$1
    local start end
    start=$(date +%s.%N)
    "$scriber" sweep examples/report.toml --vary "contact.force=1:200:$runs" --jobs "$jobs" \
        --quiet --out "$out/jobs-$jobs"
    end=$(date +%s.%N)
    python3 - "$out/jobs-$jobs/sweep.csv" "$start" "$end" "$jobs" <<'PY'
import csv, sys
path, start, end, jobs = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
rows = list(csv.DictReader(open(path)))
simulate = sum(float(r["simulate_seconds"]) for r in rows)
build = sum(float(r["build_seconds"]) for r in rows)
wall = end - start
print(f"jobs {jobs}: {len(rows)} runs in {wall:.3f} s wall; simulate {simulate:.3f} s, build {build:.3f} s summed; "
      f"wall / simulate = {wall / simulate:.3f}; {len(rows) / wall:.1f} runs/s")
PY
}
sweep 1 | tee "$out/one"
sweep "$cores" | tee "$out/all"
python3 - "$out/one" "$out/all" "$cores" <<'PY'
import re, sys
wall = lambda p: float(re.search(r"in ([0-9.]+) s wall", open(p).read()).group(1))
print(f"speed-up on {sys.argv[3]} cores: {wall(sys.argv[1]) / wall(sys.argv[2]):.2f}x")
PY
