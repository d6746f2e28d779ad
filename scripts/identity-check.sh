#!/usr/bin/env bash
# Checks that a change left scriber's numbers alone: runs the default scenario, every
# scenario in examples/ and the CLI tests' scenarios with the scriber of a base revision and
# with the working tree's, and compares byte for byte trajectory.csv, summary.json (without
# its `compute_seconds`, the one value that differs from run to run), the figures, the
# terminal's tables, the warnings and the exit status.
#
#   scripts/identity-check.sh [BASE_REV]     # default BASE_REV: HEAD~1
#
# The base revision is built in a temporary git worktree with its own target folder
# (target/identity-base), so the first run builds scriber twice. SCRIBER_BASE_BIN=path/to/scriber
# uses a binary already built instead. Exit status 0 when every file is identical, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
base_rev=${1:-HEAD~1}
work=$(mktemp -d)
trap 'rm -rf "$work"; git -C "$root" worktree remove --force "$work/base-tree" >/dev/null 2>&1 || true' EXIT

if [[ -n "${SCRIBER_BASE_BIN:-}" ]]; then
    base_bin=$SCRIBER_BASE_BIN
else
    git worktree add --detach -q "$work/base-tree" "$base_rev"
    echo "== building the base revision $(git rev-parse --short "$base_rev")"
    (cd "$work/base-tree" && CARGO_TARGET_DIR="$root/target/identity-base" cargo build --release -q -p scriber-cli)
    base_bin="$root/target/identity-base/release/scriber"
fi
echo "== building the working tree"
cargo build --release -q -p scriber-cli
new_bin="$root/target/release/scriber"

# Each case: a name and the arguments after `draw`.
cases=("default:")
# The examples, and the CLI tests' scenarios (broken limits, a prismatic joint, strokes).
for f in examples/*.toml crates/scriber-cli/tests/data/*.toml; do
    grep -q '^\[\[joints\]\]' "$f" && continue # a robot file, not a scenario
    cases+=("$(basename "$f" .toml):$f")
done

strip_time() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d.pop("compute_seconds",None); print(json.dumps(d,indent=1))' "$1"; }

failed=0
for case in "${cases[@]}"; do
    name=${case%%:*}
    scenario=${case#*:}
    for side in base new; do
        bin=$base_bin
        [[ $side == new ]] && bin=$new_bin
        status=0
        # shellcheck disable=SC2086 # an empty scenario means the built-in default
        "$bin" draw $scenario --no-report --out "$work/$side/$name" >"$work/$side-$name.out" 2>"$work/$side-$name.err" || status=$?
        echo "$status" >"$work/$side-$name.status"
        # The tables name the output folder, which differs between the two sides.
        sed -i "s#$work/$side/#OUT/#g" "$work/$side-$name.out"
    done
    result="identical"
    if ! cmp -s "$work/base-$name.status" "$work/new-$name.status"; then
        result="exit status differs ($(cat "$work/base-$name.status") vs $(cat "$work/new-$name.status"))"
    elif ! cmp -s "$work/base-$name.err" "$work/new-$name.err"; then
        result="warnings differ"
    elif ! cmp -s "$work/base-$name.out" "$work/new-$name.out"; then
        result="terminal output differs"
    elif ! cmp -s "$work/base/$name/trajectory.csv" "$work/new/$name/trajectory.csv"; then
        result="trajectory.csv differs"
    elif ! cmp -s <(strip_time "$work/base/$name/summary.json") <(strip_time "$work/new/$name/summary.json"); then
        result="summary.json differs"
    else
        for figure in shape.svg shape.png torques.svg torques.png; do
            cmp -s "$work/base/$name/$figure" "$work/new/$name/$figure" || result="$figure differs"
        done
    fi
    rows=$(($(wc -l <"$work/new/$name/trajectory.csv") - 1))
    printf '%-26s %8d rows  %s\n' "$name" "$rows" "$result"
    [[ $result == identical ]] || failed=1
done
if [[ $failed == 0 ]]; then
    echo "every trajectory.csv, summary.json (but compute_seconds), figure, table, warning and exit status is identical"
fi
exit $failed
