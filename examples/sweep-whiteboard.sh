#!/bin/sh
# Where should the board go? The UR5e whiteboard scenario (examples/whiteboard-ur5e.toml)
# run over 5 heights x 5 sideways places of the drawing's origin on the board: 25 full
# simulations (IK start, closed-loop tracking, full dynamics), on every core, in about a
# second with a release build.
#
#   sh examples/sweep-whiteboard.sh [OUT]      (default OUT: scriber-sweep-whiteboard)
#
# Set SCRIBER to the binary to use (default: target/release/scriber, else `scriber` on PATH).
set -eu
cd "$(dirname "$0")/.."
scriber=${SCRIBER:-target/release/scriber}
[ -x "$scriber" ] || scriber=scriber
out=${1:-scriber-sweep-whiteboard}

# --vary KEY=START:STOP:COUNT takes COUNT evenly spaced values, both ends included; the keys
# are the scenario file's, as `scriber draw --set` names them (0-based indices).
#   rows of the heatmap:    wall.point[2], the drawing's height above the robot's base, m
#   columns of the heatmap: wall.point[1], its place along the board (base y), m
# --set applies to every run (here the file's own force, spelt out as an example).
"$scriber" sweep examples/whiteboard-ur5e.toml \
    --vary 'wall.point[2]=0.25:0.65:5' \
    --vary 'wall.point[1]=-0.4:0.2:5' \
    --set contact.force=8 \
    --out "$out"

# One row a run, in grid order (the first --vary varies slowest):
#   wall.point[2],wall.point[1],feasible,first_violation,limiting_joint,limiting_share,...
# The closing lines name the best feasible run (largest force headroom) and the
# `scriber draw ... --set ...` line that reruns it with every output.
test -s "$out/sweep.csv"
test -s "$out/heatmap.png"
