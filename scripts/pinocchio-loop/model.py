#!/usr/bin/env python3
"""Writes the founding report's arm (crates/scriber/robots/ur3-report.toml) as a Pinocchio
model, built joint by joint as scripts/reference/generate.py builds DH robots, in
Pinocchio's binary format for loop.cpp.

  model.py OUT.bin
"""
import pathlib
import sys
import tomllib

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "reference"))
from generate import dh_model  # noqa: E402

root = pathlib.Path(__file__).resolve().parents[2]
robot = tomllib.loads((root / "crates/scriber/robots/ur3-report.toml").read_text())
model, tip = dh_model(robot)
model.saveToBinary(sys.argv[1])
print(f"{model.nq} joints, tip frame {tip}")
