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

import dataclasses
from typing import Optional, Sequence

import numpy as np

import mujoco

from ..control import StereoHead
from ..sim import Simulator
from ..sim.base import check_dt, check_rates
from ..sim.paths import StaticPoint, TargetPath
from ..vision import StereoRig
from .cameras import camera_from_data
from .frames import inverse
from .scene import SceneConfig, compile_scene

__all__ = ["MujocoSim"]


class MujocoSim(Simulator):
    """The paper's set-up in MuJoCo behind the :class:`cgakin.sim.Simulator` interface.

    ``head``: the :class:`cgakin.control.StereoHead` whose PanTilt, baseline and camera
    the MuJoCo model is generated from (default: made from ``config``, whose defaults
    equal ``StereoHead()``); ``target``: a :class:`cgakin.sim.TargetPath` in the head
    frame (default: still, 1 m along the optical axis at home); ``config``: a
    :class:`SceneConfig` (the scene, the servos, the physics timestep); its head,
    camera and baseline are replaced by ``head``'s when both are given;
    ``frame_rate``: the camera rate (Hz) the loop is meant to run at (``frame_dt``,
    the default dt of :meth:`step`); ``arm_q``: the arm's pose, held by its servos;
    ``rate_limit`` (2,) rad/s: the head servos' command bound (default the config's
    ``head_actuation.max_rate``); ``noise_sigma``: Gaussian sensor noise (grey levels)
    added to the rendered images, seeded by ``seed`` and the frame count (default none:
    MuJoCo's images are noise-free).

    Joint model: MuJoCo's, not :meth:`Simulator.integrate`: the rates are the
    velocity servos' commands, clamped to ``rate_limit`` (their ctrlrange); the joints
    follow with the servos' dynamics (time constant ~4 ms), torque limits and MuJoCo's
    soft joint limits (``joint_limits``).
    """

    def __init__(self, head: Optional[StereoHead] = None, target: Optional[TargetPath] = None, *,
                 config: Optional[SceneConfig] = None, frame_rate: float = 50.0,
                 arm_q: Optional[Sequence[float]] = None, rate_limit=None, noise_sigma: float = 0.0,
                 seed: int = 0):
        config = config or SceneConfig()
        if head is not None:
            config = dataclasses.replace(config, head=head.pan_tilt, baseline=float(head.baseline), camera=head.camera)
        else:
            head = StereoHead(config.head, config.baseline, config.camera)
        self.config, self.head = config, head
        if not (np.isfinite(frame_rate) and frame_rate > 0):
            raise ValueError(f"frame_rate: expected a positive rate in Hz, got {frame_rate}")
        self.frame_rate = float(frame_rate)
        self.model, self.info = compile_scene(self.config)
        self.data = mujoco.MjData(self.model)
        self.target = target if target is not None else StaticPoint(head.fixation_point(np.zeros(2), 1.0))
        self._arm_q = None if arm_q is None else self._vec(arm_q, 5, "arm_q")
        m = self.model
        self._head_qadr = np.array([m.joint(n).qposadr[0] for n in self.info.head.joints])
        self._head_dadr = np.array([m.joint(n).dofadr[0] for n in self.info.head.joints])
        self._head_act = np.array([m.actuator(n).id for n in self.info.head.actuators])
        if rate_limit is not None:
            r = np.asarray(rate_limit, dtype=float).reshape(-1)
            r = np.broadcast_to(r, (2,)) if r.size == 1 else r
            if r.shape != (2,) or not np.all(np.isfinite(r) & (r > 0)):
                raise ValueError(f"rate_limit: expected two rates > 0 (rad/s), got {rate_limit}")
            for a, v in zip(self._head_act, r):
                m.actuator_ctrlrange[a] = [-v, v]
        self.rate_limit = np.array([m.actuator_ctrlrange[a][1] for a in self._head_act])
        if not (np.isfinite(noise_sigma) and noise_sigma >= 0):
            raise ValueError(f"noise_sigma: expected grey levels >= 0, got {noise_sigma}")
        self.noise_sigma, self.seed = float(noise_sigma), int(seed)
        self._frame = 0
        self.joint_limits = (np.array([m.jnt_range[m.joint(n).id][0] for n in self.info.head.joints]),
                             np.array([m.jnt_range[m.joint(n).id][1] for n in self.info.head.joints]))
        self._cam_ids = [m.camera(n).id for n in self.info.cameras]
        if self.info.arm is not None:
            self._arm_qadr = np.array([m.joint(n).qposadr[0] for n in self.info.arm.joints])
            self._arm_act = np.array([m.actuator(n).id for n in self.info.arm.actuators])
            self._gripper_body = m.body(self.info.arm.tool_body).id
            self._box_body = m.body("box").id
        self._target_body = m.body("target").id
        self._target_mocap = m.body("target").mocapid[0]
        self._target_geom = m.geom("target").id
        self._T_world_head = np.asarray(self.config.world_from_head, dtype=float)
        self._T_head_world = inverse(self._T_world_head)
        W, H = self.config.camera.image_size
        self._renderer = mujoco.Renderer(m, int(H), int(W))
        self._luma = np.array([0.299, 0.587, 0.114], dtype=np.float32)
        self.reset()

    @property
    def target(self) -> TargetPath:
        """The target's path (head frame); settable (the scenarios set it)."""
        return self._target

    @target.setter
    def target(self, path: TargetPath) -> None:
        if not isinstance(path, TargetPath):
            raise ValueError(f"target: expected a cgakin.sim.TargetPath, got {type(path).__name__}")
        self._target = path

    # -- state ---------------------------------------------------------------
    def reset(self, q_head=None, t: float = 0.0, *, q_arm=None) -> None:
        """Joints at rest at ``q_head`` (2,) (default 0, 0), the arm at ``q_arm`` (5,) (default
        the constructor's ``arm_q``, else home), the box at its start, scene time t."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        if q_head is not None:
            d.qpos[self._head_qadr] = self._vec(q_head, 2, "q_head")
        if not np.isfinite(t):
            raise ValueError(f"t: expected a finite time, got {t}")
        q_arm = self._arm_q if q_arm is None else self._vec(q_arm, 5, "q_arm")
        if q_arm is not None:
            self._require_arm()
            d.qpos[self._arm_qadr] = q_arm
        self._t = float(t)
        d.time = self._t
        self._place_target(self._t)
        mujoco.mj_forward(m, d)

    @property
    def q_arm(self) -> Optional[np.ndarray]:
        """The arm's joint angles (5,) in rad (None without an arm in the scene)."""
        return None if self.info.arm is None else self.data.qpos[self._arm_qadr].copy()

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
    def step(self, head_rates, dt: Optional[float] = None, *, arm_rates=None) -> None:
        """Command the head's joint rates (2,) rad/s for dt seconds (default one camera frame),
        and the arm's (5,) if ``arm_rates`` is given (else the arm keeps its last command).

        MuJoCo steps at its own timestep (the last step shortened so the scene time
        advances by dt exactly); the target moves along its path at every step.
        """
        rates = check_rates(head_rates)
        dt = check_dt(self.frame_dt if dt is None else dt)
        m, d = self.model, self.data
        d.ctrl[self._head_act] = rates
        if arm_rates is not None:
            self._require_arm()
            d.ctrl[self._arm_act] = self._vec(arm_rates, 5, "arm_rates")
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
        p = np.asarray(self._target.position(t), dtype=float)
        self.data.mocap_pos[self._target_mocap] = self._T_world_head[:3, :3] @ p + self._T_world_head[:3, 3]

    # -- sensing -------------------------------------------------------------
    def render(self):
        """(left, right) grey images, uint8 (H, W), luma of MuJoCo's RGB (ITU-R BT.601),
        plus the sensor noise (``noise_sigma``)."""
        out = []
        rng = np.random.default_rng(self.seed + self._frame) if self.noise_sigma > 0 else None
        self._frame += 1
        for cid in self._cam_ids:
            self._renderer.update_scene(self.data, cid)
            grey = self._renderer.render() @ self._luma
            if rng is not None:
                grey = grey + rng.normal(0.0, self.noise_sigma, grey.shape)
            out.append(np.clip(np.rint(grey), 0, 255).astype(np.uint8))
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
        """Ground truth from MuJoCo, in the head frame: 'target' (3,), its projections
        'uv_left', 'uv_right' (2,) (NaN behind a camera), 'visible' (2,) bool (in front
        of and inside each image, and the first thing on the ray from that optical
        centre), 'q_head', 'qdot_head', 't'; with the arm also 'q_arm' (5,), 'gripper'
        (4,4) (the gripper frame of Arm5.fk), 'box' (4,4) and 'box_corners' (8,3)."""
        d = self.data
        target_w = d.xpos[self._target_body].copy()
        target = self._T_head_world[:3, :3] @ target_w + self._T_head_world[:3, 3]
        rig = self.rig()
        uv, visible = [], []
        W, H = self.config.camera.image_size
        for cam, cid in zip((rig.left, rig.right), self._cam_ids):
            if (cam.R @ target + cam.t)[2] > 0:
                p = cam.project(target[None])[0]
                inside = bool(-0.5 <= p[0] < W - 0.5 and -0.5 <= p[1] < H - 0.5)
                visible.append(inside and self._first_hit_is_target(d.cam_xpos[cid], target_w))
            else:
                p = np.full(2, np.nan)
                visible.append(False)
            uv.append(p)
        out = {"target": target, "uv_left": uv[0], "uv_right": uv[1], "visible": np.array(visible),
               "q_head": self.q_head, "qdot_head": self.qdot_head, "t": self._t}
        if self.info.arm is not None:
            out["q_arm"] = self.q_arm
            out["gripper"] = self._T_head_world @ self._body_pose(self._gripper_body)
            box = self._T_head_world @ self._body_pose(self._box_body)
            out["box"] = box
            a = self.config.box_half
            signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
            out["box_corners"] = (a * signs) @ box[:3, :3].T + box[:3, 3]
        return out

    def _body_pose(self, body):
        T = np.eye(4)
        T[:3, :3] = self.data.xmat[body].reshape(3, 3)
        T[:3, 3] = self.data.xpos[body]
        return T

    def _require_arm(self):
        if self.info.arm is None:
            raise ValueError("this scene has no arm (SceneConfig.arm is None)")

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
