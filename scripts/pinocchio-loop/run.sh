#!/usr/bin/env bash
# The founding report's loop against a Pinocchio C++ loop of the same kernels, built and
# timed in the same run (scriber's goal: its loop at most 0.2x Pinocchio's).
#
#   bash scripts/pinocchio-loop/run.sh          # VENV (default /tmp/scriber-pinocchio-venv)
#
# Needs Python 3.11 (a venv with pin 4.1.0 and cmeel-eigen, the headers and libraries of
# Pinocchio's wheel) and g++. Prints both times and the ratio.
set -euo pipefail
cd "$(dirname "$0")/../.."
venv=${VENV:-/tmp/scriber-pinocchio-venv}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q pin==4.1.0 numpy cmeel-eigen
fi
prefix=$("$venv/bin/python" -c 'import cmeel, sys; print(cmeel.__path__[0] + ".prefix")' 2>/dev/null \
    || ls -d "$venv"/lib/python3*/site-packages/cmeel.prefix)
"$venv/bin/python" scripts/pinocchio-loop/model.py "$work/model.bin"
# The BOOST_MPL limits are those of Pinocchio's CMake configuration (its variants need 30).
g++ -O3 -DNDEBUG -std=c++17 -w -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -I"$prefix/include" -I"$prefix/include/eigen3" \
    scripts/pinocchio-loop/loop.cpp -o "$work/loop" \
    -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" -lpinocchio_default -lboost_serialization
cargo run -q --release -p scriber --example loop_inputs -- "$work/inputs.txt" | tee "$work/ours.txt"
"$work/loop" "$work/model.bin" "$work/inputs.txt" | tee "$work/theirs.txt"
ours=$(sed -E 's/.*: ([0-9.]+) ms.*/\1/' "$work/ours.txt")
theirs=$(sed -E 's/.*: ([0-9.]+) ms.*/\1/' "$work/theirs.txt")
python3 -c "print(f'ratio scriber / pinocchio: {$ours / $theirs:.2f}x')"
