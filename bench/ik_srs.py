#!/usr/bin/env python3
"""Closed-form IK of a KUKA iiwa 14: cgakin.ik.SrsArm at an arm angle against its peers, same
poses, same run.

    PYTHONPATH=build/<dir>/python .venv/bin/python bench/ik_srs.py [--n 20000]

Prints microseconds per pose and the ratio of each peer to cgakin: SrsArm.ik_batch (one call,
GIL released, every branch at one arm angle per pose), SrsArm.ik in a Python loop, EAIK's
HPRobot.IK with joint 3 locked (the usual way to hand a 7R arm to a 6R solver: a different
redundancy parameter, every branch of that 6R problem) in a loop and IK_batched.  The peer
is a test requirement (requirements-dev.txt).
"""
from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from eaik.IK_HP import HPRobot  # noqa: E402

from _ik_table import print_table, timed  # noqa: E402
from cgakin.ik import SrsArm  # noqa: E402


def _hp(arm):
    p = arm.parameters
    ey, ez = np.eye(3)[1], np.eye(3)[2]
    S, E = np.array([0, 0, p["d_bs"]]), np.array([0, 0, p["d_bs"] + p["d_se"]])
    W = E + p["d_ew"] * ez
    pts = [np.zeros(3), S, S, E, E, W, W, W + p["d_wf"] * ez]
    return np.array([ez, ey, ez, -ey, ez, ey, ez]), np.array([pts[0]] + [pts[i] - pts[i - 1] for i in range(1, 8)])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20000, help="poses (default 20000)")
    n = ap.parse_args().n
    arm = SrsArm.preset("iiwa14")
    H, P = _hp(arm)
    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, (n, 7))
    T = np.ascontiguousarray(arm.fk(Q))
    psi = arm.arm_angle(Q)
    eaik = HPRobot(H, P, fixed_axes=[(2, 0.3)])
    rows = [
        ("cgakin SrsArm.ik_batch (one call)", timed(lambda: arm.ik_batch(T, psi), n)),
        ("cgakin SrsArm.ik_batch threads=0", timed(lambda: arm.ik_batch(T, psi, threads=0), n)),
        ("cgakin SrsArm.ik (Python loop)", timed(lambda: [arm.ik(t, s) for t, s in zip(T, psi)], n)),
        ("EAIK IK_batched, q3 locked", timed(lambda: eaik.IK_batched(T), n)),
        ("EAIK IK (loop), q3 locked", timed(lambda: [eaik.IK(t) for t in T], n)),
    ]
    print_table(f"KUKA iiwa 14, {n} poses of random joint vectors, every branch at the arm angle of the pose", rows, 0, 2, threads_row=1)


if __name__ == "__main__":
    main()
