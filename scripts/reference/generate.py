#!/usr/bin/env python3
"""Reference values for scriber's tests, computed by Pinocchio.

URDF robots (examples/urdf/) -> crates/scriber/tests/data/urdf/NAME.ref.json:
  Pinocchio loads the URDF itself (fixed joints become frames, their inertias merged), then
  the joints off the chain from the root to the tip (the Panda's fingers) are locked at
  zero with buildReducedModel, which is what scriber's loader models.

DH robot files (crates/scriber/tests/data/{ur3,puma_mdh}.toml) -> NAME.ref.json:
  the Pinocchio model is built joint by joint from the DH table by the conventions of
  crates/scriber/tests/data/REFERENCE.md. The joint states of the committed files are kept
  (their original seed was not recorded) and every value is recomputed; the script reports
  the largest difference from the committed values before writing.

Per sample: q (within the position limits), qd, qdd, wrench (applied BY the environment ON
the robot at the tip, base-frame components, moment about the tip), pose (4x4), Jacobian
(LOCAL_WORLD_ALIGNED at the tip frame, rows [v; w]), gravity g(q), mass matrix M(q), and
tau = rnea(q, qd, qdd) - J^T wrench.

Usage: python generate.py [--check]   (--check: compare with the committed files only)
"""

import argparse
import json
import platform
import sys
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "crates" / "scriber" / "tests" / "data"
URDF_DIR = ROOT / "examples" / "urdf"
SEED = 20261215
SAMPLES = 40

URDF_ROBOTS = [
    # (reference name, URDF file, tip link)
    ("ur3", "ur3_robot.urdf", "tool0"),
    ("ur5", "ur5_robot.urdf", "tool0"),
    ("ur10", "ur10_robot.urdf", "tool0"),
    ("panda", "panda.urdf", "panda_hand_tcp"),
]
DH_ROBOTS = ["ur3", "puma_mdh"]


def versions():
    return {
        "pinocchio": pin.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }


def evaluate(model, tip_frame, q, qd, qdd, wrench):
    """Every reference quantity at one state, as plain lists."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    pose = data.oMf[tip_frame].homogeneous
    jacobian = pin.computeFrameJacobian(model, data, q, tip_frame, pin.LOCAL_WORLD_ALIGNED)
    gravity = pin.computeGeneralizedGravity(model, data, q)
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T  # crba fills the upper triangle
    tau = pin.rnea(model, data, q, qd, qdd) - jacobian.T @ wrench
    return {
        "q": q.tolist(),
        "qd": qd.tolist(),
        "qdd": qdd.tolist(),
        "wrench": wrench.tolist(),
        "pose": pose.tolist(),
        "jacobian": jacobian.tolist(),
        "gravity": gravity.tolist(),
        "mass_matrix": mass.tolist(),
        "tau": tau.tolist(),
    }


def random_states(model, rng, count):
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    # Continuous joints have no finite limits: draw them in [-pi, pi].
    lower = np.where(np.isfinite(lower), lower, -np.pi)
    upper = np.where(np.isfinite(upper), upper, np.pi)
    for _ in range(count):
        q = rng.uniform(lower, upper)
        qd = rng.uniform(-1.0, 1.0, model.nv)
        qdd = rng.uniform(-1.0, 1.0, model.nv)
        wrench = np.concatenate([rng.uniform(-10.0, 10.0, 3), rng.uniform(-1.0, 1.0, 3)])
        yield q, qd, qdd, wrench


def urdf_reference(name, file, tip):
    full = pin.buildModelFromUrdf(str(URDF_DIR / file))
    tip_frame = full.getFrameId(tip)
    if tip_frame == len(full.frames):
        sys.exit(f"{file}: no frame {tip}")
    chain = set(full.supports[full.frames[tip_frame].parentJoint])
    locked = [j for j in range(1, full.njoints) if j not in chain]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    tip_frame = model.getFrameId(tip)
    rng = np.random.default_rng(SEED)
    samples = [evaluate(model, tip_frame, *state) for state in random_states(model, rng, SAMPLES)]
    print(
        f"{name}: {file} tip {tip}: {full.nq} joints in the file, "
        f"{len(locked)} locked ({', '.join(full.names[j] for j in locked) or 'none'}), {model.nq} in the model"
    )
    return {
        "robot": name,
        "urdf": f"examples/urdf/{file}",
        "tip": tip,
        "joints": list(model.names)[1:],
        "locked_joints": [full.names[j] for j in locked],
        "generator": "scripts/reference/generate.py",
        "seed": SEED,
        "versions": versions(),
        "samples": samples,
    }


def rpy_matrix(rpy):
    return pin.rpy.rpyToMatrix(*rpy)


def dh_model(robot):
    """A Pinocchio model of a scriber robot file (REFERENCE.md's conventions)."""
    model = pin.Model()
    model.gravity.linear = np.array(robot.get("gravity", [0.0, 0.0, -9.81]))
    modified = robot.get("convention", "standard") == "modified"

    def rot_z(a):
        return pin.SE3(pin.utils.rotate("z", a), np.zeros(3))

    def rot_x(a):
        return pin.SE3(pin.utils.rotate("x", a), np.zeros(3))

    def trans(x, y, z):
        return pin.SE3(np.eye(3), np.array([x, y, z]))

    def fixed(row):
        a, alpha, d, theta = row["a"], row["alpha"], row["d"], row.get("theta", 0.0)
        if modified:
            return rot_x(alpha) * trans(a, 0, 0) * rot_z(theta) * trans(0, 0, d)
        return rot_z(theta) * trans(0, 0, d) * trans(a, 0, 0) * rot_x(alpha)

    parent = 0
    previous = pin.SE3.Identity()
    joint_from_link = pin.SE3.Identity()
    for i, row in enumerate(robot["joints"]):
        kind = row.get("kind", "revolute")
        joint_model = pin.JointModelRZ() if kind == "revolute" else pin.JointModelPZ()
        # Standard: joint i moves about z of DH frame i-1; link frame i sits at the fixed
        # part in it. Modified: the fixed part places joint i, which is link frame i.
        placement, joint_from_link = (fixed(row), pin.SE3.Identity()) if modified else (previous, fixed(row))
        parent = model.addJoint(parent, joint_model, placement, f"joint{i + 1}")
        if "limits" in row:
            model.lowerPositionLimit[i], model.upperPositionLimit[i] = row["limits"]
        ixx, iyy, izz, ixy, ixz, iyz = row.get("inertia", [0.0] * 6)
        inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        body = pin.Inertia(row.get("mass", 0.0), np.array(row.get("com", [0.0] * 3)), inertia)
        model.appendBodyToJoint(parent, body, joint_from_link)
        previous = fixed(row)
    tcp = joint_from_link
    if "tool" in robot:
        tool = robot["tool"]
        tcp = joint_from_link * pin.SE3(rpy_matrix(tool.get("rpy", [0.0] * 3)), np.array(tool.get("xyz", [0.0] * 3)))
        ixx, iyy, izz, ixy, ixz, iyz = tool.get("inertia", [0.0] * 6)
        inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        model.appendBodyToJoint(parent, pin.Inertia(tool.get("mass", 0.0), np.array(tool.get("com", [0.0] * 3)), inertia), tcp)
    tip_frame = model.addFrame(pin.Frame("tcp", parent, tcp, pin.FrameType.OP_FRAME))
    return model, tip_frame


def largest_difference(a, b):
    worst = 0.0
    for sa, sb in zip(a["samples"], b["samples"]):
        for key in ("pose", "jacobian", "gravity", "mass_matrix", "tau"):
            worst = max(worst, float(np.max(np.abs(np.array(sa[key]) - np.array(sb[key])))))
    return worst


def dh_reference(name):
    robot = tomllib.loads((DATA / f"{name}.toml").read_text())
    committed = json.loads((DATA / f"{name}.ref.json").read_text())
    model, tip_frame = dh_model(robot)
    samples = [
        evaluate(model, tip_frame, *(np.array(s[k], dtype=float) for k in ("q", "qd", "qdd", "wrench")))
        for s in committed["samples"]
    ]
    result = {
        "robot": committed["robot"],
        "robot_file": f"crates/scriber/tests/data/{name}.toml",
        "generator": "scripts/reference/generate.py",
        "seed": None,
        "states": "the joint states and wrenches of the first version of this file, whose seed was not recorded",
        "versions": versions(),
        "samples": samples,
    }
    print(f"{name}: largest difference from the committed values {largest_difference(result, committed):.3e}")
    return result


def write(path, value):
    path.parent.mkdir(parents=True, exist_ok=True)
    # repr-exact floats: json writes the shortest string that reads back to the same double.
    path.write_text(json.dumps(value) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed files, write nothing")
    args = parser.parse_args()
    for name in DH_ROBOTS:
        value = dh_reference(name)
        if not args.check:
            write(DATA / f"{name}.ref.json", value)
    for name, file, tip in URDF_ROBOTS:
        value = urdf_reference(name, file, tip)
        path = DATA / "urdf" / f"{name}.ref.json"
        if args.check:
            if path.exists():
                committed = json.loads(path.read_text())
                print(f"  largest difference from {path.relative_to(ROOT)}: {largest_difference(value, committed):.3e}")
        else:
            write(path, value)


if __name__ == "__main__":
    main()
