"""The simulator interface of the closed loop (paper section 9.5-9.6).

A :class:`Simulator` is a scene and a robot state: the stereo head's joint
state q = (pan, tilt) and the scene time t.  It renders the stereo pair from
the current state, applies joint rates for a time step (the scene's moving
targets move with it), and reports the ground truth.  The closed loop
(:mod:`cgakin.sim.loop`) sees only the images and the rig; the truth is for
scoring.  Backends: :class:`cgakin.sim.RendererSim` (the project's
``StereoRenderer``), the MuJoCo backend of ``cgakin.sim_mujoco``.

The contract every backend keeps:

* ``head`` -- the :class:`cgakin.control.StereoHead` whose cameras
  (intrinsics, baseline) the images are rendered with; ``rig()`` is
  ``head.rig(q_head)`` unless a backend knows better;
* ``reset(q_head=None, t=0.0)`` -- joint state (default (0, 0)) and time;
* ``render()`` -- ``(left, right)``, uint8 grey images (H, W) of the head's
  camera size;
* ``step(head_rates, dt)`` -- apply the joint rates (2,) for dt > 0: the
  rates are clipped to ``rate_limit`` and the joints to ``joint_limits``
  (:meth:`Simulator.integrate`), then the time advances by dt;
* ``q_head`` (2,) and ``t`` -- properties;
* ``truth()`` -- a dict with at least ``target`` (3,) world point,
  ``uv_left``, ``uv_right`` (2,) its true projections (NaN when behind a
  camera), ``visible`` (2,) bool (in front of and inside each image), plus
  ``q_head`` and ``t``.

Backends with the arm (:class:`cgakin.sim.GraspSim`, ``cgakin.sim_mujoco.MujocoSim``)
add, keeping the calls above unchanged: ``reset(q_head=None, t=0.0, *, q_arm=None)``;
``q_arm`` (5,) rad; ``step(head_rates, dt, *, arm_rates=None)`` (the arm's joint rates
(5,), rad/s, bounded by the backend's joints); and in ``truth()``: ``q_arm``, ``gripper``
(4,4) the gripper frame of ``Arm5.fk``, ``box`` (4,4) and ``box_corners`` (8,3), all in
the head frame.  :class:`cgakin.sim.GraspLoop` uses only these.
"""
from __future__ import annotations

import abc
import math

import numpy as np

__all__ = ["Simulator", "check_rates", "check_dt"]


def check_rates(rates) -> np.ndarray:
    """Joint rates as a finite (2,) float array, else ValueError."""
    r = np.asarray(rates, dtype=float)
    if r.shape != (2,):
        raise ValueError(f"head_rates: expected shape (2,) (pan, tilt rad/s), got {r.shape}")
    if not np.all(np.isfinite(r)):
        raise ValueError(f"head_rates: expected finite values, got {r}")
    return r


def check_dt(dt) -> float:
    dt = float(dt)
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt: expected a finite time step > 0 (s), got {dt}")
    return dt


class Simulator(abc.ABC):
    """A scene and the head's state (see the module docstring for the contract).

    Backends set ``head`` and may override ``rate_limit`` (rad/s, (2,)) and
    ``joint_limits`` (lower (2,), upper (2,), rad)."""

    head = None  # cgakin.control.StereoHead
    rate_limit = np.array([3.0, 3.0])
    joint_limits = (np.array([-math.pi, -math.pi / 2]), np.array([math.pi, math.pi / 2]))

    @abc.abstractmethod
    def reset(self, q_head=None, t: float = 0.0) -> None:
        """Put the head at q_head (2,) (default (0, 0)) and the scene at time t."""

    @abc.abstractmethod
    def render(self) -> tuple[np.ndarray, np.ndarray]:
        """The stereo pair at the current state: (left, right) uint8 grey (H, W)."""

    @abc.abstractmethod
    def step(self, head_rates, dt: float) -> None:
        """Apply joint rates (2,) for dt seconds (limits as :meth:`integrate`); time advances."""

    @property
    @abc.abstractmethod
    def q_head(self) -> np.ndarray:
        """Joint state (pan, tilt), (2,) rad (a copy)."""

    @property
    @abc.abstractmethod
    def t(self) -> float:
        """Scene time (s)."""

    @abc.abstractmethod
    def truth(self) -> dict:
        """Ground truth at the current state (at least target, uv_left, uv_right, visible)."""

    def rig(self):
        """The cameras at the current state (a cgakin.vision.StereoRig)."""
        return self.head.rig(self.q_head)

    def integrate(self, q, head_rates, dt) -> np.ndarray:
        """q + rates dt with |rate_i| <= rate_limit_i (each clipped) and the result
        clipped to joint_limits: the joint model every backend applies."""
        r = np.clip(check_rates(head_rates), -self.rate_limit, self.rate_limit)
        lo, hi = self.joint_limits
        return np.clip(np.asarray(q, float) + r * check_dt(dt), lo, hi)
