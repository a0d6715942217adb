"""The visual-servoing loop on rendered images (:class:`cgakin.control.VisualServo`).

Each step sees only the image, the camera's intrinsics, the target's geometry and (for a
chain) the joint readings:

1. render the camera's image (``plant.render()``);
2. the four dots in the target's order (:class:`~.servo_features.DotTracker`), plus Gaussian
   pixel noise if asked;
3. the target's pose by PnP on the dots (:func:`~.servo_features.dot_pose`): the depths of the
   CURRENT (and MEAN) interaction are the dots' depths in that pose (a ViSP user's
   ``vpFeatureBuilder`` with ``Z`` from ``vpPose``), the desired depths those of the desired
   pose; PBVS takes the pose itself;
4. the law: ``servo.ibvs`` on the normalized dots (a dot not found is flagged not visible) or
   ``servo.pbvs`` on the poses (no pose: the loop holds, status ``lost_features``);
5. move: ``plant.step(rates, dt)`` (the joints integrated, or the free camera moved by its twist;
   the target moves on its path).

Feed-forward on a moving target (Chaumette & Hutchinson 2006, section V): the law takes
``error_rate``, the part of de/dt the camera's motion does not explain.  :class:`FeatureRate`
estimates it by finite differences, ``(e_k - e_{k-1}) / dt - J_{k-1} qdot_{k-1}`` (J the task
Jacobian of the previous step, so ``J qdot dt`` is the change the commanded motion made), smoothed
by a first-order filter of time constant ``tau``; :class:`KalmanFeatureRate` runs the
control layer's constant-velocity Kalman filter on the same differences.

:class:`FreeCameraSim` is the plant of a free-flying camera on the project's renderer
(``vpSimulatorCamera``); the UR5 in MuJoCo is :class:`cgakin.sim_mujoco.servo_ur5.ServoUr5Sim`.
The :class:`ServoHistory` records every step with the truth (the true dots' projections).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import vision
from ..control import twist_pose
from .base import check_dt
from .servo_features import DotTarget, DotTracker, dot_pose, normalized

__all__ = ["FreeCameraSim", "FeatureRate", "KalmanFeatureRate", "ServoHistory", "run_servo", "LAWS", "circle_path",
           "convergence_step", "random_camera_poses", "camera_of", "scaled_camera", "ServoCase", "free_camera_case", "dots_inside"]

#: the laws of run_servo: IBVS at the current / desired / mean interaction, PBVS
LAWS = ("current", "desired", "mean", "pbvs")


def circle_path(T0, radius, omega):
    """A target path: the target frame T0 (4x4, target -> world) moved on a circle of `radius` (m)
    in its own plate plane at `omega` (rad/s), starting at T0: speed radius * omega."""
    T0 = np.asarray(T0, float)

    def path(t):
        T = T0.copy()
        T[:3, 3] = T0[:3, 3] + T0[:3, :3] @ [radius * (math.cos(omega * t) - 1.0), radius * math.sin(omega * t), 0.0]
        return T

    return path


def camera_of(K, image_size, T_wc):
    """The :class:`cgakin.vision.Camera` with intrinsics K at pose T_wc (camera -> world)."""
    R = np.asarray(T_wc, float)[:3, :3].T
    return vision.Camera(np.asarray(K, float), R=R, t=-R @ np.asarray(T_wc, float)[:3, 3], image_size=tuple(image_size))


def scaled_camera(scale=1.0):
    """The loops' camera: `scale` x 320 x 240 pixels, f = 300 scale px, the principal point at the centre."""
    if not float(scale) > 0:
        raise ValueError(f"scale: expected an image scale > 0, got {scale}")
    W, H = int(round(320 * scale)), int(round(240 * scale))
    f = 300.0 * scale
    return vision.Camera(np.array([[f, 0, (W - 1) / 2], [0, f, (H - 1) / 2], [0, 0, 1]]), image_size=(W, H))


def dots_inside(camera, target: DotTarget, target_pose, T_wc, margin=12.0) -> bool:
    """Whether every dot of `target` (at target_pose) is in front of a camera with camera's K and
    size at T_wc (camera -> world), its rim `margin` px inside the image."""
    W, H = camera.image_size
    z = target.points_in(np.linalg.inv(T_wc) @ target_pose)[:, 2]
    if np.any(z < 0.1 * np.linalg.norm(target.centres, axis=1).max()):
        return False
    uv = camera_of(camera.K, camera.image_size, T_wc).project(target.points_in(target_pose))
    m = margin + np.asarray(camera.K)[0, 0] * target.radii / z      # the dot's rim `margin` px inside
    return bool(np.all((uv[:, 0] > m) & (uv[:, 0] < W - 1 - m) & (uv[:, 1] > m) & (uv[:, 1] < H - 1 - m)))


def random_camera_poses(T_des, camera, target: DotTarget, target_pose, n, seed=0, *, shift=0.06, along=0.08,
                        tilt=0.3, roll=0.5, margin=12.0, accept=None):
    """n camera poses (camera -> world) around the desired one T_des: displaced by up to `shift` m
    sideways and `along` m along its axis, tilted up to `tilt` rad about an axis in the image plane
    and rolled up to `roll` rad about its axis (uniform, fixed seed), every dot's rim `margin` px
    inside the image of `camera` (its K and size).  accept(T): a further test (e.g. reachability) returning
    None to reject, else a value kept in the second list.  Returns (poses, accepted values)."""
    rng = np.random.default_rng(seed)
    poses, vals = [], []
    for _ in range(200 * int(n)):
        if len(poses) == n:
            break
        a = rng.uniform(0, 2 * np.pi)
        d = np.r_[rng.uniform(-shift, shift, 2), rng.uniform(-along, along)]
        w = np.r_[tilt * rng.uniform(-1, 1) * np.array([np.cos(a), np.sin(a)]), rng.uniform(-roll, roll)]
        T = np.asarray(T_des, float) @ twist_pose(np.r_[d, np.zeros(3)]) @ twist_pose(np.r_[np.zeros(3), w])
        if not dots_inside(camera, target, target_pose, T, margin):
            continue
        v = True if accept is None else accept(T)
        if v is None:
            continue
        poses.append(T)
        vals.append(v)
    if len(poses) < n:
        raise ValueError(f"n: only {len(poses)} of {n} start poses found")
    return np.array(poses), vals


class FreeCameraSim:
    """A free-flying camera over the dot plate on :class:`cgakin.vision.StereoRenderer` (its left
    image): the plate is a uniform grey-220 plane through the target, the dots grey-20 discs; the
    renderer's blur (blur_sigma px) and sensor noise (noise_sigma grey levels, seeded).  camera: a
    :class:`cgakin.vision.Camera` (its K and image size); target_path: a 4x4 target -> world pose
    or a function of time giving one.  The rates of :meth:`step` are the camera twist (v, w) in the
    camera frame, as ViSP's ``vpSimulatorCamera`` takes it."""

    def __init__(self, camera, target: DotTarget | None = None, target_path=None, *, blur_sigma=0.5,
                 noise_sigma=1.0, seed=0):
        self.K = np.asarray(camera.K, float)
        self.image_size = tuple(camera.image_size)
        self.target = target or DotTarget()
        path = np.eye(4) if target_path is None else target_path
        self.path = path if callable(path) else (lambda t, T=np.asarray(path, float): T)
        self.blur_sigma, self.noise_sigma, self.seed = float(blur_sigma), float(noise_sigma), int(seed)
        self.q = None
        self.reset(np.eye(4))

    def reset(self, camera_pose, t=0.0):
        """Put the camera at camera_pose (4x4, camera -> world) at time t."""
        T = np.asarray(camera_pose, float)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise ValueError(f"camera_pose: expected a finite 4x4 pose, got shape {T.shape}")
        self.T_wc, self.t, self._frame = T.copy(), float(t), 0

    def target_pose(self) -> np.ndarray:
        """The target's true pose (target -> world) now."""
        return self.path(self.t)

    def camera(self):
        """The camera now: a :class:`cgakin.vision.Camera` with x_cam = R x_world + t."""
        return camera_of(self.K, self.image_size, self.T_wc)

    def render(self) -> np.ndarray:
        """The grey image (H, W) uint8."""
        T = self.target_pose()
        R, p, h = T[:3, :3], T[:3, 3], 4.0 * self.target.plate_half
        s = vision.Scene()
        s.set_background(True, origin=p - h * R[:, 0] - h * R[:, 1], axis_u=2 * h * R[:, 0], axis_v=2 * h * R[:, 1],
                         contrast=0.0, base=220.0, seed=1)
        for c, r in zip(self.target.points_in(T), self.target.radii):
            s.add_disc(center=c, normal=-R[:, 2], radius=float(r), color=(20, 20, 20))
        cam = self.camera()
        # the renderer draws a pair: the second camera is a 2 x 2 one at the same pose (not used)
        tiny = vision.Camera(np.eye(3), R=np.asarray(cam.R), t=np.asarray(cam.t).ravel(), image_size=(2, 2))
        img, _, _ = vision.StereoRenderer(vision.StereoRig(cam, tiny)).render(
            s, blur_sigma=self.blur_sigma, noise_sigma=self.noise_sigma, seed=self.seed + self._frame)
        self._frame += 1
        return img

    def step(self, rates, dt):
        """Move the camera by the twist `rates` (6,) for dt (s); the target moves on its path."""
        self.T_wc = self.T_wc @ twist_pose(np.asarray(rates, float) * check_dt(dt))
        self.t += dt


class FeatureRate:
    """The finite-difference estimate of de/dt caused by the target (see the module doc), smoothed
    by a first-order filter of time constant tau (s; 0: the raw difference)."""

    def __init__(self, tau=0.0):
        if not float(tau) >= 0:
            raise ValueError(f"tau: expected a time constant >= 0 (s), got {tau}")
        self.tau = float(tau)
        self.reset()

    def reset(self):
        """Forget the last step."""
        self._e = self._pred = self.rate = None

    def update(self, e, dt):
        """The estimate after the error e (2n,) of this step; None until two steps are known."""
        if self._e is not None and self._pred is not None and np.all(np.isfinite(e)):
            raw = (e - self._e - self._pred) / dt
            a = 1.0 if self.tau == 0 else dt / (self.tau + dt)
            self.rate = raw if self.rate is None else self.rate + a * (raw - self.rate)
        self._e = np.array(e, float) if np.all(np.isfinite(e)) else None
        return self.rate

    def moved(self, jacobian, rates, dt):
        """The commanded motion of this step: J qdot dt is the change it will make in e."""
        self._pred = None if jacobian is None else np.asarray(jacobian) @ np.asarray(rates) * dt


class KalmanFeatureRate:
    """The error rate the target causes, by :class:`cgakin.control.ConstantVelocityKalman`: the
    filter runs on m_k = e_k - sum_{j<k} J_j qdot_j dt, the error less the change the commanded
    motions made, which moves with the target only; its velocity is de/dt of the target.  q
    (1/s^3, normalized image units^2: the white-noise acceleration of the features) and r
    (normalized units: the features' noise, pixel noise / f) as the filter takes them.  A step
    without a Jacobian (features lost) restarts the filter."""

    def __init__(self, q, r):
        from ..control import ConstantVelocityKalman

        self._make = lambda n: ConstantVelocityKalman(n, q, r)
        self._make(1)   # checks q and r now
        self.q, self.r = q, r
        self.reset()

    def reset(self):
        """Forget every step."""
        self._kf = self._offset = self._pred = self.rate = None

    def update(self, e, dt):
        """The estimate after the error e (2n,) of this step (None until the velocity is known)."""
        if not np.all(np.isfinite(e)):
            self.reset()
            return None
        if self._kf is None or self._pred is None:
            self._kf, self._offset, self.rate = self._make(len(e)), np.zeros(len(e)), None
        else:
            self._offset = self._offset + self._pred
        self._kf.step(dt, np.asarray(e, float) - self._offset)
        v = np.asarray(self._kf.velocity, float)
        self.rate = v if np.all(np.isfinite(v)) else None
        return self.rate

    def moved(self, jacobian, rates, dt):
        """The commanded motion of this step: J qdot dt is the change it will make in e."""
        self._pred = None if jacobian is None else np.asarray(jacobian) @ np.asarray(rates) * dt


@dataclasses.dataclass
class ServoHistory:
    """Per-step record of :func:`run_servo` (N steps)."""

    t: np.ndarray           #: (N,) s
    uv: np.ndarray          #: (N, n, 2) the dots found (with the pixel noise), NaN where not visible
    uv_true: np.ndarray     #: (N, n, 2) the true dot centres' projections
    uv_desired: np.ndarray  #: (n, 2) the desired dots (px)
    visible: np.ndarray     #: (N, n) bool, found
    rates: np.ndarray       #: (N, dof) the commanded rates (joint rates, or the camera twist)
    status: list            #: (N,) the servo's status strings
    camera: np.ndarray      #: (N, 4, 4) the true camera pose (camera -> world)
    q: np.ndarray           #: (N, dof) the joints (NaN for a free camera)
    depth: np.ndarray       #: (N, n) the depths given to the law (m)
    error_norm: np.ndarray  #: (N,) the servo's |e| (normalized coordinates, or |xi| for PBVS)
    target: np.ndarray      #: (N, 4, 4) the true target pose (target -> world)
    law: str = ""

    @property
    def distance(self) -> np.ndarray:
        """(N,) the true distance of the camera centre from the target's origin (m)."""
        return np.linalg.norm(self.camera[:, :3, 3] - self.target[:, :3, 3], axis=1)

    @property
    def pixel_error(self) -> np.ndarray:
        """(N,) the largest distance of a found dot from its desired position (px); NaN if none found."""
        d = np.linalg.norm(self.uv - self.uv_desired[None], axis=2)
        out = np.full(len(d), np.nan)
        ok = np.isfinite(d).any(axis=1)
        out[ok] = np.nanmax(d[ok], axis=1)
        return out

    @property
    def true_pixel_error(self) -> np.ndarray:
        """(N,) the same with the true projections of the dot centres."""
        return np.linalg.norm(self.uv_true - self.uv_desired[None], axis=2).max(axis=1)


def convergence_step(h: ServoHistory, tol_px=0.5):
    """The first step from which the pixel error stays below tol_px to the end, or None."""
    e = h.pixel_error
    bad = ~(e < tol_px)
    if bad[-1]:
        return None
    idx = np.nonzero(bad)[0]
    return 0 if len(idx) == 0 else int(idx[-1]) + 1


def _law_step(servo, law, q, x, vis, depths, x_des, z_des, T, T_des, dt, e_rate):
    if law == "pbvs":
        if T is None:
            return None
        return servo.pbvs(q, T, T_des, dt=dt)
    if vis.sum() == 0:
        return None
    pts = np.where(vis[:, None], x, 0.0)
    return servo.ibvs(q, pts, depths, x_des, z_des, dt=dt, visible=vis, error_rate=e_rate)


def run_servo(plant, servo, law, desired_uv, desired_pose, steps, dt, *, target=None, pixel_noise=0.0, seed=0,
              feedforward=None, tracker=None) -> ServoHistory:
    """Run `steps` steps of `servo` (a :class:`cgakin.control.VisualServo`) on `plant` from its
    current state (see the module doc).  law: one of :data:`LAWS`; desired_uv (n, 2): the dots at
    the desired pose (px, found in the image rendered there: teaching by showing); desired_pose:
    the target in the camera there (4x4; its depths are the desired depths, and PBVS's goal); pixel_noise: Gaussian px added to the dots; feedforward:
    None, or an estimator with ``update(e, dt)`` / ``moved(J, rates, dt)`` (:class:`FeatureRate`;
    IBVS only)."""
    if law not in LAWS:
        raise ValueError(f"law: expected one of {LAWS}, got {law!r}")
    dt = check_dt(dt)
    target = target or plant.target
    tracker = tracker or DotTracker(target)
    rng = np.random.default_rng(seed)
    cam0 = plant.camera()
    n = len(target.radii)
    x_des = normalized(cam0, desired_uv)
    T_des = np.asarray(desired_pose, float)
    z_des = target.points_in(T_des)[:, 2]
    depths = z_des.copy()
    dof = 6 if plant.q is None else len(plant.q)
    N = int(steps)
    h = ServoHistory(t=np.zeros(N), uv=np.full((N, n, 2), np.nan), uv_true=np.zeros((N, n, 2)),
                     uv_desired=np.asarray(desired_uv, float), visible=np.zeros((N, n), bool),
                     rates=np.zeros((N, dof)), status=[], camera=np.zeros((N, 4, 4)), q=np.full((N, dof), np.nan),
                     depth=np.zeros((N, n)), error_norm=np.full(N, np.nan), target=np.zeros((N, 4, 4)),
                     law=law)
    for k in range(N):
        cam = plant.camera()
        uv, vis = tracker.update(plant.render())
        if pixel_noise > 0:
            uv = uv + rng.normal(0.0, pixel_noise, uv.shape)
        T = dot_pose(cam, target, uv, vis)
        if T is not None:
            depths = target.points_in(T)[:, 2]
        x = normalized(cam, uv)
        e_rate = None
        if feedforward is not None and law != "pbvs":
            e_rate = feedforward.update((x - x_des).ravel() if vis.all() else np.full(2 * n, np.nan), dt)
            if e_rate is not None and not vis.all():
                e_rate = None
        q = None if plant.q is None else np.array(plant.q, float)
        r = _law_step(servo, law, q, x, vis, depths, x_des, z_des, T, T_des, dt, e_rate)
        rates = np.zeros(dof) if r is None else np.asarray(r.rates, float)
        if feedforward is not None:
            feedforward.moved(None if (r is None or law == "pbvs" or not vis.all()) else r.jacobian, rates, dt)
        h.t[k], h.uv[k], h.visible[k], h.rates[k], h.depth[k] = plant.t, uv, vis, rates, depths
        h.status.append("lost_features" if r is None else str(r.status))
        h.error_norm[k] = math.nan if r is None else float(r.error_norm)
        h.target[k] = plant.target_pose()
        h.uv_true[k] = cam.project(target.points_in(h.target[k]))
        Rc = np.asarray(cam.R, float)
        h.camera[k] = np.eye(4)
        h.camera[k][:3, :3], h.camera[k][:3, 3] = Rc.T, -Rc.T @ np.asarray(cam.t, float).ravel()
        if q is not None:
            h.q[k] = q
        plant.step(rates, dt)
    return h


@dataclasses.dataclass
class ServoCase:
    """One plant ready to servo: the sim, the desired dots (px, found in the image rendered at the
    desired pose) and the desired target pose in the camera (PnP of those dots: teaching by showing), ``make_servo(options)`` giving its
    :class:`cgakin.control.VisualServo`, ``reset(start)`` putting the plant at a start (a camera
    pose for a free camera, joints for a chain)."""

    name: str
    sim: object
    desired_uv: np.ndarray
    desired_pose: np.ndarray
    make_servo: object
    reset: object

    def servo(self, law, gain, **options):
        """The servo of `law` (one of :data:`LAWS`) with gain and further VisualServoOptions."""
        from ..control import VisualServoOptions

        if law not in LAWS:
            raise ValueError(f"law: expected one of {LAWS}, got {law!r}")
        return self.make_servo(VisualServoOptions(gain=gain, interaction="current" if law == "pbvs" else law, **options))

    def run(self, start, law, steps, dt, gain, options=None, **kw) -> ServoHistory:
        """Reset to `start` and run :func:`run_servo` (its keywords) with the servo of `law`."""
        self.reset(start)
        return run_servo(self.sim, self.servo(law, gain, **(options or {})), law, self.desired_uv, self.desired_pose,
                         steps, dt, **kw)


def free_camera_case(scale=1.0, standoff=0.35, target_path=None, **sim_options) -> ServoCase:
    """The free camera on our renderer: the target frame is the world frame, the desired camera
    `standoff` m in front of it with the target's axes (the dots a centred square)."""
    from ..control import VisualServo

    sim = FreeCameraSim(scaled_camera(scale), target_path=target_path, **sim_options)
    T_des = np.eye(4)
    T_des[2, 3] = -standoff
    sim.reset(T_des)
    uv, vis = DotTracker(sim.target).update(sim.render())
    if not vis.all():
        raise ValueError("the dots are not all found at the desired pose")
    T_goal = dot_pose(sim.camera(), sim.target, uv, vis)   # PBVS's goal: PnP in the desired image, as the dots'
    case = ServoCase("free camera", sim, uv, T_goal, VisualServo.free_camera,
                     lambda T: sim.reset(T))
    case.desired_camera = T_des
    return case
