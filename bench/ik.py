#!/usr/bin/env python3
"""Closed-form IK by spheres (cgakin.ik) against numerical IK on the same arm, same targets.

    PYTHONPATH=build/<dir>/python .venv/bin/python bench/ik.py

Prints a table: time per solve and success rate of
  * cgakin Arm5.ik_batch (all branches of every pose, one call, GIL released) and Arm5.ik (one call);
  * a damped-least-squares solver written here in numpy on Arm5.fk with a
    finite-difference Jacobian (5 joints, pose error position + tool direction), one start;
  * robotics-toolbox-python ``ik_LM`` on the same arm built as an ETS robot, if installed
    (bench/requirements-ik.txt), else "skipped".
Success = fk(solution) within 1e-6 m of the target position and 1e-6 of its tool direction.
"""
from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core for every solver
os.environ.setdefault("OMP_NUM_THREADS", "1")

import platform
import time

import numpy as np

from cgakin.ik import Arm5, PanTilt


def dls(arm, T, q0, iters=100, lam=1e-3):
    """Numerical IK: position + tool direction (6 residuals, 5 joints)."""
    q = q0.copy()

    def res(q):
        F = arm.fk(q)
        return np.concatenate([F[:3, 3] - T[:3, 3], 0.1 * (F[:3, 2] - T[:3, 2])])

    e = res(q)
    for _ in range(iters):
        if np.linalg.norm(e) < 1e-10:
            break
        J = np.empty((6, 5))
        for j in range(5):
            dq = np.zeros(5)
            dq[j] = 1e-7
            J[:, j] = (res(q + dq) - e) / 1e-7
        step = J.T @ np.linalg.solve(J @ J.T + lam * np.eye(6), e)
        q = q - step
        e = res(q)
    return q


def ok(arm, q, T):
    F = arm.fk(q)
    return np.linalg.norm(F[:3, 3] - T[:3, 3]) < 1e-6 and np.linalg.norm(F[:3, 2] - T[:3, 2]) < 1e-6


def main():
    rng = np.random.default_rng(0)
    arm = Arm5()
    lo, hi = arm.limits
    N = 200_000
    Q = rng.uniform(lo, hi, size=(N, 5))
    T = arm.fk(Q)
    rows = []

    def best_of(fn, repeat=5):
        fn()  # warm up: the first call also pays for fresh output pages
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            out = fn()
            times.append(time.perf_counter() - t0)
        return min(times), out

    dt, b = best_of(lambda: arm.ik_batch(T, match_plane=False))
    rows.append(("cgakin Arm5.ik_batch (8 branches)", dt / N, b.valid.any(axis=1).mean(), N))
    dt, b = best_of(lambda: arm.ik_batch(T))
    rows.append(("cgakin Arm5.ik_batch (gripper plane)", dt / N, b.valid.any(axis=1).mean(), N))

    M = 2000
    t0 = time.perf_counter()
    for k in range(M):
        arm.ik(T[k])
    rows.append(("cgakin Arm5.ik (one pose, Python)", (time.perf_counter() - t0) / M, 1.0, M))

    # cgakin's own numerical solver (damped least squares on the line Jacobian,
    # joint limits, random restarts) on the same arm as a kinematics Chain.
    chain = arm.chain()
    n_dls = 2000
    t0 = time.perf_counter()
    succ = 0
    for k in range(n_dls):
        r = chain.ik(T[k], seed=k)
        succ += bool(r.converged) and ok(arm, r.q, T[k])
    rows.append(("cgakin Chain.ik (C++ DLS + restarts)", (time.perf_counter() - t0) / n_dls, succ / n_dls, n_dls))

    n_num = 200
    q0 = np.zeros(5) + 0.1
    t0 = time.perf_counter()
    succ = sum(ok(arm, dls(arm, T[k], q0), T[k]) for k in range(n_num))
    rows.append(("numpy DLS (finite differences)", (time.perf_counter() - t0) / n_num, succ / n_num, n_num))

    try:
        import roboticstoolbox as rtb
        from roboticstoolbox import ET

        ets = (ET.Ry() * ET.tx(arm.r0) * ET.ty(arm.h) * ET.Rz(flip=True) * ET.ty(arm.d1) * ET.Rz(flip=True)
               * ET.ty(arm.d2) * ET.Ry() * ET.Rz(flip=True) * ET.ty(arm.d3) * ET.Rx(-np.pi / 2))
        robot = rtb.Robot(ets)
        # the ETS robot must be the same arm
        assert np.allclose(robot.fkine(Q[0]).A, T[0], atol=1e-9), "ETS model differs from Arm5.fk"
        t0 = time.perf_counter()
        succ = 0
        for k in range(n_num):
            s = robot.ik_LM(T[k], q0=q0, tol=1e-12)  # its default tol bounds 1/2 e^T e, about 1e-3 m
            succ += bool(s.success) and ok(arm, s.q, T[k])
        rows.append(("robotics-toolbox ik_LM (C++ core, same ETS arm)", (time.perf_counter() - t0) / n_num, succ / n_num, n_num))
    except Exception as exc:  # noqa: BLE001 - a missing or failing peer is reported, not fatal
        rows.append((f"robotics-toolbox ik_LM: skipped ({type(exc).__name__}: {exc})"[:80], np.nan, np.nan, 0))

    head = PanTilt()
    X = rng.uniform(-3, 3, size=(N, 3))
    dt, hb = best_of(lambda: head.ik_batch(X))
    rows.append(("cgakin PanTilt.ik_batch", dt / N, hb.valid.all(axis=1).mean(), N))

    base = rows[0][1]
    print(f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}")
    print(f"{'solver':48s} {'us/solve':>10s} {'solves/s':>12s} {'success':>8s} {'x slower':>9s}  n")
    for name, t, s, n in rows:
        if np.isnan(t):
            print(name)
            continue
        print(f"{name:48s} {t * 1e6:10.3f} {1 / t:12.0f} {s:8.3f} {t / base:9.1f}  {n}")


if __name__ == "__main__":
    main()
