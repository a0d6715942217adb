#!/usr/bin/env python3
"""Closed-form IK of a UR5: cgakin.ik.UrArm against EAIK and ik-geo, same poses, same run.

    PYTHONPATH=build/<dir>/python .venv/bin/python bench/ik_ur.py [--n 20000]

Prints microseconds per pose (every branch of each pose) and the ratio of each peer to
cgakin: UrArm.ik in a Python loop, UrArm.ik_batch (one call, GIL released; one thread and
one per core), EAIK's
DhRobot.IK in a loop and its IK_batched, ik-geo's get_ik in a loop (the rotation
converted beforehand, as ik-geo 1.0.3 reads it transposed).  The peers are test
requirements (requirements-dev.txt).
"""
from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ik_geo  # noqa: E402
import numpy as np  # noqa: E402
from eaik.IK_DH import DhRobot  # noqa: E402

from _ik_table import print_table, timed  # noqa: E402
from cgakin.ik import UrArm  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20000, help="poses (default 20000)")
    n = ap.parse_args().n
    arm = UrArm.preset("ur5")
    p = arm.parameters
    alpha = np.array([np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0])
    a = np.array([0, p["a2"], p["a3"], 0, 0, 0])
    d = np.array([p["d1"], 0, 0, p["d4"], p["d5"], p["d6"]])
    eaik = DhRobot(alpha, a, d)
    T0 = [np.eye(4)]
    for i in range(6):
        ca, sa = np.cos(alpha[i]), np.sin(alpha[i])
        T0.append(T0[-1] @ np.array([[1, 0, 0, a[i]], [0, ca, -sa, 0], [0, sa, ca, d[i]], [0, 0, 0, 1.0]]))
    H = np.array([T0[i][:3, 2] for i in range(6)])
    P = np.array([T0[0][:3, 3]] + [T0[i][:3, 3] - T0[i - 1][:3, 3] for i in range(1, 7)])
    RM = T0[6][:3, :3]
    geo = ik_geo.Robot.three_parallel_two_intersecting(H, P)
    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (n, 6))
    T = np.ascontiguousarray(arm.fk(Q))
    Rg = [np.ascontiguousarray((t[:3, :3] @ RM.T).T) for t in T]
    pg = [np.ascontiguousarray(t[:3, 3]) for t in T]
    rows = [
        ("cgakin UrArm.ik_batch (one call)", timed(lambda: arm.ik_batch(T), n)),
        ("cgakin UrArm.ik_batch threads=0", timed(lambda: arm.ik_batch(T, threads=0), n)),
        ("cgakin UrArm.ik (Python loop)", timed(lambda: [arm.ik(t) for t in T], n)),
        ("EAIK IK_batched (one call)", timed(lambda: eaik.IK_batched(T), n)),
        ("EAIK IK (Python loop)", timed(lambda: [eaik.IK(t) for t in T], n)),
        ("ik-geo get_ik (Python loop)", timed(lambda: [geo.get_ik(r, q) for r, q in zip(Rg, pg)], n)),
    ]
    print_table(f"UR5, {n} poses of random joint vectors, every branch", rows, 0, 2, threads_row=1)


if __name__ == "__main__":
    main()
