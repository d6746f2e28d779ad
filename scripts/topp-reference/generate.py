#!/usr/bin/env python3
"""Reference time-optimal parametrizations from toppra (pip `toppra`, 0.6.x), for
crates/scriber/tests/it/algorithm/topp_reference.rs.

The path is analytic, so both sides evaluate the same q(s), q'(s), q''(s): joint j follows
q_j(s) = A_j sin(w_j s + p_j) for s in [0, 1]. toppra times it under joint velocity and
acceleration limits on a uniform grid, at rest at both ends; this writes the grid, the
squared path speed s'^2 at each grid point and the duration to
crates/scriber/tests/data/topp_reference.json.

  python3 -m venv .venv && .venv/bin/pip install toppra==0.6.* numpy
  .venv/bin/python scripts/topp-reference/generate.py
"""
import importlib.metadata
import json
import os

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint

AMPLITUDE = np.array([0.8, 0.5, 1.2, 0.3, 0.9, 0.6])
FREQUENCY = np.array([2.0, 3.0, 1.5, 5.0, 2.5, 4.0])
PHASE = np.array([0.1, 0.7, -0.4, 1.1, 0.0, -0.9])
VELOCITY = np.array([1.0, 0.8, 1.5, 2.0, 1.2, 2.5])
ACCELERATION = np.array([3.0, 2.0, 4.0, 6.0, 5.0, 8.0])


class SinePath(toppra.interpolator.AbstractGeometricPath):
    """q_j(s) = A_j sin(w_j s + p_j), s in [0, 1], with its exact derivatives."""

    def __call__(self, path_positions, order=0):
        s = np.atleast_1d(np.asarray(path_positions, dtype=float))[:, None]
        angle = FREQUENCY * s + PHASE
        if order == 0:
            out = AMPLITUDE * np.sin(angle)
        elif order == 1:
            out = AMPLITUDE * FREQUENCY * np.cos(angle)
        elif order == 2:
            out = -AMPLITUDE * FREQUENCY**2 * np.sin(angle)
        else:
            raise ValueError(order)
        return out[0] if np.ndim(path_positions) == 0 else out

    @property
    def dof(self):
        return len(AMPLITUDE)

    @property
    def path_interval(self):
        return np.array([0.0, 1.0])

    @property
    def waypoints(self):
        return None


def solve(points):
    grid = np.linspace(0.0, 1.0, points)
    constraints = [
        toppra.constraint.JointVelocityConstraint(np.stack([-VELOCITY, VELOCITY], axis=1)),
        toppra.constraint.JointAccelerationConstraint(
            np.stack([-ACCELERATION, ACCELERATION], axis=1),
            discretization_scheme=toppra.constraint.DiscretizationType.Collocation,
        ),
    ]
    instance = toppra.algorithm.TOPPRA(constraints, SinePath(), gridpoints=grid, solver_wrapper="seidel")
    sdd, sd, _ = instance.compute_parameterization(0.0, 0.0)
    sd = np.asarray(sd)
    duration = float(np.sum(2.0 * np.diff(grid) / (sd[:-1] + sd[1:])))
    return {"points": points, "x": (sd**2).tolist(), "duration_s": duration}


def main():
    out = {
        "source": "toppra " + importlib.metadata.version("toppra"),
        "path": "q_j(s) = A_j sin(w_j s + p_j), s in [0, 1]",
        "amplitude": AMPLITUDE.tolist(),
        "frequency": FREQUENCY.tolist(),
        "phase": PHASE.tolist(),
        "velocity_limit": VELOCITY.tolist(),
        "acceleration_limit": ACCELERATION.tolist(),
        "cases": [solve(101), solve(1001)],
    }
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    path = os.path.join(root, "crates/scriber/tests/data/topp_reference.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    for case in out["cases"]:
        print(f"{case['points']} grid points: {case['duration_s']:.9f} s")


if __name__ == "__main__":
    main()
