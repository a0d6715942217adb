"""The grasp scene in MuJoCo: the paper's set-up with bright markers on the gripper (section 10).

:func:`grasp_sim` builds a :class:`MujocoSim` whose gripper carries the markers of
:data:`cgakin.sim.grasp_sim.MARKERS_IN_TOOL` and whose box is turned by ``box_yaw`` about
the vertical (both side faces seen by the head, so the base corners x1..x3 of the grasp
are on the silhouette); :func:`grasp_loop` wraps it in :class:`cgakin.sim.GraspLoop` with
the object model (the box's size and a coarse prior of its pose).  The arm's geoms do
not collide: the loop steers the gripper circle onto the grasping circle, which puts the
fingers through the box (the paper's grasp closes no fingers).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..sim.grasp_loop import GraspLoop
from ..sim.grasp_sim import MARKERS_IN_TOOL, yaw_pose
from .backend import MujocoSim
from .scene import SceneConfig

__all__ = ["grasp_sim", "grasp_loop"]


def grasp_sim(head=None, *, box_yaw=0.6, config=None, **kw) -> MujocoSim:
    """A MujocoSim of the grasp scene (keywords as MujocoSim)."""
    cfg = dataclasses.replace(config or SceneConfig(), gripper_markers=MARKERS_IN_TOOL)
    sim = MujocoSim(head, config=cfg, **kw)
    m = sim.model
    arm_bodies = {m.body(sim.info.arm.tool_body).id}
    for j in sim.info.arm.joints:
        arm_bodies.add(int(m.jnt_bodyid[m.joint(j).id]))
    for g in range(m.ngeom):
        if int(m.geom_bodyid[g]) in arm_bodies:
            m.geom_contype[g] = 0
            m.geom_conaffinity[g] = 0
    adr = m.joint("box_free").qposadr[0]
    m.qpos0[adr + 3:adr + 7] = [math.cos(box_yaw / 2), 0.0, math.sin(box_yaw / 2), 0.0]  # about +y
    sim.reset()
    return sim


def grasp_loop(sim: MujocoSim, prior_error=(0.003, -0.002, 0.03), **kw) -> GraspLoop:
    """The grasp loop on `sim` with the box prior = the box's start pose moved by
    prior_error (dx, dz m, dyaw rad): a coarse object model, not the truth."""
    dx, dz, dyaw = prior_error
    prior = sim.truth()["box"] @ yaw_pose((dx, 0.0, dz), dyaw)
    head_from_arm = sim._T_head_world @ np.asarray(sim.config.world_from_arm, float)
    return GraspLoop(sim, sim.config.arm, head_from_arm, float(sim.config.box_half),
                     prior, **kw)
