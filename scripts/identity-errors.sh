#!/usr/bin/env bash
# Checks that a change left scriber's error messages alone: runs every case of the bad-input
# corpus (crates/scriber-cli/tests/bad-inputs/, one folder a case with its `args`) with two
# scriber binaries and compares the exit status and the whole of standard error.
#
#   scripts/identity-errors.sh BASE_BIN [NEW_BIN]     # NEW_BIN: target/release/scriber
set -euo pipefail
cd "$(dirname "$0")/.."
base_bin=$(realpath "$1")
new_bin=$(realpath "${2:-target/release/scriber}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
differ=0
total=0
for case in crates/scriber-cli/tests/bad-inputs/*/; do
    case=$(realpath "${case%/}")
    name=$(basename "$case")
    [[ -f $case/args ]] || continue
    total=$((total + 1))
    for side in base new; do
        bin=$base_bin
        [[ $side == new ]] && bin=$new_bin
        out="$work/$side-out"
        rm -rf "$out"
        args=()
        while IFS= read -r line; do
            line=${line//\{dir\}/$case}
            line=${line//\{out\}/$out}
            args+=("$line")
        done <"$case/args"
        status=0
        (cd "$case" && "$bin" "${args[@]}") >/dev/null 2>"$work/$side.err" </dev/null || status=$?
        sed -i "s#$work/$side-out#OUT#g" "$work/$side.err"
        echo "$status" >>"$work/$side.err"
    done
    if ! cmp -s "$work/base.err" "$work/new.err"; then
        differ=$((differ + 1))
        echo "== $name"
        diff "$work/base.err" "$work/new.err" || true
    fi
done
echo "$total cases, $differ with a different message or exit status"
[[ $differ == 0 ]]
