"""MJCF models of the paper's robots, generated from the cgakin objects.

Nothing here is a hand-written copy of a robot.  A robot's MuJoCo body tree is
generated from its :class:`cgakin.Chain` (``Arm5().chain()``, ``PanTilt().chain()``):

* joint i is a hinge on the home joint line L_i (eq 57): its axis is the line's
  direction, its anchor a point of the line, so MuJoCo's joint rotation by q_i
  about the axis (right-hand rule) is the motor exp(-q_i/2 L_i) of eq (58);
* every body frame has the WORLD orientation at home (q = 0) and sits on its
  joint line (at the point nearest to the previous body's origin), so the
  product of MuJoCo's joint rotations is the product of the joint motors;
* the tool frame is a joint-less body at the chain's home tip pose (the
  gripper frame of ``Arm5.fk``, the cyclopean camera frame of ``PanTilt.fk``),
  so its ``data.xpos`` / ``data.xmat`` equal the cgakin forward kinematics.

Link geoms (for mass and looks) come from the robots' own joint points at home.
The world frame is the paper's, y up (see :mod:`.frames`).  Robot geoms do not
collide (contype = conaffinity = 0): the arm's gripper has no fingers that close
yet, and the loops of this project command joint rates, not contacts.

Dynamics: each joint has a velocity servo (MuJoCo's ``velocity`` actuator,
force = kv (ctrl - qdot)) with a rate limit (ctrlrange) and a torque limit
(forcerange), rotor inertia (armature) and joint friction (damping); the bodies
are gravity-compensated (``gravcomp``), as servos with a gravity model are, so a
zero rate holds the pose.  See :data:`ARM_ACTUATION`, :data:`HEAD_ACTUATION`.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from ..geometry import decompose
from .cameras import MJ_CAMERA_IN_CV_FRAME_QUAT, mjcf_camera_attributes
from .frames import check_pose, num, quat_from_matrix


@dataclass(frozen=True)
class Actuation:
    """Velocity servo of one joint: force = kv (ctrl - qdot), |ctrl| <= max_rate, |force| <= max_force."""

    kv: float
    max_rate: float  # rad/s
    max_force: float  # N m
    armature: float = 0.01  # kg m^2, reflected rotor inertia
    damping: float = 0.02  # N m s / rad, joint friction


#: Servo defaults: a small arm (Dynamixel-class joints) and a fast camera head.
ARM_ACTUATION = Actuation(kv=8.0, max_rate=2.0, max_force=6.0)
HEAD_ACTUATION = Actuation(kv=1.5, max_rate=4.0, max_force=1.5, armature=0.005, damping=0.005)


def element(parent, tag, **attrs):
    """Append an MJCF element; numeric attribute values are written exactly (:func:`.frames.num`)."""
    e = ET.SubElement(parent, tag)
    for k, v in attrs.items():
        e.set(k, v if isinstance(v, str) else num(v))
    return e


def _joint_axes(chain):
    """(direction (3,), location (3,)) of each home joint line of a revolute chain."""
    axes = []
    for j, (L, kind) in enumerate(zip(chain.home_lines, chain.joint_types)):
        if kind not in ("R", "revolute"):
            raise ValueError(f"joint {j}: only revolute joints ('R') are generated, got {kind!r}")
        d = decompose(L)
        if d.kind != "line":
            raise ValueError(f"joint {j}: the home joint line decomposes as {d.kind!r}, expected a line")
        axes.append((np.asarray(d.direction, float), np.asarray(d.location, float)))
    return axes


def _nearest_on_line(p, direction, location):
    return location + np.dot(p - location, direction) * direction


def chain_anchors(chain):
    """Home body origins (dof, 3): each on its joint line, nearest to the previous one (the base origin first)."""
    prev = np.zeros(3)
    anchors = []
    for d, loc in _joint_axes(chain):
        prev = _nearest_on_line(prev, d, loc)
        anchors.append(prev)
    return np.array(anchors)


@dataclass
class RobotInfo:
    """Names and placement of one generated robot inside a scene."""

    prefix: str
    joints: list
    actuators: list
    tool_body: str
    world_from_base: np.ndarray
    cameras: list = field(default_factory=list)


def add_chain(worldbody, actuator_el, chain, prefix, world_from_base, link_geoms, tool_geoms, actuation,
              tool_name="tool"):
    """Append a robot generated from ``chain`` (see the module doc) under ``worldbody``.

    ``link_geoms[i]``: list of (tag attrs dict) geoms of body i in HOME WORLD coordinates
    of the robot base (positions / fromto), moved into the body frame here.
    Returns (the tool body element, RobotInfo).
    """
    world_from_base = check_pose(world_from_base, "world_from_base")
    base = element(worldbody, "body", name=f"{prefix}base", pos=world_from_base[:3, 3],
               quat=quat_from_matrix(world_from_base[:3, :3]))
    axes = _joint_axes(chain)
    anchors = chain_anchors(chain)
    names = list(chain.joint_names) or [f"q{j + 1}" for j in range(chain.dof)]
    lower, upper = np.asarray(chain.lower, float), np.asarray(chain.upper, float)
    parent, origin = base, np.zeros(3)
    joints, acts = [], []
    for j, ((d, _), a) in enumerate(zip(axes, anchors)):
        # gravcomp: the servos carry a gravity model, so a zero rate command holds the pose
        body = element(parent, "body", name=f"{prefix}{names[j]}_link", pos=a - origin, gravcomp=[1.0])
        jn = f"{prefix}{names[j]}"
        attrs = dict(name=jn, type="hinge", pos=[0.0, 0.0, 0.0], axis=d, armature=[actuation.armature],
                     damping=[actuation.damping])
        if np.isfinite(lower[j]) and np.isfinite(upper[j]):
            attrs.update(limited="true", range=[lower[j], upper[j]])
        element(body, "joint", **attrs)
        for g in link_geoms[j]:
            _add_geom(body, g, a)
        element(actuator_el, "velocity", name=f"{jn}_servo", joint=jn, kv=[actuation.kv], ctrllimited="true",
            ctrlrange=[-actuation.max_rate, actuation.max_rate], forcelimited="true",
            forcerange=[-actuation.max_force, actuation.max_force])
        joints.append(jn)
        acts.append(f"{jn}_servo")
        parent, origin = body, a
    tip = np.asarray(chain.home_pose, float)
    tool = element(parent, "body", name=f"{prefix}{tool_name}", pos=tip[:3, 3] - origin, quat=quat_from_matrix(tip[:3, :3]),
               gravcomp=[1.0])
    # tool geoms are given in the tool frame
    for g in tool_geoms:
        _add_geom(tool, g, np.zeros(3))
    element(tool, "site", name=f"{prefix}{tool_name}_site", pos=[0.0, 0.0, 0.0], size=[0.004], rgba=[1, 0, 0, 0.0])
    return tool, RobotInfo(prefix, joints, acts, f"{prefix}{tool_name}", world_from_base)


def _add_geom(body, g, origin):
    g = dict(g)
    if "fromto" in g:
        ft = np.asarray(g["fromto"], float).reshape(2, 3) - origin
        g["fromto"] = ft.ravel()
    if "pos" in g:
        g["pos"] = np.asarray(g["pos"], float) - origin
    g.setdefault("contype", "0")
    g.setdefault("conaffinity", "0")
    element(body, "geom", **g)


def arm5_link_geoms(arm, radius=0.018):
    """Geoms of the arm's five bodies from its home joint points (robot base coordinates)."""
    p0, p1, p2, pt = (np.asarray(v, float) for v in arm.joint_points(np.zeros(5)))
    up = np.array([0.0, 1.0, 0.0])
    col = np.array([0.0, arm.h, 0.0])
    mat = dict(material="robot")
    dark = dict(material="robot_dark")
    return [
        [dict(type="cylinder", fromto=np.r_[np.zeros(3), 0.02 * up], size=[2.5 * radius], **dark),
         dict(type="capsule", fromto=np.r_[np.zeros(3), col], size=[radius], **mat),
         dict(type="capsule", fromto=np.r_[col, p0], size=[radius], **mat)],
        [dict(type="capsule", fromto=np.r_[p0, p1], size=[radius], **mat),
         dict(type="cylinder", fromto=np.r_[p0 + [0, 0, 1.3 * radius], p0 - [0, 0, 1.3 * radius]],
              size=[1.2 * radius], **dark)],
        [dict(type="cylinder", fromto=np.r_[p1 + [0, 0, 1.3 * radius], p1 - [0, 0, 1.3 * radius]],
              size=[1.2 * radius], **dark)],
        [dict(type="capsule", fromto=np.r_[p1, p2], size=[0.85 * radius], **mat)],
        [dict(type="cylinder", fromto=np.r_[p2 + [0, 0, 1.1 * radius], p2 - [0, 0, 1.1 * radius]],
              size=[radius], **dark),
         dict(type="capsule", fromto=np.r_[p2, p2 + 0.55 * (pt - p2)], size=[0.7 * radius], **mat)],
    ]


def arm5_tool_geoms(arm, radius=0.018):
    """Two fixed fingers in the gripper plane (tool frame: z = approach, y = wrist axis)."""
    L = 0.45 * arm.d3
    w = 1.6 * radius
    return [dict(type="box", pos=[0.0, s * w, -L / 2], size=[0.006, 0.004, L / 2], material="robot_dark")
            for s in (-1.0, 1.0)] + [dict(type="box", pos=[0.0, 0.0, -L], size=[0.008, w + 0.004, 0.005],
                                          material="robot_dark")]


def pan_tilt_link_geoms(head, baseline):
    """Geoms of the head's pan and tilt bodies (head base coordinates, home pose)."""
    h, d2 = head.h, head.d2
    p1 = np.array([0.0, h, 0.0])
    p2 = np.array([0.0, h + d2, 0.0])
    half = 0.5 * baseline + 0.02
    return [
        [dict(type="cylinder", fromto=[0, 0, 0, 0, 0.02, 0], size=[0.06], material="robot_dark"),
         dict(type="capsule", fromto=np.r_[[0, 0, 0], p1 - [0, 0.02, 0]], size=[0.015], material="robot")],
        # the cameras' bar sits behind the optical centres (z < 0 at home), clear of the view
        [dict(type="cylinder", fromto=np.r_[p1 + [half * 0.4, 0, 0], p1 - [half * 0.4, 0, 0]], size=[0.014],
              material="robot_dark"),
         dict(type="box", pos=p2 - [0, 0, 0.03], size=[half, 0.012, 0.012], material="robot"),
         dict(type="box", pos=(p1 + p2) / 2 - [0, 0, 0.03], size=[0.008, d2 / 2, 0.008], material="robot")],
    ]


def pan_tilt_tool_geoms(baseline):
    """Camera housings behind the two optical centres (camera frame: z forward, x right)."""
    return [dict(type="box", pos=[s * baseline / 2, 0.0, -0.016], size=[0.014, 0.014, 0.012],
                 material="camera_body") for s in (-1.0, 1.0)]


def head_cameras(tool, camera, baseline, prefix):
    """The two MuJoCo cameras at -/+ baseline/2 along the head camera frame's x (left, right)."""
    names = []
    for side, s in (("left", -1.0), ("right", 1.0)):
        n = f"{prefix}{side}"
        element(tool, "camera", name=n, pos=[s * baseline / 2, 0.0, 0.0], quat=MJ_CAMERA_IN_CV_FRAME_QUAT,
            **mjcf_camera_attributes(camera))
        names.append(n)
    return names
