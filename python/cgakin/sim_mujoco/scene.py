"""The paper's set-up as one MuJoCo scene: the head watching the arm's workspace.

World frame: the paper's, y up, gravity -y, the floor (table top) is y = 0
(:mod:`.frames`).  Robots are placed by ``world_from_head`` / ``world_from_arm``
(4x4 poses of their base frames, the frames of ``PanTilt.fk`` / ``Arm5.fk``).
Default placement: the head's base at the world origin (so the head frame IS the
world frame of the simulator's ground truth), looking along +z at the arm whose
base stands 0.9 m in front of it and 0.4 m to the side (world -x, the
right of the head's images), seen broadside, clear of the target's paths of
cgakin.sim.scenarios (about (0, 0.35, 1.2)).

Objects:
* ``target`` - the ball the head tracks: a mocap body (moved kinematically along
  a path), bright, collision-free;
* ``box`` - the grasp object: a free cube with a black / light-grey checker on
  every face (2x2 squares per face, so each face has a centre X-corner and its
  corners stand out against the grey floor);
* ``board`` (optional) - a chessboard for calibration, a mocap quad whose texture
  is generated in code (:func:`chessboard_texture`).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ..ik import Arm5, PanTilt
from ..vision import Camera
from . import mjcf
from .cameras import check_renderable
from .frames import GRAVITY, PLANE_UP_QUAT, check_pose, pose

element = mjcf.element


def default_camera(image_size=(640, 480), f=600.0) -> Camera:
    """The head's camera (as cgakin.control's StereoHead default): square pixels, f = 600 px,
    principal point at the image centre."""
    W, H = image_size
    return Camera(np.array([[f, 0.0, (W - 1) / 2.0], [0.0, f, (H - 1) / 2.0], [0.0, 0.0, 1.0]]),
                  image_size=(int(W), int(H)))


@dataclass
class SceneConfig:
    """What goes into the scene; every pose a (4,4) in the world frame.

    Lengths are in model units; ``scale`` is model units per metre (1000 for a model in
    millimetres) and scales only what the scene adds around the given objects: the
    room (floor, wall), gravity and the cameras' clipping planes.  The defaults of the
    other lengths are metres.
    """

    head: PanTilt = field(default_factory=PanTilt)
    camera: Camera = field(default_factory=default_camera)
    baseline: float = 0.12
    world_from_head: np.ndarray = field(default_factory=lambda: np.eye(4))
    arm: Optional[Arm5] = field(default_factory=Arm5)
    world_from_arm: np.ndarray = field(default_factory=lambda: pose(p=(-0.40, 0.0, 0.90)))
    box_half: float = 0.025
    box_in_arm: tuple = (0.24, None, -0.08)  # box centre in the arm's base frame (y = resting on the floor)
    ball_radius: float = 0.03
    ball_start: tuple = (0.0, 0.35, 1.0)  # in the head's base frame
    chessboard: Optional[tuple] = None  # ((cols, rows) inner corners, square metres)
    walls: bool = True
    timestep: float = 0.002
    scale: float = 1.0
    # MSAA samples per pixel of the offscreen buffer: 0 (default) renders both 640x480
    # cameras in about half the time of 4 (llvmpipe); sphere centroids agree with the
    # projection to 0.25 px worst without, 0.11 px with (tests/python/test_mujoco_cameras.py)
    antialias: int = 0
    tessellation: tuple = (24, 12)  # slices, stacks of rendered spheres, capsules, cylinders
    head_actuation: mjcf.Actuation = mjcf.HEAD_ACTUATION
    arm_actuation: mjcf.Actuation = mjcf.ARM_ACTUATION
    # bright marker balls on the gripper for the grasp loop: (k,3) centres in the tool frame
    # of Arm5.fk (cgakin.sim.grasp_sim.MARKERS_IN_TOOL), or None (the pan-tilt scenes: the
    # ball must stay the brightest thing in the images)
    gripper_markers: Optional[np.ndarray] = None
    marker_radius: float = 0.006


@dataclass
class SceneInfo:
    """Names inside the compiled model and the placements used."""

    config: SceneConfig
    head: mjcf.RobotInfo
    arm: Optional[mjcf.RobotInfo]
    cameras: tuple  # (left, right) camera names
    board_size: Optional[tuple] = None  # (width, height) metres of the board's quad


def chessboard_texture(board=(9, 6), px_per_square=48, margin=1):
    """A chessboard image (rows, cols, 3) uint8: (cols+1) x (rows+1) squares plus a white margin.

    ``board`` counts INNER corners (OpenCV's patternSize).  Returns (image, (width, height)
    in squares, including the margin).
    """
    cols, rows = board
    nx, ny = cols + 1 + 2 * margin, rows + 1 + 2 * margin
    iy, ix = np.mgrid[0:ny * px_per_square, 0:nx * px_per_square] // px_per_square
    inner = (ix >= margin) & (ix < nx - margin) & (iy >= margin) & (iy < ny - margin)
    black = inner & (((ix - margin) + (iy - margin)) % 2 == 0)
    img = np.where(black, 0, 255).astype(np.uint8)
    return np.repeat(img[:, :, None], 3, axis=2), (nx, ny)


def _assets(root, cfg):
    asset = element(root, "asset")
    element(asset, "texture", name="floor_tex", type="2d", builtin="checker", width="256", height="256",
        rgb1=[0.28, 0.28, 0.28], rgb2=[0.36, 0.36, 0.36])
    element(asset, "material", name="floor", texture="floor_tex", texrepeat=[8.0, 8.0], reflectance=[0.0])
    element(asset, "texture", name="wall_tex", type="2d", builtin="checker", width="256", height="256",
        rgb1=[0.30, 0.32, 0.34], rgb2=[0.40, 0.42, 0.44])
    element(asset, "material", name="wall", texture="wall_tex", texrepeat=[6.0, 4.0])
    # the box's light squares stay below the level of the bright target (grey ~170 lit,
    # against the tracker's 195 of cgakin.sim.loop.TRACKER_LEVEL), the dark ones are black
    element(asset, "texture", name="box_tex", type="cube", builtin="checker", width="128", height="128",
        rgb1=[0.55, 0.55, 0.55], rgb2=[0.0, 0.0, 0.0])
    element(asset, "material", name="box", texture="box_tex", specular=[0.1])
    element(asset, "material", name="robot", rgba=[0.75, 0.55, 0.2, 1.0], specular=[0.2])
    element(asset, "material", name="robot_dark", rgba=[0.15, 0.15, 0.17, 1.0])
    element(asset, "material", name="camera_body", rgba=[0.05, 0.05, 0.05, 1.0])
    element(asset, "material", name="target", rgba=[1.0, 1.0, 1.0, 1.0], emission=[0.7])
    if cfg.chessboard is not None:
        (cols, rows), square = cfg.chessboard
        img, (nx, ny) = chessboard_texture((cols, rows))
        element(asset, "texture", name="board_tex", type="2d", builtin="flat", width=str(img.shape[1]),
            height=str(img.shape[0]), rgb1=[1.0, 1.0, 1.0])
        element(asset, "material", name="board", texture="board_tex", specular=[0.0], shininess=[0.0])
        w, h = nx * square, ny * square
        # A quad in the board's x-y plane, normal +z, texture corner (0,0) at (-w/2, +h/2).
        element(asset, "mesh", name="board_quad", inertia="shell",
            vertex=[-w / 2, -h / 2, 0, w / 2, -h / 2, 0, w / 2, h / 2, 0, -w / 2, h / 2, 0],
            face="0 1 2 0 2 3", texcoord=[0, 1, 1, 1, 1, 0, 0, 0])
        return asset, (w, h), img
    return asset, None, None


def build_xml(cfg: SceneConfig):
    """The scene's MJCF text, its SceneInfo and the code-made textures {name: (H,W,3) uint8}."""
    check_renderable(cfg.camera)
    if not np.isfinite(cfg.baseline) or cfg.baseline <= 0:
        raise ValueError(f"baseline: expected a positive length, got {cfg.baseline}")
    root = ET.Element("mujoco", model="cgakin_paper_setup")
    element(root, "compiler", angle="radian", inertiafromgeom="auto")
    s = float(cfg.scale)
    if not np.isfinite(s) or s <= 0:
        raise ValueError(f"scale: expected model units per metre > 0, got {cfg.scale}")
    element(root, "option", timestep=[cfg.timestep], gravity=GRAVITY * s, integrator="implicitfast")
    # near / far clipping of the cameras: 0.01 m .. 20 m (vis.map.znear/zfar scale stat.extent)
    element(root, "statistic", extent=[s], center=np.array([0.0, 0.3, 0.8]) * s)
    vis = element(root, "visual")
    W, H = cfg.camera.image_size
    element(vis, "global", offwidth=str(max(W, 640)), offheight=str(max(H, 480)))
    element(vis, "quality", offsamples=str(int(cfg.antialias)), numslices=str(int(cfg.tessellation[0])),
        numstacks=str(int(cfg.tessellation[1])))
    element(vis, "map", znear=[0.01], zfar=[20.0])
    element(vis, "headlight", ambient=[0.35, 0.35, 0.35], diffuse=[0.45, 0.45, 0.45], specular=[0.05, 0.05, 0.05])
    _, board_size, board_img = _assets(root, cfg)
    world = element(root, "worldbody")
    element(world, "light", name="sun", directional="true", pos=[0.0, 3.0 * s, 0.0], dir=[0.2, -1.0, 0.3],
        diffuse=[0.5, 0.5, 0.5], castshadow="false")
    # plane size[2]: the grid spacing MuJoCo draws the plane with (fewer quads render faster)
    element(world, "geom", name="floor", type="plane", size=np.array([3.0, 3.0, 0.25]) * s, quat=PLANE_UP_QUAT,
        material="floor")
    if cfg.walls:
        # a wall behind the arm, facing the head (normal -z)
        element(world, "geom", name="wall_back", type="plane", size=np.array([3.0, 1.5, 0.25]) * s,
            pos=np.array([0.0, 1.5, 2.2]) * s, quat=[0.0, 0.0, 1.0, 0.0], material="wall")
    actuators = element(root, "actuator")
    head_tool, head_info = mjcf.add_chain(
        world, actuators, cfg.head.chain(), "head_", cfg.world_from_head,
        mjcf.pan_tilt_link_geoms(cfg.head, cfg.baseline), mjcf.pan_tilt_tool_geoms(cfg.baseline),
        cfg.head_actuation, tool_name="camera")
    head_info.cameras = mjcf.head_cameras(head_tool, cfg.camera, cfg.baseline, "head_")
    arm_info = None
    if cfg.arm is not None:
        arm_tool, arm_info = mjcf.add_chain(world, actuators, cfg.arm.chain(), "arm_", cfg.world_from_arm,
                                            mjcf.arm5_link_geoms(cfg.arm), mjcf.arm5_tool_geoms(cfg.arm),
                                            cfg.arm_actuation, tool_name="gripper")
        for k, c in enumerate(() if cfg.gripper_markers is None else np.asarray(cfg.gripper_markers, float)):
            element(arm_tool, "geom", name=f"marker{k}", type="sphere", pos=c, size=[cfg.marker_radius],
                material="target", contype="0", conaffinity="0")
        T = check_pose(cfg.world_from_arm, "world_from_arm")
        bx, by, bz = cfg.box_in_arm
        local = np.array([bx, cfg.box_half if by is None else by, bz])
        box = element(world, "body", name="box", pos=T[:3, :3] @ local + T[:3, 3])
        element(box, "freejoint", name="box_free")
        element(box, "geom", name="box", type="box", size=[cfg.box_half] * 3, material="box", mass=[0.08])
    Th = check_pose(cfg.world_from_head, "world_from_head")
    ball = element(world, "body", name="target", mocap="true", pos=Th[:3, :3] @ np.asarray(cfg.ball_start) + Th[:3, 3])
    element(ball, "geom", name="target", type="sphere", size=[cfg.ball_radius], material="target",
        contype="0", conaffinity="0")
    textures = {}
    if cfg.chessboard is not None:
        board = element(world, "body", name="board", mocap="true", pos=[0.0, -5.0, 0.0])  # parked below the floor
        element(board, "inertial", pos=[0.0, 0.0, 0.0], mass=[0.1], diaginertia=[1e-3, 1e-3, 1e-3])
        element(board, "geom", name="board", type="mesh", mesh="board_quad", material="board", contype="0",
            conaffinity="0")
        textures["board_tex"] = board_img
    info = SceneInfo(cfg, head_info, arm_info, tuple(head_info.cameras), board_size)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode"), info, textures


def compile_scene(cfg: Optional[SceneConfig] = None):
    """(MjModel, SceneInfo) of the scene; code-made textures are written into the model."""
    import mujoco

    cfg = cfg or SceneConfig()
    xml, info, textures = build_xml(cfg)
    model = mujoco.MjModel.from_xml_string(xml)
    for name, img in textures.items():
        tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXTURE, name)
        h, w, c = img.shape
        if (model.tex_height[tid], model.tex_width[tid], model.tex_nchannel[tid]) != (h, w, c):
            raise RuntimeError(f"texture {name}: model has {model.tex_height[tid]}x{model.tex_width[tid]}"
                               f"x{model.tex_nchannel[tid]}, generated {h}x{w}x{c}")
        adr = model.tex_adr[tid]
        model.tex_data[adr:adr + img.size] = img.ravel()
    return model, info
