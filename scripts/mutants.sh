#!/usr/bin/env bash
# Mutation testing of the modules that carry scriber's verdicts and numbers, with
# cargo-mutants (installed when missing: `cargo install cargo-mutants --locked`, about three
# minutes on two cores). Each module is mutated on its own, with only the tests that cover it
# (its unit tests and the integration tests named by a filter), one mutant at a time.
#
#   scripts/mutants.sh                    # every module below, in this order
#   scripts/mutants.sh summary verdict    # chosen modules
#   MUTANTS_ARGS="--re force_headroom" scripts/mutants.sh summary   # narrower still
#
# Modules (name: file; tests run; mutants; minutes measured on two shared cores, debug):
#   summary:    task/outcome/summary.rs   lib + it, filter "outcome"     104  28
#   verdict:    task/outcome/verdict.rs   lib + it, filter "outcome"      65  ~17
#   urdf:       model/urdf.rs             lib + it, filter "urdf"         83  23
#   compare:    algorithm/compare/mod.rs  lib, filter "compare"           43  (~10, estimated)
#   order:      task/drawing/order.rs     lib + it, filter "order"       315  (~75, estimated)
#   set:        scriber-cli output/set.rs bin + it, "set|faults"          54  15
#   clearance:  task/wall/clearance.rs    lib + it, "clearance|wall"      20  (~5, estimated)
#   redundancy: task/redundancy.rs        lib + it, filter "redundancy"   88  18
#   svg:        task/drawing/svg.rs       lib + it, filter "svg"          98  33
#   spike:      task/simulate/spike.rs    lib + it, filter "spike"        (~60, estimated)
# About 15 s a mutant: an incremental build (3 to 13 s) and the filtered tests (6 to 18 s).
# Re-running a module after adding tests: MUTANTS_ARGS=--iterate skips the mutants its
# mutants.out/ already records as caught.
# compare/fit.rs and report.rs (the fit's numerics, the report's
# text) are not in the list: some 200 more mutants, run them with
# `MUTANTS_ARGS="--file crates/scriber/src/algorithm/compare/fit.rs" scripts/mutants.sh compare`.
#
# The mutants are tried in the source tree itself (`--in-place`: no copy, so no cold build
# of the workspace for each module), which the script refuses on a tree with uncommitted
# changes and checks is unchanged afterwards. Results: mutants.out/MODULE/ (caught.txt,
# missed.txt, unviable.txt, timeout.txt), and a count per module at the end. Exit status 1
# when a mutant was missed or timed out.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! cargo mutants --version >/dev/null 2>&1; then
    echo "== installing cargo-mutants"
    cargo install cargo-mutants --locked
fi
if ! git diff --quiet || ! git diff --cached --quiet; then
    echo "mutants: the tree has uncommitted changes; commit or stash them first (mutants are tried in place)" >&2
    exit 2
fi

lib=crates/scriber/src
declare -A file=(
    [summary]=$lib/task/outcome/summary.rs
    [verdict]=$lib/task/outcome/verdict.rs
    [urdf]=$lib/model/urdf.rs
    [compare]=$lib/algorithm/compare/mod.rs
    [order]=$lib/task/drawing/order.rs
    [set]=crates/scriber-cli/src/output/set.rs
    [clearance]=$lib/task/wall/clearance.rs
    [redundancy]=$lib/task/redundancy.rs
    [svg]=$lib/task/drawing/svg.rs
    [spike]=$lib/task/simulate/spike.rs
)
# cargo test targets, then the test-name filters (any one matches).
declare -A targets=(
    [summary]="--lib --test=it" [verdict]="--lib --test=it" [urdf]="--lib --test=it"
    [compare]="--lib" [order]="--lib --test=it" [set]="--bin=scriber --test=it"
    [clearance]="--lib --test=it" [redundancy]="--lib --test=it" [svg]="--lib --test=it"
    [spike]="--lib --test=it"
)
declare -A filters=(
    [summary]="outcome" [verdict]="outcome" [urdf]="urdf" [compare]="compare"
    [order]="order" [set]="set faults" [clearance]="clearance wall" [redundancy]="redundancy"
    [svg]="svg" [spike]="spike"
)
modules=("$@")
if [ ${#modules[@]} -eq 0 ]; then
    modules=(summary verdict urdf compare order set clearance redundancy svg spike)
fi

status=0
summary_lines=()
for m in "${modules[@]}"; do
    if [ -z "${file[$m]:-}" ]; then
        echo "mutants: no module $m (one of: ${!file[*]})" >&2
        exit 2
    fi
    echo "== $m: ${file[$m]}"
    test_args=()
    for t in ${targets[$m]}; do
        test_args+=("--cargo-test-arg=$t")
    done
    out=mutants.out/$m
    mkdir -p "$out"
    # shellcheck disable=SC2086 # MUTANTS_ARGS is a list of options
    cargo mutants --in-place --baseline skip --no-shuffle \
        --timeout 120 --build-timeout 400 \
        --file "${file[$m]}" ${MUTANTS_ARGS:-} \
        --output "$out" "${test_args[@]}" -- ${filters[$m]} || status=1
    if ! git diff --quiet; then
        echo "mutants: the source tree changed during the run of $m; see git diff" >&2
        exit 3
    fi
    count() { [ -f "$out/mutants.out/$1.txt" ] && wc -l <"$out/mutants.out/$1.txt" || echo 0; }
    summary_lines+=("$m: caught $(count caught), missed $(count missed), unviable $(count unviable), timeout $(count timeout)")
done
echo "== results"
printf '%s\n' "${summary_lines[@]}"
exit $status
