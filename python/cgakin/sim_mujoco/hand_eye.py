"""Hand-eye calibration on MuJoCo images: a UR5 with a camera on its tool views a chessboard.

The scene: the UR5 generated from ``UrArm.preset("ur5").chain()`` (:func:`.mjcf.add_chain`, its
base the world frame; its links are not drawn, so they cannot hide the board), a camera fixed
on the tool at a known mount X (tool_T_camera), and a chessboard fixed in the world at
Y (base_T_board).  For each view, a camera pose facing the board is chosen, the UR5's
closed-form IK gives joint angles that reach it, MuJoCo moves the arm (its own kinematics of
the generated bodies) and renders the camera's image; OpenCV's corner detector finds the
board.  The calibration sees only what a real one sees: the joint readings (through
``UrArm.fk``), the corner pixels, the board's geometry and the intrinsics; X and Y are the
truth it is held to (tests/python/test_mujoco_hand_eye.py).

Corner order: OpenCV numbers the corners of a 9 x 6 board from one end or from the other;
each view's order is matched to the board's by the side on which the board's first row
appears (the truth's projection serves this data association only).
"""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import numpy as np

from .. import vision
from ..ik import UrArm
from .cameras import CV_FROM_MJ, mjcf_camera_attributes
from .frames import inverse, pose, quat_from_matrix
from .mjcf import ARM_ACTUATION, add_chain, chain_anchors, element
from .scene import chessboard_texture

os.environ.setdefault("MUJOCO_GL", "egl")

BOARD, SQUARE, MARGIN = (9, 6), 0.03, 1


def board_points(board=BOARD, square=SQUARE, margin=MARGIN) -> np.ndarray:
    """(cols*rows, 3) inner corners in the board body's frame, row-major as OpenCV lists them:
    the quad's texture has its top-left at (-w/2, +h/2), x along the image's columns."""
    cols, rows = board
    nx, ny = cols + 1 + 2 * margin, rows + 1 + 2 * margin
    w, h = nx * square, ny * square
    return np.array([[-w / 2 + (margin + 1 + c) * square, h / 2 - (margin + 1 + r) * square, 0.0]
                     for r in range(rows) for c in range(cols)])


def _rot(w):
    a = float(np.linalg.norm(w))
    if a == 0:
        return np.eye(3)
    k = np.asarray(w, float) / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def board_scene(model, image_size, square, board=BOARD, margin=MARGIN):
    """The MJCF root of a scene with a chessboard: the compiler, an offscreen buffer of at least
    `image_size`, a headlight, and the board's texture, material and quad mesh ``board_quad``
    (squares of side `square`).  Returns (root, worldbody, the board texture image)."""
    root = ET.Element("mujoco", model=model)
    element(root, "compiler", angle="radian")
    W, H = image_size
    vis = element(root, "visual")
    element(vis, "global", offwidth=str(max(W, 640)), offheight=str(max(H, 480)))
    element(vis, "headlight", ambient=[0.5, 0.5, 0.5], diffuse=[0.4, 0.4, 0.4], specular=[0.0, 0.0, 0.0])
    asset = element(root, "asset")
    img, (nx, ny) = chessboard_texture(board, margin=margin)
    element(asset, "texture", name="board_tex", type="2d", builtin="flat", width=str(img.shape[1]),
            height=str(img.shape[0]), rgb1=[1.0, 1.0, 1.0])
    element(asset, "material", name="board", texture="board_tex", specular=[0.0], shininess=[0.0])
    w, h = nx * square, ny * square
    element(asset, "mesh", name="board_quad", inertia="shell",
            vertex=[-w / 2, -h / 2, 0, w / 2, -h / 2, 0, w / 2, h / 2, 0, -w / 2, h / 2, 0],
            face="0 1 2 0 2 3", texcoord=[0, 1, 1, 1, 1, 0, 0, 0])
    return root, element(root, "worldbody"), img


def add_hidden_arm(root, world, chain):
    """The arm of `chain` (the UR5) in `world` with links not drawn, so that they hide neither
    board nor ball: each link a small transparent sphere on its joint line (MuJoCo needs mass on
    moving bodies), its actuators in a new ``actuator`` element.  Returns (tool body, RobotInfo)."""
    actuators = element(root, "actuator")
    hidden = dict(type="sphere", size=[0.01], rgba=[0.0, 0.0, 0.0, 0.0])
    links = [[dict(hidden, pos=a)] for a in chain_anchors(chain)]
    return add_chain(world, actuators, chain, "ur5_", np.eye(4), links, [dict(hidden, pos=[0.0, 0.0, 0.0])],
                     ARM_ACTUATION, tool_name="tool")


def build_xml(arm, mount, board_pose, camera):
    """The MJCF text and the board texture: the arm (invisible links), its tool camera 'eye' at
    `mount`, the board at `board_pose` (both 4x4)."""
    root, world, img = board_scene("cgakin_hand_eye", camera.image_size, SQUARE)
    tool, info = add_hidden_arm(root, world, arm.chain())
    element(tool, "camera", name="eye", pos=mount[:3, 3], quat=quat_from_matrix(mount[:3, :3] @ CV_FROM_MJ),
            **mjcf_camera_attributes(camera))
    board = element(world, "body", name="board", pos=board_pose[:3, 3], quat=quat_from_matrix(board_pose[:3, :3]))
    element(board, "inertial", pos=[0.0, 0.0, 0.0], mass=[0.1], diaginertia=[1e-3, 1e-3, 1e-3])
    element(board, "geom", name="board", type="mesh", mesh="board_quad", material="board", contype="0",
            conaffinity="0")
    ET.indent(root)
    return ET.tostring(root, encoding="unicode"), img, info


def _compile(xml, img):
    import mujoco

    model = mujoco.MjModel.from_xml_string(xml)
    tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXTURE, "board_tex")
    adr = model.tex_adr[tid]
    model.tex_data[adr:adr + img.size] = img.ravel()
    return model


def _reach(arm, T):
    """The first within-limits IK solution of the UR5 for tool pose T, or None."""
    r = arm.ik(T)
    for q, ok in zip(np.asarray(r.solutions), np.asarray(r.within_limits)):
        if ok and np.all(np.isfinite(q)) and np.allclose(arm.fk(q), T, atol=1e-9):
            return q
    return None


def calibration_views(views=12, seed=0, camera=None, images=False):
    """Rendered calibration data: dict with robot poses (N,4,4) from the joint readings, the
    corners [(54,2)] of each view where the board was found, board points, the camera, the joint
    readings and the truth X (mount), Y (board); with ``images``, also the grey images (H,W)
    uint8 of those views under ``"images"``."""
    import mujoco

    rng = np.random.default_rng(seed)
    arm = UrArm.preset("ur5")
    camera = camera or vision.Camera(np.array([[600.0, 0, 319.5], [0, 600.0, 239.5], [0, 0, 1]]),
                                     image_size=(640, 480))
    X = pose(_rot([0.05, -0.08, 0.1]), [0.03, -0.04, 0.07])        # tool_T_camera
    Y = pose(_rot([0.0, 0.0, 0.4]), [0.45, 0.15, 0.05])            # base_T_board, facing up (+z)
    xml, img, info = build_xml(arm, X, Y, camera)
    model = _compile(xml, img)
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, camera.image_size[1], camera.image_size[0])
    qadr = [model.jnt_qposadr[model.joint(n).id] for n in info.joints]
    pts = board_points()
    robot, corners, readings, kept = [], [], [], []
    while len(robot) < views:
        # the camera 0.35-0.5 m above the board, looking down at it, tilted up to 0.35 rad
        C = pose(_rot(rng.uniform(-0.35, 0.35, 3)) @ _rot([np.pi, 0, 0]),
                 [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.35, 0.5)])
        q = _reach(arm, Y @ inverse(C) @ inverse(X))               # P X C = Y
        if q is None:
            continue
        data.qpos[qadr] = q
        mujoco.mj_forward(model, data)
        renderer.update_scene(data, "eye")
        grey = (renderer.render() @ np.array([0.299, 0.587, 0.114])).astype(np.uint8)
        uv = vision.find_chessboard(grey, BOARD)
        if uv is None:
            continue
        expected = camera.project(pts @ C[:3, :3].T + C[:3, 3])
        if np.linalg.norm(uv[0] - expected[0]) > np.linalg.norm(uv[0] - expected[-1]):
            uv = uv[::-1]
        robot.append(arm.fk(q))
        corners.append(np.asarray(uv, float))
        readings.append(q)
        if images:
            kept.append(grey)
    out = {"robot": np.array(robot), "corners": corners, "board_points": pts, "camera": camera,
           "q": np.array(readings), "X": X, "Y": Y}
    if images:
        out["images"] = kept
    return out


def calibrate(views=12, seed=0):
    """(HandEyeResult by corners and reprojection, the data of :func:`calibration_views`)."""
    d = calibration_views(views, seed)
    r = vision.hand_eye(d["robot"], None, corners=d["corners"], board_points=d["board_points"], camera=d["camera"])
    return r, d
