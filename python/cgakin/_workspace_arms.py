"""The capability-map kernel of the closed-form 6R and 7R solvers (UrArm, OpwArm, SrsArm,
and a chain fitted by for_chain): every voxel's tool frames as poses through ``ik_batch``.
Used by :func:`cgakin.workspace.capability_map`."""
from __future__ import annotations

import numpy as np

from ._ik_results import REACH_VERDICTS


def is_pose_arm(robot) -> bool:
    from .ik import ChainIk, OpwArm, SrsArm, UrArm

    return isinstance(robot, (UrArm, OpwArm, SrsArm, ChainIk))


def _srs(robot):
    from .ik import ChainIk, SrsArm

    return isinstance(robot, SrsArm) or (isinstance(robot, ChainIk) and robot.family == "srs")


def _any_arm_angle(robot, poses, answered):
    """For an SRS arm: is some arm angle within the limits for each pose (the exact intervals
    of SrsArm.arm_angle_intervals), where the pose is reachable at all."""
    solver = robot.solver if hasattr(robot, "solver") else robot
    ok = np.zeros(len(poses), bool)
    for k in np.flatnonzero(answered):
        T = poses[k] if solver is robot else robot._model_pose(poses[k])
        ok[k] = any(len(v) for v in solver.arm_angle_intervals(T).values())
    return ok


def block(robot, centres, frames):
    """(reached int32 (n,), verdict int8 (n,) = -1, IK verdict counts int64 (7,), 0) of the
    voxel centres: a tool frame counts when some branch is within the limits (an SRS arm:
    at some arm angle)."""
    n, D = len(centres), len(frames)
    reached = np.zeros(n, np.int32)
    codes = np.zeros(len(REACH_VERDICTS), np.int64)
    P = np.zeros((D, 4, 4))
    P[:, :3, :3] = frames
    P[:, 3, 3] = 1.0
    for i in range(n):
        P[:, :3, 3] = centres[i]
        b = robot.ik_batch(P)
        codes += np.bincount(b.reach_code, minlength=len(REACH_VERDICTS))[:len(REACH_VERDICTS)]
        if _srs(robot):
            ok = _any_arm_angle(robot, P, b.reach_code != 0)
        else:
            ok = (b.valid & b.within_limits).any(axis=1)
        reached[i] = np.count_nonzero(ok)
    return reached, np.full(n, -1, np.int8), codes, 0


def params(robot) -> dict:
    """The solver's description for CapabilityMap.robot."""
    solver = getattr(robot, "solver", robot)
    lo, hi = solver.limits
    d = dict(type=type(robot).__name__, solver=type(solver).__name__, parameters=solver.parameters,
             lower=lo.tolist(), upper=hi.tolist())
    if hasattr(robot, "family"):
        d.update(family=robot.family, base=robot.base.tolist(), tool=robot.tool.tolist(),
                 signs=robot.signs.tolist(), offsets=robot.offsets.tolist())
    return d


def summary(codes) -> tuple:
    """(verdict_counts, ik_counts): no position verdict; the IK verdicts by name."""
    return {}, {name: int(codes[k]) for k, name in enumerate(REACH_VERDICTS)}
