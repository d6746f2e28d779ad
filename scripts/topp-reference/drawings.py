#!/usr/bin/env python3
"""toppra (pip `toppra`, 0.6.x) on the joint paths of scriber's fastest timing, for
crates/scriber/tests/it/algorithm/topp_drawings.rs.

For each case, `cargo run --example fastest_problem` writes the first pass of the scenario's
fastest timing: each piece's grid (arc length, m), the joints and their derivatives q'(s),
q''(s) at the grid points, the torque rows (scriber's inverse dynamics along the path plus the
wall's press and friction, a u + b x + c within the rating) and the duration scriber's TOPP-RA
found. toppra times each piece from rest to rest on the same grid with its own joint velocity
and acceleration constraints (built by toppra from q'(s) and q''(s) and the robot's limits)
and the torque rows as a canonical linear constraint, collocation discretization. This writes
the durations to crates/scriber/tests/data/topp_drawings.json.

  python3 -m venv .venv && .venv/bin/pip install toppra==0.6.* numpy
  .venv/bin/python scripts/topp-reference/drawings.py
"""
import importlib.metadata
import json
import os
import subprocess
import tempfile

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint
from toppra.constraint import DiscretizationType, LinearConstraint

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASES = [
    # (scenario, what binds)
    ("examples/whiteboard-ur5e-logo.toml", "UR5e logo: rated torques of joints 1 and 2, joint speeds"),
    ("examples/whiteboard-panda.toml", "Panda: joint accelerations and speeds"),
    ("examples/polishing-ur10e.toml", "UR10e polishing at 40 N: joint speeds and rated torques"),
]


class GridPath(toppra.interpolator.AbstractGeometricPath):
    """The joint path at the grid points scriber gave, with its derivatives; toppra
    evaluates it only there."""

    def __init__(self, grid, q, dq, ddq):
        self.grid = np.asarray(grid)
        self.values = [np.asarray(q), np.asarray(dq), np.asarray(ddq)]

    def __call__(self, path_positions, order=0):
        s = np.atleast_1d(np.asarray(path_positions, dtype=float))
        index = np.searchsorted(self.grid, s)
        index = np.clip(index, 0, len(self.grid) - 1)
        if not np.allclose(self.grid[index], s, rtol=0, atol=1e-12):
            raise ValueError("the path is known at its grid points only")
        out = self.values[order][index]
        return out[0] if np.ndim(path_positions) == 0 else out

    @property
    def dof(self):
        return self.values[0].shape[1]

    @property
    def path_interval(self):
        return np.array([self.grid[0], self.grid[-1]])

    @property
    def waypoints(self):
        return None


class RowConstraint(LinearConstraint):
    """lower <= a u + b x + c <= upper at each grid point, from given rows."""

    def __init__(self, rows):
        super().__init__()
        rows = np.asarray(rows)  # (N + 1, m, 5)
        self.rows = rows
        self.dof = rows.shape[1]
        self.identical = False
        self.discretization_type = DiscretizationType.Collocation

    def compute_constraint_params(self, path, gridpoints):
        r = self.rows
        m = r.shape[1]
        eye = np.eye(m)
        F = np.tile(np.vstack([eye, -eye]), (r.shape[0], 1, 1))
        g = np.hstack([r[:, :, 4], -r[:, :, 3]])
        return r[:, :, 0], r[:, :, 1], r[:, :, 2], F, g, None, None


def limits(values):
    big = 1e9  # no limit
    v = np.array([big if x is None else x for x in values])
    return np.stack([-v, v], axis=1)


def solve_piece(piece, velocity, acceleration):
    grid = np.asarray(piece["grid"])
    path = GridPath(grid, piece["q"], piece["dq"], piece["ddq"])
    constraints = [toppra.constraint.JointVelocityConstraint(limits(velocity))]
    if any(a is not None for a in acceleration):
        constraints.append(
            toppra.constraint.JointAccelerationConstraint(
                limits(acceleration), discretization_scheme=DiscretizationType.Collocation
            )
        )
    if piece["torque_rows"] and piece["torque_rows"][0]:
        constraints.append(RowConstraint(piece["torque_rows"]))
    instance = toppra.algorithm.TOPPRA(constraints, path, gridpoints=grid, solver_wrapper="seidel")
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    sd = np.asarray(sd)
    return float(np.sum(2.0 * np.diff(grid) / (sd[:-1] + sd[1:])))


def main():
    out = {"source": "toppra " + importlib.metadata.version("toppra"), "cases": []}
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "scriber", "--example", "fastest_problem"], cwd=ROOT, check=True
    )
    with tempfile.TemporaryDirectory() as tmp:
        for scenario, binds in CASES:
            problem_file = os.path.join(tmp, "problem.json")
            subprocess.run(
                [os.path.join(ROOT, "target/release/examples/fastest_problem"), scenario, problem_file],
                cwd=ROOT,
                check=True,
                stdout=subprocess.DEVNULL,
            )
            with open(problem_file) as f:
                problem = json.load(f)
            durations = [
                solve_piece(p, problem["velocity_limit"], problem["acceleration_limit"]) for p in problem["pieces"]
            ]
            scriber = [p["duration_s"] for p in problem["pieces"]]
            case = {
                "scenario": scenario,
                "binds": binds,
                "grid_points": sum(len(p["grid"]) for p in problem["pieces"]),
                "piece_durations_s": durations,
                "duration_s": sum(durations),
            }
            out["cases"].append(case)
            gap = max(abs(a - b) / b for a, b in zip(durations, scriber))
            print(
                f"{scenario}: toppra {case['duration_s']:.9f} s, scriber {sum(scriber):.9f} s, "
                f"{len(durations)} pieces, {case['grid_points']} grid points, largest piece gap {gap:.2e}"
            )
    path = os.path.join(ROOT, "crates/scriber/tests/data/topp_drawings.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
