#!/bin/sh
# From a checked drawing to the robot: the UR5e whiteboard scenario
# (examples/whiteboard-ur5e.toml) exported for a UR controller, for ROS 2 and as CSV, and
# the CSV replayed as a robot's log would be. See docs/export.md for running the program on
# a UR and playing the YAML to a ROS 2 controller.
#
#   sh examples/export-whiteboard.sh [OUT]      (default OUT: scriber-export-whiteboard)
#
# Set SCRIBER to the binary to use (default: target/release/scriber, else `scriber` on PATH).
set -eu
cd "$(dirname "$0")/.."
scriber=${SCRIBER:-target/release/scriber}
[ -x "$scriber" ] || scriber=scriber
out=${1:-scriber-export-whiteboard}
mkdir -p "$out"

# A URScript program: set_tcp/set_payload from the scenario's tool, an approach pose 1 cm off
# the board, force_mode pressing 8 N along the board's normal while the pen is down, one
# servoj every 2 ms (an e-Series; --controller cb3 for 8 ms), a retract. A motion the verdict
# finds infeasible is refused (exit 1) unless --allow-infeasible.
"$scriber" export examples/whiteboard-ur5e.toml --to urscript --out "$out/drawing.script"

# A trajectory_msgs/msg/JointTrajectory in YAML, with the UR driver's joint names, at the
# run's own samples (200 Hz here; --rate resamples).
"$scriber" export examples/whiteboard-ur5e.toml --to ros2-yaml --out "$out/trajectory.yaml"

# The joint trajectory at 250 Hz: time_s, q<i>_rad, qd<i>_rad_s, qdd<i>_rad_s2, pen_down.
"$scriber" export examples/whiteboard-ur5e.toml --to csv --rate 250 --out "$out/trajectory.csv"

# The CSV replayed: torques and the verdict along these joints (a log from the robot reads
# the same way), interpolated at the scenario's samples.
"$scriber" draw examples/whiteboard-ur5e.toml --joints "$out/trajectory.csv" --quiet --out "$out/replayed"
echo "wrote $out/drawing.script, $out/trajectory.yaml, $out/trajectory.csv and $out/replayed/"
