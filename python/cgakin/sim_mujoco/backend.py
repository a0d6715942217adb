"""MujocoSim: the pan-tilt scene simulated and rendered by MuJoCo, behind cgakin.sim's interface.

The loop this serves: render both cameras -> track -> triangulate -> control ->
``step(head_rates, dt)``.  MuJoCo integrates the physics at its own timestep
(``SceneConfig.timestep``, 2 ms); the vision/control loop calls ``step`` once per
camera frame (``frame_rate``, 50 Hz by default: ten physics steps).  The rates are
the velocity servos' commands (clamped to their ctrlrange by MuJoCo); the joints
follow them with the servo dynamics and within their limits.

Frames: everything this class returns (``rig``, ``truth``) is in the HEAD's base
frame, the frame of ``PanTilt.fk`` and of ``StereoHead.rig`` (y up).  The scene's
world frame places the head by ``world_from_head`` (identity by default).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import numpy as np

import mujoco

from ..vision import Camera, StereoRig
from .cameras import camera_from_data
from .frames import inverse
from .scene import SceneConfig, compile_scene

try:  # the interface of issue 10 (cgakin.sim), once it exists
    from ..sim import Simulator as _SimulatorBase  # type: ignore
except ImportError:  # pragma: no cover - until the sim branch is merged
    _SimulatorBase = object


@dataclass(frozen=True)
class HeadModel:
    """The stereo head as cgakin.control.StereoHead describes it (pan_tilt, baseline, camera).

    Stand-in until cgakin.control.StereoHead is available; ``rig(q)`` places the two
    cameras at -/+ baseline/2 along the x axis of ``pan_tilt.fk(q)``.
    """

    pan_tilt: object
    baseline: float
    camera: Camera

    def rig(self, q) -> StereoRig:
        T = self.pan_tilt.fk(np.asarray(q, dtype=float))
        cams = []
        for s in (-1.0, 1.0):
            R = T[:3, :3].T
            c = T[:3, 3] + s * self.baseline / 2 * T[:3, 0]
            cams.append(Camera(self.camera.K, dist=self.camera.dist, R=R, t=-R @ c,
                               image_size=self.camera.image_size))
        return StereoRig(*cams)


def _make_head(pan_tilt, baseline, camera):
    try:
        from ..control import StereoHead  # type: ignore
    except ImportError:
        return HeadModel(pan_tilt, baseline, camera)
    return StereoHead(pan_tilt, baseline, camera)


# ---------------------------------------------------------------- target paths (head frame)

def static_path(point) -> Callable[[float], np.ndarray]:
    """A target at rest at ``point`` (3,)."""
    p = np.asarray(point, dtype=float).copy()
    return lambda t: p


def circle_path(center, radius, period, normal=(0.0, 0.0, 1.0)) -> Callable[[float], np.ndarray]:
    """A circle of ``radius`` about ``center`` in the plane normal to ``normal``, one turn per ``period`` s."""
    c = np.asarray(center, dtype=float)
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    a = np.cross(n, [0.0, 1.0, 0.0] if abs(n[1]) < 0.9 else [1.0, 0.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    w = 2 * np.pi / period
    return lambda t: c + radius * (np.cos(w * t) * a + np.sin(w * t) * b)


def figure_eight_path(center, width, height, period) -> Callable[[float], np.ndarray]:
    """A figure eight (a Lissajous 1:2 curve) in the plane z = center[2], one loop per ``period`` s."""
    c = np.asarray(center, dtype=float)
    w = 2 * np.pi / period
    return lambda t: c + np.array([0.5 * width * np.sin(w * t), 0.5 * height * np.sin(2 * w * t), 0.0])


# ---------------------------------------------------------------- the simulator

class MujocoSim(_SimulatorBase):
    """The pan-tilt scene in MuJoCo: ``reset``, ``render``, ``step``, ``rig``, ``truth``.

    ``config``: a :class:`SceneConfig` (default: the paper's set-up, head at the
    world origin, the arm beside the target's region); ``target_path``: t -> (3,)
    in the head frame (default: at rest at ``config.ball_start``); ``frame_rate``:
    the camera rate in Hz; ``arm_q``: the arm's pose (held by its servos).
    """

    def __init__(self, config: Optional[SceneConfig] = None, target_path: Optional[Callable] = None,
                 frame_rate: float = 50.0, arm_q: Optional[Sequence[float]] = None):
        self.config = config or SceneConfig()
        if not np.isfinite(frame_rate) or frame_rate <= 0:
            raise ValueError(f"frame_rate: expected a positive rate in Hz, got {frame_rate}")
        self.frame_rate = float(frame_rate)
        self.model, self.info = compile_scene(self.config)
        self.data = mujoco.MjData(self.model)
        self.head = _make_head(self.config.head, self.config.baseline, self.config.camera)
        self.target_path = target_path or static_path(self.config.ball_start)
        self._arm_q = None if arm_q is None else np.asarray(arm_q, dtype=float)
        m = self.model
        self._head_qadr = np.array([m.joint(n).qposadr[0] for n in self.info.head.joints])
        self._head_dadr = np.array([m.joint(n).dofadr[0] for n in self.info.head.joints])
        self._head_act = np.array([m.actuator(n).id for n in self.info.head.actuators])
        self._cam_ids = [m.camera(n).id for n in self.info.cameras]
        self._target_mocap = m.body("target").mocapid[0]
        self._target_geom = m.geom("target").id
        self._T_world_head = np.asarray(self.config.world_from_head, dtype=float)
        self._T_head_world = inverse(self._T_world_head)
        W, H = self.config.camera.image_size
        self._renderer = mujoco.Renderer(m, int(H), int(W))
        self._luma = np.array([0.299, 0.587, 0.114], dtype=np.float32)
        self.reset()

    # -- state ---------------------------------------------------------------
    def reset(self, q_head=None, t: float = 0.0) -> None:
        """Joints at rest at ``q_head`` (2,) (default 0, 0), the arm at ``arm_q``, scene time t."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        if q_head is not None:
            d.qpos[self._head_qadr] = self._vec(q_head, 2, "q_head")
        if self._arm_q is not None and self.info.arm is not None:
            for name, v in zip(self.info.arm.joints, self._vec(self._arm_q, 5, "arm_q")):
                d.qpos[m.joint(name).qposadr[0]] = v
        self._t = float(t)
        d.time = self._t
        self._place_target(self._t)
        mujoco.mj_forward(m, d)

    @property
    def q_head(self) -> np.ndarray:
        """(pan, tilt) in rad."""
        return self.data.qpos[self._head_qadr].copy()

    @property
    def qdot_head(self) -> np.ndarray:
        """(pan, tilt) rates in rad/s."""
        return self.data.qvel[self._head_dadr].copy()

    @property
    def t(self) -> float:
        return self._t

    @property
    def timestep(self) -> float:
        """MuJoCo's physics timestep (s)."""
        return float(self.model.opt.timestep)

    @property
    def frame_dt(self) -> float:
        """One camera frame, 1 / frame_rate (s)."""
        return 1.0 / self.frame_rate

    # -- dynamics ------------------------------------------------------------
    def step(self, head_rates, dt: Optional[float] = None) -> None:
        """Command the head's joint rates (2,) rad/s for dt seconds (default one camera frame).

        MuJoCo steps at its own timestep (the last step shortened so the scene time
        advances by dt exactly); the target moves along its path at every step.
        """
        rates = self._vec(head_rates, 2, "head_rates")
        dt = self.frame_dt if dt is None else float(dt)
        if not np.isfinite(dt) or dt < 0:
            raise ValueError(f"dt: expected a finite duration >= 0 s, got {dt}")
        m, d = self.model, self.data
        d.ctrl[self._head_act] = rates
        h = m.opt.timestep
        t_end = self._t + dt
        try:
            while self._t < t_end - 1e-12 * max(1.0, abs(t_end)):
                m.opt.timestep = min(h, t_end - self._t)
                self._place_target(self._t)
                mujoco.mj_step(m, d)
                self._t = min(self._t + m.opt.timestep, t_end)
        finally:
            m.opt.timestep = h
        self._t = t_end
        d.time = t_end
        self._place_target(t_end)
        mujoco.mj_forward(m, d)  # kinematics, cameras at the new state (mj_step leaves them one step old)

    def _place_target(self, t):
        p = np.asarray(self.target_path(t), dtype=float)
        self.data.mocap_pos[self._target_mocap] = self._T_world_head[:3, :3] @ p + self._T_world_head[:3, 3]

    # -- sensing -------------------------------------------------------------
    def render(self):
        """(left, right) grey images, uint8 (H, W), luma of MuJoCo's RGB (ITU-R BT.601)."""
        out = []
        for cid in self._cam_ids:
            self._renderer.update_scene(self.data, cid)
            rgb = self._renderer.render()
            out.append(np.rint(rgb @ self._luma).astype(np.uint8))
        return out[0], out[1]

    def render_rgb(self):
        """(left, right) colour images, uint8 (H, W, 3)."""
        out = []
        for cid in self._cam_ids:
            self._renderer.update_scene(self.data, cid)
            out.append(self._renderer.render().copy())
        return out[0], out[1]

    def rig(self) -> StereoRig:
        """The two cameras at the current state, from MuJoCo's camera poses, in the head frame."""
        K = self.config.camera.K
        cams = [camera_from_data(self.model, self.data, c, K=K, T_frame_world=self._T_head_world)
                for c in self._cam_ids]
        return StereoRig(*cams)

    def truth(self) -> dict:
        """Ground truth from MuJoCo: 'target' (3,) head frame, 'uv_left', 'uv_right' (2,),
        'visible' (in front of both cameras, inside both images, first hit of the ray from
        each optical centre), 'q_head', 'qdot_head', 't'."""
        d = self.data
        target_w = d.xpos[self.model.body("target").id].copy()
        target = self._T_head_world[:3, :3] @ target_w + self._T_head_world[:3, 3]
        rig = self.rig()
        uv = []
        visible = True
        W, H = self.config.camera.image_size
        for cam, cid in zip((rig.left, rig.right), self._cam_ids):
            z = (cam.R @ target + cam.t)[2]
            p = cam.project(target[None])[0]
            uv.append(p)
            inside = z > 0 and np.all(np.isfinite(p)) and -0.5 <= p[0] <= W - 0.5 and -0.5 <= p[1] <= H - 0.5
            visible = visible and bool(inside) and self._first_hit_is_target(d.cam_xpos[cid], target_w)
        return {"target": target, "uv_left": uv[0], "uv_right": uv[1], "visible": visible,
                "q_head": self.q_head, "qdot_head": self.qdot_head, "t": self._t}

    def _first_hit_is_target(self, origin, target_w):
        v = target_w - origin
        geomid = np.array([-1], dtype=np.int32)
        mujoco.mj_ray(self.model, self.data, origin, v / np.linalg.norm(v), None, 1, -1, geomid)
        return int(geomid[0]) == self._target_geom

    # -- helpers -------------------------------------------------------------
    @staticmethod
    def _vec(x, n, what):
        a = np.asarray(x, dtype=float)
        if a.shape != (n,):
            raise ValueError(f"{what}: expected shape ({n},), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{what} contains NaN or infinity")
        return a

    def close(self) -> None:
        """Free the renderer's OpenGL context."""
        if getattr(self, "_renderer", None) is not None:
            self._renderer.close()
            self._renderer = None

    def __del__(self):  # pragma: no cover
        try:
            self.close()
        except Exception:
            pass
