#!/usr/bin/env bash
# Builds scriber's fuzz targets (fuzz/) and runs each for a short time; exits non-zero when a
# target crashes (panics, aborts, times out or runs out of memory). Needs only the Rust
# toolchain: it installs cargo-fuzz when missing, and RUSTC_BOOTSTRAP=1 lets the stable
# compiler take the nightly flags cargo-fuzz passes (coverage instrumentation).
#
#   scripts/fuzz-smoke.sh            # 12 s a target, all five: about a minute of fuzzing
#   FUZZ_SECONDS=300 scripts/fuzz-smoke.sh scenario svg   # longer, chosen targets
#
# Crashing inputs land in fuzz/artifacts/TARGET/; keep the ones worth keeping in
# fuzz/regressions/TARGET/ once fixed (every file there is run again first and must not
# crash); fuzz/regressions/open/TARGET/ holds found crashes not fixed yet (not run).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${FUZZ_SECONDS:-12}
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(scenario robot_file urdf svg simulate)
fi
export RUSTC_BOOTSTRAP=1

# libfuzzer-sys compiles libFuzzer (C++) with the cc crate.
if ! command -v "${CXX:-c++}" >/dev/null 2>&1; then
    echo "fuzz-smoke: no C++ compiler (${CXX:-c++}) for libFuzzer: install g++ or clang, or set CXX" >&2
    exit 2
fi

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "== installing cargo-fuzz (about a minute and a half on two cores)"
    cargo install cargo-fuzz --locked
fi

# No sanitizer: the readers are safe Rust, so AddressSanitizer would find nothing a panic
# does not, at half the speed. Debug assertions stay on (overflow checks).
flags=(--sanitizer none --debug-assertions)
echo "== building the fuzz targets"
for target in "${targets[@]}"; do
    cargo fuzz build "${flags[@]}" "$target" >/dev/null
done

status=0
for target in "${targets[@]}"; do
    regressions=fuzz/regressions/$target
    if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
        echo "== $target: known inputs in $regressions"
        cargo fuzz run "${flags[@]}" "$target" "$regressions"/* -- -runs=1 -timeout=10 ||
            status=1
    fi
    echo "== $target: $seconds s"
    # A scratch copy of the seeds: the run adds what it finds there, not to the committed set.
    work=$(mktemp -d)
    cp -r "fuzz/corpus/$target/." "$work/"
    rc=0
    cargo fuzz run "${flags[@]}" "$target" "$work" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 >"$work.log" 2>&1 || rc=$?
    grep -E '^#[0-9]+ +DONE|^stat::number_of_executed_units|^stat::peak_rss_mb|panicked|SUMMARY|deadly signal|ERROR:' "$work.log" || true
    if [ "$rc" -ne 0 ]; then
        tail -n 40 "$work.log"
        echo "!! $target crashed (exit $rc): the input is in fuzz/artifacts/$target/"
        status=1
    fi
    rm -rf "$work" "$work.log"
done
exit $status
