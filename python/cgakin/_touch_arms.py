"""Section 8.1's touch task for the closed-form 6R and 7R solvers (UrArm, OpwArm, SrsArm,
a chain fitted by for_chain): the point p_t reached by the tool with its z axis along an
approach direction, every roll about it (and, for an SRS arm, every arm angle) tried in
closed form, and the branch within the limits nearest to the current joints chosen.
Used by :func:`cgakin.manipulation.touch_point`."""
from __future__ import annotations

import numpy as np

from ._arrays import real_array

_TWO_PI = 2.0 * np.pi


def _frames(approach, rolls):
    """(rolls, 3, 3) rotations whose z column is the approach, turned about it."""
    z = approach / np.linalg.norm(approach)
    a = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(a, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    out = np.empty((rolls, 3, 3))
    for k, t in enumerate(np.arange(rolls) * _TWO_PI / rolls):
        xr = np.cos(t) * x + np.sin(t) * y
        out[k] = np.column_stack([xr, np.cross(z, xr), z])
    return out


def _srs(arm):
    return type(arm).__name__ == "SrsArm" or getattr(arm, "family", None) == "srs"


def touch(arm, p_t, q_current, steps, approach, rolls, arm_angles):
    """The TouchTask of a pose arm (see cgakin.manipulation.touch_point)."""
    from .manipulation import TouchTask

    p = real_array(p_t, "p_t")
    if p.shape != (3,):
        raise ValueError(f"p_t: expected shape (3,), got {p.shape}")
    dof = 7 if _srs(arm) else 6
    q0 = real_array(q_current, "q_current")
    if q0.shape != (dof,):
        raise ValueError(f"q_current: expected shape ({dof},), got {q0.shape}")
    d = real_array(approach, "approach")
    if d.shape != (3,) or not np.linalg.norm(d) > 0:
        raise ValueError(f"approach: expected a non-zero direction (3,), got {d}")
    if int(steps) < 1 or int(rolls) < 1 or int(arm_angles) < 1:
        raise ValueError(f"steps, rolls, arm_angles: expected >= 1, got {steps}, {rolls}, {arm_angles}")
    P = np.zeros((int(rolls), 4, 4))
    P[:, :3, :3] = _frames(d, int(rolls))
    P[:, :3, 3] = p
    P[:, 3, 3] = 1.0
    psis = np.arange(int(arm_angles)) * _TWO_PI / int(arm_angles) - np.pi if dof == 7 else [None]
    best, first = None, None
    for psi in psis:
        b = arm.ik_batch(P) if psi is None else arm.ik_batch(P, psi)
        for k in range(len(P)):
            if first is None and b.reach_code[k] != 0:
                first = (b, k, psi)
            ok = b.valid[k] & b.within_limits[k]
            if not ok.any():
                continue
            gap = np.abs(np.angle(np.exp(1j * (b.solutions[k] - q0)))).max(axis=1)
            j = int(np.argmin(np.where(ok, gap, np.inf)))
            if best is None or gap[j] < best[0]:
                best = (gap[j], b, k, psi, j)
    if best is None:
        b, k, psi = first if first is not None else (b, 0, psis[0])
        return TouchTask(str(b.reach[k]), str(b.reason[k]), np.zeros((0, dof)), [], np.zeros(0, bool), -1,
                         np.full(dof, np.nan), None, None, _path(arm, q0, None, steps, p))
    _, b, k, psi, j = best
    valid = b.valid[k]
    idx = np.flatnonzero(valid)
    sols = b.solutions[k][valid]
    q_goal = sols[list(idx).index(j)]
    # The shortest way round to each joint's goal (angles wrapped to (-pi, pi]).
    q_goal = q0 + np.angle(np.exp(1j * (q_goal - q0)))
    return TouchTask(str(b.reach[k]), str(b.reason[k]), sols, [b.labels[i] for i in idx], b.within_limits[k][valid],
                     list(idx).index(j), q_goal, None, None, _path(arm, q0, q_goal, steps, p))


def _path(arm, q0, q_goal, steps, p):
    from .manipulation import TaskPath

    n = int(steps) + 1
    if q_goal is None:
        nan = np.full((1, 3), np.nan)
        return TaskPath(p[None, :].copy(), nan, np.full((1, len(q0)), np.nan), np.zeros(1, bool), np.zeros(1),
                        ["unreachable"], [""], [(0, 0)])
    s = np.linspace(0.0, 1.0, n)[:, None]
    Q = q0 + s * (q_goal - q0)  # joint interpolation: the paper's path in joint space
    chain = arm.chain if hasattr(arm, "family") else arm.chain()
    T = np.array([arm.fk(q) for q in Q])
    wrist = np.array([chain.joint_poses(q)[-1][:3, 3] for q in Q])  # a point of the last axis
    step = np.r_[0.0, np.abs(np.diff(Q, axis=0)).max(axis=1)]
    return TaskPath(T[:, :3, 3].copy(), wrist, Q, np.ones(n, bool), step, ["joint path"] * n, [""] * n, [])
