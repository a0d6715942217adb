"""GraspSim: the head watching the arm and a box, on the project's StereoRenderer (section 10).

The scene is the MuJoCo backend's set-up (``cgakin.sim_mujoco.scene``) drawn by
our renderer: the head at the origin of the head frame (y up), the arm's base
placed by ``world_from_arm`` (default 0.9 m in front of the head, 0.4 m to the
side), a dark box of half size ``box_half`` resting on a light floor (y = 0),
and three bright marker balls on the gripper, carried by ``Arm5.fk``
(:data:`MARKERS_IN_TOOL`).  The arm's joints follow commanded rates
(``step(head_rates, dt, arm_rates=...)``, as :class:`cgakin.sim_mujoco.MujocoSim`),
clipped to ``arm_rate_limit`` and the arm's limits.
"""
from __future__ import annotations

import math

import numpy as np

from .. import vision
from .base import check_dt
from .renderer_sim import RendererSim

__all__ = ["GraspSim", "MARKERS_IN_TOOL", "box_corners", "yaw_pose"]

#: the gripper's markers in the tool frame of Arm5.fk (rows, m): 5 cm behind the tool point (so
#: they stay above the object when the tool point is at its centre), 3.5-4 cm off the tool axis
#: (clear of the last link and the fingers of the MuJoCo model); three non-collinear points fix
#: the gripper's pose
MARKERS_IN_TOOL = np.array([[0.035, 0.0, -0.05], [-0.035, 0.0, -0.05], [0.0, 0.04, -0.05]])

_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)


def yaw_pose(p, yaw=0.0) -> np.ndarray:
    """(4,4) pose: rotation by yaw (rad) about the vertical y, translation p."""
    c, s = math.cos(yaw), math.sin(yaw)
    T = np.eye(4)
    T[:3, :3] = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    T[:3, 3] = np.asarray(p, float)
    return T


def box_corners(T_box, half) -> np.ndarray:
    """The 8 corners (8,3) of a cube of half size `half` at pose T_box, in the order of
    ``MujocoSim.truth()['box_corners']`` (signs x, y, z over (-1, 1), z fastest)."""
    T = np.asarray(T_box, float)
    return (half * _SIGNS) @ T[:3, :3].T + T[:3, 3]


class GraspSim(RendererSim):
    """The arm, its gripper markers and a box seen by the head, rendered by StereoRenderer.

    head: a :class:`cgakin.control.StereoHead`; arm: a :class:`cgakin.ik.Arm5` (default
    ``Arm5()``); world_from_arm (4,4): the arm's base in the head frame; box_half (m) and
    box_in_arm (x, z) the box's centre on the floor in the arm's frame, box_yaw (rad) its
    turn about the vertical; marker_radius (m), marker_grey; arm_rate_limit (rad/s, scalar
    or (5,)); q_arm (5,) the arm's start (default home); units: model units per metre (1000
    for a scene in millimetres): scales the marker layout ``markers_in_tool`` and the floor
    (the other lengths are given in the model's units).  The rest as :class:`RendererSim`
    (blur_sigma, noise_sigma, seed, rate_limit, joint_limits of the head).
    """

    def __init__(self, head=None, *, arm=None, world_from_arm=None, box_half=0.025, box_in_arm=(0.24, -0.08),
                 box_yaw=0.6, marker_radius=0.006, marker_grey=250.0, arm_rate_limit=2.0, q_arm=None, units=1.0,
                 **kw):
        from ..ik import Arm5

        self.arm = arm if arm is not None else Arm5()
        if not (units > 0 and math.isfinite(units)):
            raise ValueError(f"units: expected model units per metre > 0, got {units}")
        self.units = float(units)
        self.markers_in_tool = MARKERS_IN_TOOL * self.units
        T = yaw_pose((-0.40, 0.0, 0.90)) if world_from_arm is None else np.asarray(world_from_arm, float)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)) or not np.allclose(T[3], [0, 0, 0, 1]):
            raise ValueError(f"world_from_arm: expected a finite (4,4) pose, got {world_from_arm!r}")
        self.world_from_arm = T
        if not (box_half > 0 and marker_radius > 0):
            raise ValueError("box_half and marker_radius must be > 0")
        self.box_half, self.marker_radius, self.marker_grey = float(box_half), float(marker_radius), float(marker_grey)
        bx, bz = box_in_arm
        c = T[:3, :3] @ np.array([bx, self.box_half, bz]) + T[:3, 3]
        self.box_pose = yaw_pose((c[0], self.box_half, c[2]), box_yaw)  # resting on the floor y = 0
        r = np.broadcast_to(np.asarray(arm_rate_limit, float).reshape(-1), (5,))
        if not np.all(r > 0):
            raise ValueError(f"arm_rate_limit: expected rates > 0, got {arm_rate_limit}")
        self.arm_rate_limit = r.copy()
        self._q_arm0 = np.zeros(5) if q_arm is None else self._arm_vec(q_arm, "q_arm")
        kw.setdefault("wall", "none")
        self._q_arm = self._q_arm0.copy()
        super().__init__(head, **kw)

    @staticmethod
    def _arm_vec(x, what):
        a = np.asarray(x, float)
        if a.shape != (5,) or not np.all(np.isfinite(a)):
            raise ValueError(f"{what}: expected a finite (5,) joint vector, got {x!r}")
        return a

    # -- state ----------------------------------------------------------------
    def reset(self, q_head=None, t=0.0, *, q_arm=None) -> None:
        """Head at q_head (2,), the arm at q_arm (5,) (default the constructor's), time t."""
        super().reset(q_head, t)
        q = self._q_arm0 if q_arm is None else self._arm_vec(q_arm, "q_arm")
        lo, hi = self.arm.limits
        self._q_arm = np.clip(q, lo, hi)

    @property
    def q_arm(self) -> np.ndarray:
        """The arm's joint angles (5,), rad (a copy)."""
        return self._q_arm.copy()

    def step(self, head_rates, dt, *, arm_rates=None) -> None:
        """Head rates (2,) for dt s; the arm's (5,) if given, clipped to arm_rate_limit and
        the arm's joint limits (the arm keeps still otherwise)."""
        dt = check_dt(dt)
        if arm_rates is not None:
            r = np.clip(self._arm_vec(arm_rates, "arm_rates"), -self.arm_rate_limit, self.arm_rate_limit)
            lo, hi = self.arm.limits
            self._q_arm = np.clip(self._q_arm + r * dt, lo, hi)
        super().step(head_rates, dt)

    # -- the scene --------------------------------------------------------------
    def gripper_pose(self) -> np.ndarray:
        """The gripper frame (Arm5.fk) in the head frame, (4,4)."""
        return self.world_from_arm @ self.arm.fk(self._q_arm)

    def markers(self) -> np.ndarray:
        """The gripper markers (3,3) in the head frame, carried by Arm5.fk."""
        G = self.gripper_pose()
        return self.markers_in_tool @ G[:3, :3].T + G[:3, 3]

    def _wall_scene(self):
        s = vision.Scene()
        # the floor: a light, faintly textured plane y = 0 in front of the head
        u = self.units
        s.set_background(True, origin=(-2.0 * u, 0.0, 0.2 * u), axis_u=(4.0 * u, 0.0, 0.0), axis_v=(0.0, 0.0, 3.0 * u),
                         contrast=12.0, base=150.0, seed=3)
        return s

    def _ball_scene(self, p):
        s = self._wall_scene()
        R = self.box_pose[:3, :3]
        s.add_box(center=self.box_pose[:3, 3], half_size=(self.box_half,) * 3, rotation=R, color=(30, 30, 30))
        for m in self.markers():
            s.add_ball(center=m, radius=self.marker_radius, color=(self.marker_grey,) * 3)
        return s

    def truth(self) -> dict:
        """RendererSim's truth plus 'q_arm' (5,), 'gripper' (4,4), 'markers' (3,3), 'box' (4,4)
        and 'box_corners' (8,3), as ``MujocoSim.truth()``."""
        out = super().truth()
        out.update(q_arm=self.q_arm, gripper=self.gripper_pose(), markers=self.markers(), box=self.box_pose.copy(),
                   box_corners=box_corners(self.box_pose, self.box_half))
        return out
