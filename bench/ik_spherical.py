#!/usr/bin/env python3
"""Closed-form IK of a 6R arm with a spherical wrist at odd angles: cgakin.ik.SphericalWristArm
against EAIK (HPRobot from the same axes), same poses, same run.

    PYTHONPATH=build/<dir>/python .venv/bin/python bench/ik_spherical.py [--n 20000]

The arm: axes 1 and 2 meet, the wrist's three axes meet, every direction drawn at random
(seed 3), so no right angle helps either solver.  Prints microseconds per pose (every branch)
and the ratios.  EAIK is a test requirement (requirements-dev.txt).
"""
from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from eaik.IK_HP import HPRobot  # noqa: E402

from _ik_table import print_table, timed  # noqa: E402
from cgakin.ik import SphericalWristArm  # noqa: E402
from cgakin.kinematics import Chain  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20000, help="poses (default 20000)")
    n = ap.parse_args().n
    rng = np.random.default_rng(3)

    def unit():
        v = rng.normal(size=3)
        return v / np.linalg.norm(v)

    O, W = np.zeros(3), np.array([0.2, 0.1, 0.6])
    pts = [O, O, np.array([0.3, -0.1, 0.2]), W, W, W]
    dirs = [unit() for _ in range(6)]
    chain = Chain.from_lines([np.r_[p, d] for p, d in zip(pts, dirs)], tip=np.eye(4))
    arm = SphericalWristArm(chain)
    P = np.array([pts[0]] + [pts[i] - pts[i - 1] for i in range(1, 6)] + [-pts[5]])
    eaik = HPRobot(np.array(dirs), P)
    T = np.ascontiguousarray(chain.fk_batch(rng.uniform(-np.pi, np.pi, (n, 6))))
    rows = [
        ("cgakin SphericalWristArm.ik_batch", timed(lambda: arm.ik_batch(T), n)),
        ("cgakin SphericalWristArm.ik (loop)", timed(lambda: [arm.ik(t) for t in T], n)),
        ("EAIK IK_batched (one call)", timed(lambda: eaik.IK_batched(T), n)),
        ("EAIK IK (Python loop)", timed(lambda: [eaik.IK(t) for t in T], n)),
    ]
    print_table(f"random spherical-wrist 6R, {n} poses, every branch", rows, 0, 1)


if __name__ == "__main__":
    main()
