"""Visual servoing of a UR5 in MuJoCo: a camera on ``tool0`` looks at a plate with four dots.

The scene (world frame = the UR5's base frame, z up):

* the UR5 of example-robot-data's URDF (``ur_description/urdf/ur5_robot.urdf``, tip ``tool0``),
  loaded by :meth:`cgakin.kinematics.Chain.from_urdf` and generated into MJCF from the chain's
  joint lines (:func:`.mjcf.add_chain`).  The URDF's visual meshes (Collada ``.dae``, which
  MuJoCo does not load) are replaced by one small transparent sphere per link on its joint line
  (the link's mass) and a grey capsule between consecutive joint anchors, drawn by the
  ``overview`` camera only: the eye camera never sees the arm, so it never hides the plate;
* a camera ``eye`` fixed on ``tool0`` at a mount tool_T_camera the servo is given (eye-in-hand);
* the target: a white plate (a thin box) with four black dots (thin cylinders, the radii of
  :class:`cgakin.sim.servo_features.DotTarget`) on a mocap body, so that it can move along a
  path; a grey wall 2 cm behind it fills the rest of the view.

The arm is driven kinematically by the servo's joint rates: q is integrated (clipped to the
URDF's joint limits), written to ``qpos`` and MuJoCo's ``mj_forward`` places the bodies and the
camera before each render.  Everything the loop sees comes from the rendered image; the
truth (the dots' centres, MuJoCo's camera pose) is for scoring (tests/python/test_mujoco_servo*.py).
"""
from __future__ import annotations

import os
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import vision
from ..sim.base import check_dt
from ..sim.servo_features import DotTarget, DotTracker, dot_pose
from ..sim.servo_loop import ServoCase, random_camera_poses, scaled_camera
from .cameras import CV_FROM_MJ, camera_from_data, mjcf_camera_attributes
from .frames import inverse, pose, quat_from_matrix
from .hand_eye import _compile, _rot, board_scene
from .mjcf import ARM_ACTUATION, add_chain, chain_anchors, element

os.environ.setdefault("MUJOCO_GL", "egl")

URDF = "ur_description/urdf/ur5_robot.urdf"
#: VisualServoOptions of the UR5's loops: its joint rates bounded by the servos' 2 rad/s
#: (mjcf.ARM_ACTUATION); singular below sigma_min / sigma_max = 1e-4, since the four dots alone
#: (an 8 cm square at 35 cm, a 56-degree lens) give the interaction matrix a condition of ~4e-3 and
#: the UR5's frame Jacobian brings the task's to ~8e-4 at the desired pose: ill-conditioned, not
#: singular (the default 1e-3 would flag every step)
UR5_OPTIONS = {"max_rate": [2.0] * 6, "singular_threshold": 1e-4}


def ur5_urdf() -> Path:
    """The path of example-robot-data's UR5 URDF (the pip package ``example-robot-data``)."""
    try:
        import example_robot_data as erd

        cand = Path(erd.getModelPath(URDF.split("/")[-1])) / URDF
        if cand.exists():
            return cand
    except Exception:  # noqa: BLE001 - the cmeel layout below is the fallback
        pass
    for p in sys.path:
        cand = Path(p) / "cmeel.prefix/share/example-robot-data/robots" / URDF
        if cand.exists():
            return cand
    raise ValueError("example-robot-data's UR5 URDF not found (pip install example-robot-data)")


def ur5_chain():
    """The UR5's :class:`cgakin.kinematics.Chain` from its URDF, tip ``tool0``."""
    from ..kinematics import Chain

    return Chain.from_urdf(str(ur5_urdf()), tip="tool0")


def _target_frame(centre):
    """target -> world of a vertical plate at `centre` facing the robot (-x): its z (into the
    plate) along world +x, its y (image down) along world -z."""
    R = np.column_stack([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
    return pose(R, centre)


@dataclass
class ServoScene:
    """The scene's truth: the camera (intrinsics, image size), its mount tool_T_camera (4x4), the
    target's start pose (target -> world), the dots, and the desired camera: `standoff` m in front
    of the plate's centre, its axes the target's (the dots a centred square)."""

    camera: vision.Camera = field(default_factory=scaled_camera)
    mount: np.ndarray = field(default_factory=lambda: pose(_rot([0.0, 0.0, 0.05]), [0.0, -0.06, 0.03]))
    target_pose: np.ndarray = field(default_factory=lambda: _target_frame([0.62, 0.12, 0.40]))
    target: DotTarget = field(default_factory=DotTarget)
    standoff: float = 0.35

    @property
    def desired_camera(self) -> np.ndarray:
        """The desired camera pose (camera -> world)."""
        return self.target_pose @ pose(np.eye(3), [0.0, 0.0, -self.standoff])

    @property
    def desired_target_in_camera(self) -> np.ndarray:
        """The target in the desired camera (object -> camera), the PBVS goal."""
        return inverse(self.desired_camera) @ self.target_pose


ARM_GROUP = 3  # geom group of the arm's drawn links: rendered by the overview camera only


def _look_at(eye, target, up=(0.0, 0.0, 1.0)):
    """camera -> world of an OpenCV camera at `eye` looking at `target` (x right, y down)."""
    z = np.asarray(target, float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    return pose(np.column_stack([x, np.cross(z, x), z]), eye)


#: the overview camera: 640 x 480, f = 500 px, behind and beside the arm, looking at the arm and the plate
OVERVIEW_CAMERA = vision.Camera(np.array([[500.0, 0, 319.5], [0, 500.0, 239.5], [0, 0, 1]]), image_size=(640, 480))
OVERVIEW = _look_at(np.array([-0.75, -0.85, 0.95]), [0.3, 0.08, 0.3])


def _arm(root, world, chain):
    """The arm of `chain` as :func:`.hand_eye.add_hidden_arm` builds it (a transparent sphere
    per link carries its mass), plus a grey capsule per link between consecutive joint anchors
    (the URDF's meshes replaced by sticks) in geom group ARM_GROUP, which the eye camera does not
    render: a stick figure for the overview only."""
    actuators = element(root, "actuator")
    hidden = dict(type="sphere", size=[0.01], rgba=[0.0, 0.0, 0.0, 0.0])
    A = chain_anchors(chain)
    ends = list(A) + [np.asarray(chain.home_pose, float)[:3, 3]]
    links = []
    for i, a in enumerate(A):
        g = [dict(hidden, pos=a)]
        if np.linalg.norm(ends[i + 1] - a) > 1e-6:
            g.append(dict(type="capsule", fromto=np.r_[a, ends[i + 1]], size=[0.025], rgba=[0.62, 0.66, 0.72, 1.0],
                          group=str(ARM_GROUP)))
        links.append(g)
    return add_chain(world, actuators, chain, "ur5_", np.eye(4), links, [dict(hidden, pos=[0.0, 0.0, 0.0])],
                     ARM_ACTUATION, tool_name="tool")


def build_xml(chain, s: ServoScene):
    """The MJCF text, the (unused) board texture and the arm's RobotInfo of scene `s`."""
    root, world, img = board_scene("cgakin_servo_ur5", s.camera.image_size, 0.02)
    T = s.target_pose
    wall = T[:3, 3] + 0.02 * T[:3, 2]
    element(world, "geom", name="wall", type="box", pos=wall, quat=quat_from_matrix(T[:3, :3]), size=[1.5, 1.5, 0.001],
            rgba=[0.55, 0.55, 0.55, 1.0], contype="0", conaffinity="0")
    tool, info = _arm(root, world, chain)
    element(world, "camera", name="overview", pos=OVERVIEW[:3, 3], quat=quat_from_matrix(OVERVIEW[:3, :3] @ CV_FROM_MJ),
            **mjcf_camera_attributes(OVERVIEW_CAMERA))
    # for the overview only (group ARM_GROUP): the floor, a base pillar and the camera's housing
    element(world, "geom", name="floor", type="plane", size=[1.5, 1.5, 0.01], rgba=[0.3, 0.32, 0.35, 1.0],
            group=str(ARM_GROUP), contype="0", conaffinity="0")
    element(world, "geom", name="pillar", type="cylinder", fromto=[0, 0, 0, 0, 0, 0.05], size=[0.07],
            rgba=[0.25, 0.25, 0.28, 1.0], group=str(ARM_GROUP), contype="0", conaffinity="0")
    element(tool, "geom", name="housing", type="box", pos=s.mount[:3, 3] - 0.02 * s.mount[:3, 2],
            quat=quat_from_matrix(s.mount[:3, :3]), size=[0.02, 0.015, 0.02], rgba=[0.1, 0.1, 0.12, 1.0],
            group=str(ARM_GROUP), contype="0", conaffinity="0")
    element(tool, "camera", name="eye", pos=s.mount[:3, 3], quat=quat_from_matrix(s.mount[:3, :3] @ CV_FROM_MJ),
            **mjcf_camera_attributes(s.camera))
    body = element(world, "body", name="target", mocap="true", pos=T[:3, 3], quat=quat_from_matrix(T[:3, :3]))
    h = s.target.plate_half
    # the plate's front face is the target plane z = 0; the dots 0.1 mm proud of it
    element(body, "geom", name="plate", type="box", pos=[0.0, 0.0, 0.002], size=[h, h, 0.002],
            rgba=[0.95, 0.95, 0.95, 1.0], contype="0", conaffinity="0")
    for i, (c, r) in enumerate(zip(s.target.centres, s.target.radii)):
        element(body, "geom", name=f"dot{i}", type="cylinder", pos=[c[0], c[1], -0.00005], size=[r, 0.00005],
                rgba=[0.05, 0.05, 0.05, 1.0], contype="0", conaffinity="0")
    ET.indent(root)
    return ET.tostring(root, encoding="unicode"), img, info


class ServoUr5Sim:
    """The compiled scene and the arm's state.  ``q`` (6,) rad, ``t`` s; :meth:`step` integrates
    joint rates (the servo's output) and moves the target along ``target_path`` (a function of
    time giving target -> world, default the still start pose)."""

    def __init__(self, scene: ServoScene | None = None, chain=None, target_path=None):
        import mujoco

        from ..ik import for_chain

        self.mj = mujoco
        self.scene = scene or ServoScene()
        self.chain = chain if chain is not None else ur5_chain()
        self.arm = for_chain(self.chain)
        self.target = self.scene.target
        xml, img, self.info = build_xml(self.chain, self.scene)
        self.model = _compile(xml, img)
        self.data = mujoco.MjData(self.model)
        W, H = self.scene.camera.image_size
        self.renderer = mujoco.Renderer(self.model, H, W)
        self._overview = None
        self.qadr = [self.model.jnt_qposadr[self.model.joint(n).id] for n in self.info.joints]
        self.cam_id = self.model.camera("eye").id
        self.lower, self.upper = np.asarray(self.chain.lower, float), np.asarray(self.chain.upper, float)
        self.path = target_path or (lambda t, T=self.scene.target_pose.copy(): T)
        self.q_desired = self.ik_camera(self.scene.desired_camera, None)
        if self.q_desired is None:
            raise ValueError("scene: the desired camera pose is not reachable by the UR5")
        self.reset(self.q_desired)

    @property
    def camera_in_tip(self) -> np.ndarray:
        """The camera's pose in the tip frame as VisualServo.eye_in_hand takes it (x_cam = R x_tip + t)."""
        return inverse(self.scene.mount)

    def ik_camera(self, T_wc, q_ref):
        """The UR5's joints that put the camera at T_wc (camera -> world): the within-limits branch
        nearest q_ref (default: the elbow-up branch with the wrist away from the base), or None."""
        r = self.arm.ik(np.asarray(T_wc, float) @ inverse(self.scene.mount))
        best, score = None, np.inf
        for q, ok in zip(np.asarray(r.solutions), np.asarray(r.within_limits)):
            if not ok or not np.all(np.isfinite(q)) or not np.allclose(self.chain.fk(q), T_wc @ inverse(self.scene.mount),
                                                                      atol=1e-9):
                continue
            if q_ref is not None:  # each joint the turn nearest q_ref (the limits allow +-2 pi)
                q = q + 2 * np.pi * np.round((q_ref - q) / (2 * np.pi))
                q = np.where(q > self.upper, q - 2 * np.pi, np.where(q < self.lower, q + 2 * np.pi, q))
            s = np.linalg.norm(q - q_ref) if q_ref is not None else (abs(q[0]) + (q[1] > 0) * 10 + (q[2] < 0) * 10)
            if s < score:
                best, score = np.array(q, float), s
        return best

    def reset(self, q, t=0.0):
        """Joints q (rad) and time t (s)."""
        q = np.asarray(q, float)
        if q.shape != (6,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q: expected 6 finite joint angles (rad), got {q}")
        self.q, self.t = q.copy(), float(t)
        self._apply()

    def _apply(self):
        self.data.qpos[self.qadr] = self.q
        T = self.path(self.t)
        self.data.mocap_pos[0] = T[:3, 3]
        self.data.mocap_quat[0] = quat_from_matrix(T[:3, :3])
        self.mj.mj_forward(self.model, self.data)

    def target_pose(self) -> np.ndarray:
        """The target's true pose (target -> world) now."""
        return self.path(self.t)

    def camera(self):
        """The eye camera now by MuJoCo's kinematics (a :class:`cgakin.vision.Camera`, exact K)."""
        return camera_from_data(self.model, self.data, self.cam_id, K=np.asarray(self.scene.camera.K))

    def render(self) -> np.ndarray:
        """The eye camera's grey image (H, W) uint8 (the arm's links not drawn)."""
        opt = self.mj.MjvOption()
        opt.geomgroup[ARM_GROUP] = 0
        self.renderer.update_scene(self.data, "eye", scene_option=opt)
        return (self.renderer.render() @ np.array([0.299, 0.587, 0.114])).astype(np.uint8)

    def overview(self) -> np.ndarray:
        """The overview camera's RGB image (480, 640, 3) of the arm (sticks), the camera and the plate."""
        if self._overview is None:
            self._overview = self.mj.Renderer(self.model, 480, 640)
        opt = self.mj.MjvOption()
        opt.geomgroup[ARM_GROUP] = 1
        self._overview.update_scene(self.data, "overview", scene_option=opt)
        return self._overview.render().copy()

    def step(self, rates, dt):
        """Integrate the joint rates (6,) rad/s over dt (s), within the joint limits; the target moves."""
        rates = np.asarray(rates, float)
        if rates.shape != (6,) or not np.all(np.isfinite(rates)):
            raise ValueError(f"rates: expected 6 finite joint rates (rad/s), got {rates}")
        dt = check_dt(dt)
        self.q = np.clip(self.q + rates * dt, self.lower, self.upper)
        self.t += dt
        self._apply()

    def desired_dots(self):
        """The dots found in the image at the desired joints (teaching by showing): (uv (4, 2), visible)."""
        q, t = self.q.copy(), self.t
        self.reset(self.q_desired, 0.0)
        out = DotTracker(self.target).update(self.render())
        self.reset(q, t)
        return out


def random_starts(sim, n, seed=0, **kw):
    """n start joint vectors (n, 6) of the UR5: the camera poses of
    :func:`cgakin.sim.servo_loop.random_camera_poses` around the desired one (its keywords) that the
    arm reaches, by the branch nearest the desired joints."""
    s = sim.scene
    _, qs = random_camera_poses(s.desired_camera, s.camera, s.target, s.target_pose, n, seed,
                                accept=lambda T: sim.ik_camera(T, sim.q_desired), **kw)
    return np.array(qs)


def ur5_case(scale=1.0, target_path=None) -> ServoCase:
    """The UR5 eye-in-hand case (:class:`cgakin.sim.servo_loop.ServoCase`): the sim at
    `scale` x 320 x 240, the desired dots found in its image at the desired joints."""
    from ..control import VisualServo

    sim = ServoUr5Sim(ServoScene(camera=scaled_camera(scale)), target_path=target_path)
    uv, vis = sim.desired_dots()
    if not vis.all():
        raise ValueError("the dots are not all found at the desired pose")
    sim.reset(sim.q_desired)
    T_des = dot_pose(sim.camera(), sim.target, uv, vis)   # PBVS's goal: PnP in the desired image, as the dots'
    case = ServoCase("UR5 eye-in-hand", sim, uv, T_des,
                     lambda o: VisualServo.eye_in_hand(sim.chain, sim.camera_in_tip, o), lambda q: sim.reset(q))
    case.desired_camera = sim.scene.desired_camera
    return case
