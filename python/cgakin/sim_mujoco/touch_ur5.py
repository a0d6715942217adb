"""Section 8.1 on a UR5 in MuJoCo: a stereo pair over the table sees a ball, the UR5 touches it.

The scene (world frame = the UR5's base frame, z up, the table top z = 0): the UR5 generated
from ``UrArm.preset("ur5").chain()`` as in :mod:`.hand_eye`, or from its URDF (:func:`urdf_arm`;
links not drawn, so nothing hides the board or the ball), two cameras fixed 1 m above the table looking straight down with a
baseline of 0.12 m, a chessboard held by the tool at an offset the calibration does not know,
and a small orange ball on the table (the marked point).  The pipeline sees only what a real
one sees -- images, joint readings (through ``UrArm.fk``) and the board's geometry:

1. the rig: both cameras render the board in ``views`` arm poses; :meth:`StereoRig.calibrate`
   (OpenCV's chessboard pipeline) gives both intrinsics and the relative pose;
2. eye to hand: the left camera's corners of the same views and the tool poses by ``UrArm.fk``
   give base_T_camera (and tool_T_board) by :func:`cgakin.vision.hand_eye`, refined by the
   reprojection error with the calibrated left camera;
3. the board is put away (its geom group is not drawn); the ball's centroid in each image
   (:class:`CentroidTracker`, the background rendered without the ball) is triangulated by
   lines (:func:`cgakin.manipulation.triangulate_targets`) into the base frame;
4. :func:`cgakin.manipulation.touch_point` gives the joint path; MuJoCo moves the arm along it
   and the tool body's position (MuJoCo's kinematics) is compared with the ball's true centre.

The truth the stages are held to is the scene's: the cameras' poses and intrinsics, the board's
mount, the ball's centre, MuJoCo's kinematics (tests/python/test_mujoco_touch_ur5.py).
Corner order: as in :mod:`.hand_eye`, each view's order is matched to the board's by the
truth's projection of the first corner (data association only).
"""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from .. import manipulation, vision
from ..ik import UrArm
from .cameras import CV_FROM_MJ, camera_from_pose, mjcf_camera_attributes
from .frames import inverse, pose, quat_from_matrix
from .hand_eye import _reach, _rot, add_hidden_arm, board_points, board_scene
from .mjcf import element

os.environ.setdefault("MUJOCO_GL", "egl")

BOARD, SQUARE, MARGIN = (9, 6), 0.02, 1
BOARD_GROUP, BALL_GROUP = 2, 1  # geom groups: drawn or not per render
#: a start of UrArm.preset("ur5") (rad): the tool 0.41 m over the table at (0.35, 0.11), pointing
#: down; any arm starts at the branch nearest it with its tool there (TouchSim.q_start)
Q_START = np.array([np.pi, -1.9, 1.9, -1.57, -1.57, 0.0])
START_POINT = (0.35, 0.11, 0.41)


def _chain(arm):
    """The kinematics Chain of a UrArm (a method) or a ChainIk of for_chain (a property)."""
    return arm.chain if hasattr(arm, "family") else arm.chain()


def urdf_arm(path: str, tip: str = "ee_link"):
    """The :class:`~cgakin.ik.ChainIk` of a UR5's URDF (e.g. example-robot-data's
    ur_description/urdf/ur5_robot.urdf) for :class:`TouchSim`: the scene's arm from the file."""
    from ..ik import for_chain
    from ..kinematics import Chain

    return for_chain(Chain.from_urdf(str(path), tip=tip))


def _camera_pose(centre):
    """world_T_cv of a camera at `centre` looking straight down, its x along world +y."""
    R = np.column_stack([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    return pose(R, centre)


@dataclass
class TouchScene:
    """The scene's truth: the cameras (world = base frame), the board's mount tool_T_board, the
    ball's centre and radius (m).  ``rig`` is the true StereoRig (world = base frame)."""

    camera: vision.Camera = field(default_factory=lambda: vision.Camera(
        np.array([[700.0, 0, 319.5], [0, 700.0, 239.5], [0, 0, 1]]), image_size=(640, 480)))
    centre: tuple = (0.45, 0.0, 1.0)      # the middle of the two optical centres
    baseline: float = 0.12
    board_mount: np.ndarray = field(default_factory=lambda: pose(_rot([np.pi, 0.0, 0.0]) @ _rot([0.04, -0.03, 0.3]),
                                                                 [0.03, -0.02, 0.06]))
    ball: tuple = (0.45, 0.05, 0.012)
    ball_radius: float = 0.012

    def camera_poses(self):
        """(world_T_left, world_T_right) OpenCV camera frames."""
        c = np.asarray(self.centre, float)
        h = np.array([0.0, self.baseline / 2, 0.0])
        return _camera_pose(c - h), _camera_pose(c + h)

    @property
    def rig(self) -> vision.StereoRig:
        """The true rig: both cameras at their world poses."""
        K, size = np.asarray(self.camera.K), self.camera.image_size
        L, R = self.camera_poses()
        return vision.StereoRig(camera_from_pose(K, L, size), camera_from_pose(K, R, size))


def build_xml(arm, s: TouchScene):
    """The MJCF text, the board texture and the arm's RobotInfo of scene `s`."""
    root, world, img = board_scene("cgakin_touch_ur5", s.camera.image_size, SQUARE)
    element(world, "geom", name="table", type="plane", size=[1.5, 1.5, 0.01], rgba=[0.15, 0.15, 0.17, 1.0])
    element(world, "geom", name="ball", type="sphere", pos=s.ball, size=[s.ball_radius], rgba=[1.0, 0.55, 0.1, 1.0],
            group=str(BALL_GROUP), contype="0", conaffinity="0")
    for name, T in zip(("left", "right"), s.camera_poses()):
        element(world, "camera", name=name, pos=T[:3, 3], quat=quat_from_matrix(T[:3, :3] @ CV_FROM_MJ),
                **mjcf_camera_attributes(s.camera))
    tool, info = add_hidden_arm(root, world, _chain(arm))
    M = s.board_mount
    board = element(tool, "body", name="board", pos=M[:3, 3], quat=quat_from_matrix(M[:3, :3]))
    element(board, "inertial", pos=[0.0, 0.0, 0.0], mass=[0.1], diaginertia=[1e-3, 1e-3, 1e-3])
    element(board, "geom", name="board", type="mesh", mesh="board_quad", material="board", contype="0",
            conaffinity="0", group=str(BOARD_GROUP))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode"), img, info


class TouchSim:
    """The compiled scene: set the joints, render the cameras (with or without board / ball).
    ``arm``: ``UrArm.preset("ur5")`` (default) or the ChainIk of a URDF (:func:`urdf_arm`)."""

    def __init__(self, s: TouchScene | None = None, arm=None):
        import mujoco

        self.mj = mujoco
        self.scene = s or TouchScene()
        self.arm = UrArm.preset("ur5") if arm is None else arm
        xml, img, self.info = build_xml(self.arm, self.scene)
        self.model = mujoco.MjModel.from_xml_string(xml)
        tid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_TEXTURE, "board_tex")
        adr = self.model.tex_adr[tid]
        self.model.tex_data[adr:adr + img.size] = img.ravel()
        self.data = mujoco.MjData(self.model)
        W, H = self.scene.camera.image_size
        self.renderer = mujoco.Renderer(self.model, H, W)
        self.qadr = [self.model.jnt_qposadr[self.model.joint(n).id] for n in self.info.joints]
        self.tool_id = self.model.body(self.info.tool_body).id
        start = manipulation.touch_point(self.arm, START_POINT, Q_START)
        if start.chosen < 0:
            raise ValueError(f"arm: {START_POINT} (the start) is not reachable with the tool pointing down")
        self.q_start = start.q_goal
        self.set_q(self.q_start)

    def set_q(self, q):
        """Put the arm at joints q (rad) and run MuJoCo's kinematics."""
        self.data.qpos[self.qadr] = q
        self.mj.mj_forward(self.model, self.data)

    def place_ball(self, p):
        """Move the ball (the marked point) to centre p (m, base frame); the truth follows."""
        p = np.asarray(p, float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"ball: expected a finite point (3,), got {p}")
        self.model.geom_pos[self.model.geom("ball").id] = p
        self.scene.ball = tuple(float(v) for v in p)
        self.mj.mj_forward(self.model, self.data)

    def tool_position(self) -> np.ndarray:
        """The tool body's position by MuJoCo's kinematics (m, base frame)."""
        return np.array(self.data.xpos[self.tool_id])

    def render(self, board=True, ball=True, colour=False):
        """(left, right) images: grey uint8 (H,W), or RGB with colour=True."""
        opt = self.mj.MjvOption()
        opt.geomgroup[BOARD_GROUP] = int(board)
        opt.geomgroup[BALL_GROUP] = int(ball)
        out = []
        for name in ("left", "right"):
            self.renderer.update_scene(self.data, name, scene_option=opt)
            rgb = self.renderer.render()
            out.append(rgb.copy() if colour else (rgb @ np.array([0.299, 0.587, 0.114])).astype(np.uint8))
        return out


def _order(uv, expected):
    """The detected corners in the board's order (OpenCV may number them from either end)."""
    uv = np.asarray(uv, float)
    return uv[::-1].copy() if np.linalg.norm(uv[0] - expected[0]) > np.linalg.norm(uv[0] - expected[-1]) else uv


def board_views(sim: TouchSim, views=12, seed=0):
    """Rendered pairs of the held board: dict of the joint readings q (N,6), the left and right
    images, and the board's true world poses (for the corner order only).  Each view: the board
    0.35-0.55 m above the table under the cameras, tilted up to 0.35 rad, turned up to 0.5 rad;
    poses the UR5 cannot reach, or where a camera misses the board, are skipped."""
    rng = np.random.default_rng(seed)
    s, pts = sim.scene, board_points(BOARD, SQUARE, MARGIN)
    c = np.asarray(s.centre, float)
    out = {"q": [], "left": [], "right": [], "board": []}
    for _ in range(40 * views):
        if len(out["q"]) == views:
            break
        B = pose(_rot([*rng.uniform(-0.35, 0.35, 2), 0.0]) @ _rot([0.0, 0.0, rng.uniform(-0.5, 0.5)]),
                 [c[0] + rng.uniform(-0.1, 0.1), c[1] + rng.uniform(-0.08, 0.08), rng.uniform(0.35, 0.55)])
        q = _reach(sim.arm, B @ inverse(s.board_mount))
        if q is None:
            continue
        sim.set_q(q)
        L, R = sim.render(board=True, ball=False)
        uv = [vision.find_chessboard(img, BOARD) for img in (L, R)]
        if uv[0] is None or uv[1] is None:
            continue
        out["q"].append(q)
        out["left"].append(L)
        out["right"].append(R)
        out["board"].append(B)
    sim.set_q(sim.q_start)
    out["q"] = np.array(out["q"])
    return out


def _angle(R1, R2):
    return float(np.arccos(np.clip((np.trace(np.asarray(R1).T @ np.asarray(R2)) - 1) / 2, -1.0, 1.0)))


def calibrate_rig(sim: TouchSim, v) -> dict:
    """Stage 1: the stereo rig from the rendered pairs, and its errors against the scene."""
    cal = vision.StereoRig.calibrate(v["left"], v["right"], BOARD, SQUARE)
    true = sim.scene.rig
    K_err = max(np.abs(np.asarray(c.K) - np.asarray(t.K)).max() for c, t in ((cal.rig.left, true.left),
                                                                             (cal.rig.right, true.right)))
    return {"calibration": cal, "rig": cal.rig, "rms_px": float(cal.rms), "K_error_px": float(K_err),
            "R_error_rad": _angle(cal.rig.R, true.R), "T_error_m": float(np.linalg.norm(cal.rig.T - true.T)),
            "baseline_error_m": float(abs(cal.rig.baseline - true.baseline)),
            "dist_max": float(max(np.abs(cal.rig.left.dist).max(), np.abs(cal.rig.right.dist).max()))}


def calibrate_hand_eye(sim: TouchSim, v, rig_stage) -> dict:
    """Stage 2 (eye to hand): base_T_left-camera from the left corners and ``UrArm.fk`` of the
    joint readings, refined by the reprojection error with the calibrated left camera."""
    cal, cam = rig_stage["calibration"], rig_stage["rig"].left
    pts = board_points(BOARD, SQUARE, MARGIN)
    truth_left = sim.scene.rig.left
    corners = [_order(cal.corners_left[k], truth_left.project(pts @ v["board"][i][:3, :3].T + v["board"][i][:3, 3]))
               for k, i in enumerate(cal.used)]
    robot = np.array([sim.arm.fk(v["q"][i]) for i in cal.used])
    r = vision.hand_eye(robot, None, "eye_to_hand", corners=corners, board_points=pts, camera=cam)
    X_true = sim.scene.camera_poses()[0]
    return {"result": r, "X": r.X, "views": len(cal.used), "reprojection_rms_px": r.reprojection_rms,
            "X_rotation_error_rad": _angle(r.X[:3, :3], X_true[:3, :3]),
            "X_translation_error_m": float(np.linalg.norm(r.X[:3, 3] - X_true[:3, 3])),
            "Y_translation_error_m": float(np.linalg.norm(r.Y[:3, 3] - sim.scene.board_mount[:3, 3]))}


def ball_centroids(sim: TouchSim):
    """The ball's centroid (u, v) in each image, or None where it is not found: a
    :class:`CentroidTracker` per camera learns the table without the ball (board put away),
    then finds the ball by background subtraction."""
    images = {"background": sim.render(board=False, ball=False), "ball": sim.render(board=False, ball=True, colour=True)}
    grey = [(img @ np.array([0.299, 0.587, 0.114])).astype(np.uint8) for img in images["ball"]]
    out = []
    for bg, img in zip(images["background"], grey):
        tr = vision.CentroidTracker(n=1, threshold=20.0, min_mass=500.0)
        tr.update(bg)
        c = tr.update(img)
        out.append((c.u, c.v) if c else None)
    return out, images


def triangulate_ball(sim: TouchSim, rig, base_T_camera) -> dict:
    """Stage 3: the ball's centroids met by lines (section 8.1), in the base frame."""
    uv, images = ball_centroids(sim)
    res = {"uv_left": uv[0], "uv_right": uv[1], "images": images, "found": uv[0] is not None and uv[1] is not None}
    if not res["found"]:
        return res
    P, gap, status = manipulation.triangulate_targets(rig, [uv[0]], [uv[1]], rig_to_arm=base_T_camera)
    res.update(point=P[0], ray_gap_m=float(gap[0]), status=int(status[0]),
               error_m=float(np.linalg.norm(P[0] - np.asarray(sim.scene.ball))))
    return res


def touch(sim: TouchSim, p, q_current=None) -> dict:
    """Stage 4: the touch task of the UR5 to p; MuJoCo moves the arm along the joint path and
    the tool body's positions are its kinematics'."""
    t = manipulation.touch_point(sim.arm, p, sim.q_start if q_current is None else q_current)
    out = {"task": t, "reach": t.reach, "chosen": t.chosen}
    if t.chosen < 0:
        return out
    tool = []
    for q in t.path.q:
        sim.set_q(q)
        tool.append(sim.tool_position())
    out["tool_path"] = np.array(tool)
    out["distance_m"] = float(np.linalg.norm(tool[-1] - np.asarray(sim.scene.ball)))
    return out


#: ball centres (m, base frame) on the table for run(): ahead, to the left, to the right
BALLS = ((0.45, 0.05, 0.012), (0.38, -0.12, 0.012), (0.55, 0.10, 0.012))


def run(views=12, seed=0, balls=BALLS, arm=None) -> dict:
    """The whole pipeline: the rig and the hand-eye calibration once, then for each ball centre
    the triangulation and the touch.  Returns the stages' dicts ('rig', 'hand_eye', 'views',
    'touches': [{'ball', 'triangulation', 'touch'}]) and the sim.  ``arm``: as :class:`TouchSim`'s."""
    if int(views) < 3:
        raise ValueError(f"views: expected at least 3 board views, got {views}")
    sim = TouchSim(arm=arm)
    v = board_views(sim, int(views), seed)
    if len(v["q"]) < 3:
        raise ValueError(f"views: the board was seen in both cameras in only {len(v['q'])} reachable poses")
    rig = calibrate_rig(sim, v)
    he = calibrate_hand_eye(sim, v, rig)
    touches = []
    for b in balls:
        sim.place_ball(b)
        tri = triangulate_ball(sim, rig["rig"], he["X"])
        t = touch(sim, tri["point"]) if tri["found"] else {"reach": "not seen", "chosen": -1}
        touches.append({"ball": np.asarray(b, float), "triangulation": tri, "touch": t})
        sim.set_q(sim.q_start)
    return {"sim": sim, "views": v, "rig": rig, "hand_eye": he, "touches": touches}
