"""RendererSim: the simulator on the project's StereoRenderer.

The scene: a bright ball (the target, on a :mod:`~cgakin.sim.paths` path)
in front of a textured wall with dark checker squares, seen by the head's two
cameras.  Rendering, blur and sensor noise are the renderer's
(cgakin/vision/renderer.hpp); the joints are integrated by
:meth:`Simulator.integrate` (rate and joint limits).
"""
from __future__ import annotations

import math

import numpy as np

from .. import vision
from .base import Simulator, check_dt
from .paths import StaticPoint, TargetPath

__all__ = ["RendererSim"]


def _default_head():
    from ..control import StereoHead  # the layer below: cgakin.control

    return StereoHead()


class RendererSim(Simulator):
    """A ball on a path in front of a wall, rendered by :class:`cgakin.vision.StereoRenderer`.

    head: a :class:`cgakin.control.StereoHead` (default ``StereoHead()``);
    target: a :class:`~cgakin.sim.paths.TargetPath` (default a static point
    1 m in front of the head at home).  ball_radius (m), ball_grey (0..255);
    wall: ``"checker"`` (textured wall plus dark squares of ``checker_size``
    m), ``"texture"`` or ``"none"`` (a flat grey), at z = wall_distance;
    blur_sigma (px) and noise_sigma (grey levels) of the renderer, the noise
    seeded by seed and the frame count; rate_limit (rad/s, (2,)) and
    joint_limits ((lower, upper), rad) of the joints.  The wall's mean grey is
    110 with an amplitude of 50 and the squares are 40: a ball of grey 235 is
    the brightest thing in the image (``cgakin.sim.loop`` segments it so).
    """

    def __init__(self, head=None, target: TargetPath | None = None, *, ball_radius=0.03, ball_grey=235.0,
                 wall="checker", wall_distance=2.5, checker_size=0.25, blur_sigma=0.5, noise_sigma=1.0, seed=0,
                 rate_limit=(3.0, 3.0), joint_limits=None):
        self.head = head if head is not None else _default_head()
        self.target = target if target is not None else StaticPoint(self._home_point(1.0))
        if not isinstance(self.target, TargetPath):
            raise ValueError(f"target: expected a cgakin.sim.TargetPath, got {type(self.target).__name__}")
        if wall not in ("checker", "texture", "none"):
            raise ValueError(f"wall: expected 'checker', 'texture' or 'none', got {wall!r}")
        if not (ball_radius > 0 and wall_distance > 0 and checker_size > 0):
            raise ValueError("ball_radius, wall_distance and checker_size must be > 0")
        if not (0 <= ball_grey <= 255):
            raise ValueError(f"ball_grey: expected a grey level 0..255, got {ball_grey}")
        self.ball_radius, self.ball_grey = float(ball_radius), float(ball_grey)
        self.wall, self.wall_distance, self.checker_size = wall, float(wall_distance), float(checker_size)
        self.blur_sigma, self.noise_sigma, self.seed = float(blur_sigma), float(noise_sigma), int(seed)
        self.rate_limit = np.asarray(rate_limit, float).reshape(2)
        if not np.all(self.rate_limit > 0):
            raise ValueError(f"rate_limit: expected two rates > 0, got {rate_limit}")
        if joint_limits is not None:
            lo, hi = (np.asarray(x, float).reshape(2) for x in joint_limits)
            if not np.all(lo <= hi):
                raise ValueError(f"joint_limits: expected lower <= upper, got {joint_limits}")
            self.joint_limits = (lo, hi)
        self._wall_scene()  # checks the wall builds
        self.reset()

    # -- the scene ----------------------------------------------------------
    def _home_point(self, depth):
        return np.asarray(self.head.fixation_point(np.zeros(2), depth), float)

    def _wall_scene(self):
        """The static part of the scene (a Scene without the ball); a Scene has no
        copy, so each frame builds its own (about 100 boxes, cheap)."""
        s = vision.Scene()
        c = self._home_point(self.wall_distance)  # the wall faces the head at home
        half_w, half_h = 3.0 * self.wall_distance, 2.4 * self.wall_distance
        if self.wall == "none":
            s.set_background(False)
        else:
            s.set_background(True, origin=(c[0] - half_w, c[1] - half_h, c[2]), axis_u=(2 * half_w, 0, 0),
                             axis_v=(0, 2 * half_h, 0), contrast=50.0, base=110.0, seed=3)
        if self.wall == "checker":
            a = self.checker_size
            n = int(math.ceil(1.2 * self.wall_distance / a))  # squares over +-1.2 wall distances
            for i in range(-n, n):
                for j in range(-n, n):
                    if (i + j) % 2 == 0:
                        s.add_box(center=(c[0] + (i + 0.5) * a, c[1] + (j + 0.5) * a, c[2] - 0.002),
                                  half_size=(a / 2, a / 2, 0.001), color=(40, 40, 40))
        return s

    # -- the Simulator interface ---------------------------------------------
    def reset(self, q_head=None, t=0.0) -> None:
        q = np.zeros(2) if q_head is None else np.asarray(q_head, float)
        if q.shape != (2,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q_head: expected a finite (2,) (pan, tilt), got {q_head!r}")
        lo, hi = self.joint_limits
        self._q = np.clip(q, lo, hi)
        self._t = float(t)
        if not math.isfinite(self._t):
            raise ValueError(f"t: expected a finite time, got {t}")
        self._frame = 0
        self._rig = None

    @property
    def q_head(self) -> np.ndarray:
        """Joint state (pan, tilt), (2,) rad (a copy)."""
        return self._q.copy()

    @property
    def t(self) -> float:
        """Scene time (s)."""
        return self._t

    def rig(self):
        if self._rig is None:
            self._rig = self.head.rig(self._q)
        return self._rig

    def render(self):
        rig = self.rig()
        s = self._ball_scene(self.target.position(self._t))
        left, right, _ = vision.StereoRenderer(rig).render(s, blur_sigma=self.blur_sigma,
                                                           noise_sigma=self.noise_sigma,
                                                           seed=self.seed + 2 * self._frame)
        self._frame += 1
        return left, right

    def _ball_scene(self, p):
        s = self._wall_scene()
        s.add_ball(center=p, radius=self.ball_radius, color=(self.ball_grey,) * 3)
        return s

    def step(self, head_rates, dt) -> None:
        dt = check_dt(dt)
        self._q = self.integrate(self._q, head_rates, dt)
        self._t += dt
        self._rig = None

    def truth(self) -> dict:
        p = self.target.position(self._t)
        rig = self.rig()
        uv, vis = [], []
        for cam in (rig.left, rig.right):
            x_cam = cam.R @ p + cam.t.ravel()
            w, h = cam.image_size
            if x_cam[2] > 0:
                u = cam.project(p[None])[0]
                vis.append(bool(-0.5 <= u[0] < w - 0.5 and -0.5 <= u[1] < h - 0.5))
            else:
                u = np.full(2, np.nan)
                vis.append(False)
            uv.append(u)
        return {"target": p, "uv_left": uv[0], "uv_right": uv[1], "visible": np.array(vis),
                "q_head": self.q_head, "t": self._t}
