"""The grasp loop on stereo images (section 10, Figs. 29-32).

At every step: render both cameras -> find the box's corners and the gripper's markers in
each image -> triangulate -> the grasping circle (155-158) from the corners, the gripper
circle (159-161) from the markers -> the error motor (162-169) and the control step
(170-172) of :class:`cgakin.manipulation.GraspController` -> the arm's IK -> joint rates
that reach the new joints in one period -> the simulator moves the arm -> render again.

What the loop knows and what it sees:

* known: the rig (``sim.rig()``), the arm model and its placement ``world_from_arm`` in
  the head frame (hand-eye calibration), the joint encoders ``sim.q_arm``, the box's size
  and a coarse prior of its pose (an object model), the marker layout on the gripper;
* seen: the corners and the markers, found in each image near where the prior (box) and
  the encoders (markers) predict them (a gated search, ``gate_px``); the circles and the
  error motor are built from the triangulated points alone.

A marker not found in one image, or a corner of the object never yet found, is the status
``"lost"`` of the step, naming the feature and the image; the arm is then held.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import manipulation as mp
from .. import vision
from .grasp_sim import MARKERS_IN_TOOL, box_corners

__all__ = ["GRASP_CORNERS", "grasp_corner_indices", "find_features", "marker_centroids", "fit_rigid",
           "GraspMeasurement", "measure", "GraspLoopStep", "GraspLoop"]

#: the corners used, as indices into box_corners(): x1 the base corner nearest the left
#: camera, x2 and x3 its neighbours on the base, x4 the top corner above x2 (a silhouette
#: corner, so it is found whatever the shading); chosen from the prior pose by
#: :func:`grasp_corner_indices`
GRASP_CORNERS = ("x1", "x2", "x3", "x4")


def grasp_corner_indices(T_box, half, eye) -> np.ndarray:
    """Indices (4,) into box_corners(T_box, half) of x1, x2, x3 (base) and x4 (top above x2),
    x1 being the base corner nearest the point `eye` (the left camera's centre)."""
    C = box_corners(T_box, half)
    base = [i for i in range(8) if (i // 2) % 2 == 0]  # sy = -1 (index = 4 ix + 2 iy + iz)
    i1 = min(base, key=lambda i: np.linalg.norm(C[i] - eye))
    i2, i3 = i1 ^ 4, i1 ^ 1  # flip x, flip z
    return np.array([i1, i2, i3, i2 | 2])


def find_features(corners, predicted, gate_px):
    """For each predicted pixel (k,2): the detected corner (N,2) nearest it within gate_px, else
    NaN.  Returns (uv (k,2), found (k,) bool)."""
    predicted = np.asarray(predicted, float)
    uv = np.full_like(predicted, np.nan)
    found = np.zeros(len(predicted), bool)
    if len(corners):
        d = np.linalg.norm(corners[None, :, :] - predicted[:, None, :], axis=2)
        j = d.argmin(axis=1)
        found = d[np.arange(len(predicted)), j] <= gate_px
        uv[found] = corners[j[found]]
    return uv, found


def marker_centroids(image, predicted, window_px, level):
    """Intensity-weighted centroids of the pixels brighter than `level` in a square window of
    half size window_px about each predicted pixel (k,2).  Returns (uv (k,2), found (k,))."""
    img = np.asarray(image, float)
    H, W = img.shape
    uv = np.full((len(predicted), 2), np.nan)
    found = np.zeros(len(predicted), bool)
    for k, (u, v) in enumerate(np.asarray(predicted, float)):
        if not (np.isfinite(u) and np.isfinite(v)):
            continue
        u0, u1 = max(int(u - window_px), 0), min(int(u + window_px) + 1, W)
        v0, v1 = max(int(v - window_px), 0), min(int(v + window_px) + 1, H)
        if u0 >= u1 or v0 >= v1:
            continue
        w = img[v0:v1, u0:u1] - level
        w[w < 0] = 0.0
        s = w.sum()
        if s > 0:
            vv, uu = np.mgrid[v0:v1, u0:u1]
            uv[k] = [(w * uu).sum() / s, (w * vv).sum() / s]
            found[k] = True
    return uv, found


def fit_rigid(local, world) -> np.ndarray:
    """The pose T (4,4) minimising sum |T local_i - world_i|^2 (Kabsch, det +1)."""
    a, b = np.asarray(local, float), np.asarray(world, float)
    ca, cb = a.mean(0), b.mean(0)
    U, _, Vt = np.linalg.svd((a - ca).T @ (b - cb))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, cb - R @ ca
    return T


@dataclass
class GraspMeasurement:
    """What one stereo pair gave: ``status`` ("ok" or "lost"), ``missing`` [(feature, image)]
    (an image name, or "triangulation" for rays that do not meet in front of the rig), the
    corners ``x`` (4,3) and the markers (3,3) in the ARM's frame (NaN where not found), the
    gripper pose (4,4) fitted to the markers (arm frame), and the pixels found (left, right)."""

    status: str
    missing: list
    x: np.ndarray
    markers: np.ndarray
    gripper: np.ndarray
    uv_corners: tuple
    uv_markers: tuple

    @property
    def corners_found(self) -> bool:
        return bool(np.all(np.isfinite(self.x)))

    @property
    def markers_found(self) -> bool:
        return bool(np.all(np.isfinite(self.markers)))


def _triangulated(rig, uv, T, names, missing):
    if any(n in names for n, _ in missing):
        return np.full((len(names), 3), np.nan)
    X, _, st = mp.triangulate_targets(rig, uv[0], uv[1], T)
    bad = np.flatnonzero(st != 0)
    missing += [(names[i], "triangulation") for i in bad]
    return np.full_like(X, np.nan) if len(bad) else X


def _corners_near(img, pred, roi_px, max_corners):
    """Shi-Tomasi corners in the bounding box of the predicted pixels grown by roi_px (the
    search window of a tracker: a twentieth of the image here), in image pixels."""
    H, W = img.shape
    p = pred[np.all(np.isfinite(pred), axis=1)]
    if not len(p):
        return np.zeros((0, 2))
    u0, v0 = np.maximum(np.floor(p.min(0) - roi_px).astype(int), 0)
    u1, v1 = np.minimum(np.ceil(p.max(0) + roi_px).astype(int) + 1, [W, H])
    if u1 - u0 < 8 or v1 - v0 < 8:
        return np.zeros((0, 2))
    det = vision.detect_corners(np.ascontiguousarray(img[v0:v1, u0:u1]), max_corners=max_corners, quality=0.01,
                                min_distance=3)
    return np.asarray(det, float).reshape(-1, 2) + [u0, v0]


def measure(left, right, rig, T_head_arm_inv, T_box_prior, half, corner_idx, marker_pred, *, gate_px=6.0,
            window_px=5.0, level=200.0, max_corners=300, roi_px=20.0, markers_in_tool=None) -> GraspMeasurement:
    """Corners near the prior's projections (searched within roi_px of them) and markers near
    the predicted ones (head frame, (3,3)), in both images; triangulated and mapped to the
    arm's frame by T_head_arm_inv (the arm's base from the head frame, (4,4))."""
    Xc = box_corners(T_box_prior, half)[corner_idx]
    names_m = tuple(f"marker{i}" for i in range(3))
    missing, uvc, uvm = [], [], []
    for name, img, cam in (("left", left, rig.left), ("right", right, rig.right)):
        pc = cam.project(Xc)
        det = _corners_near(img, pc, roi_px, max_corners)
        uv, ok = find_features(det, pc, gate_px)
        missing += [(GRASP_CORNERS[i], name) for i in np.flatnonzero(~ok)]
        um, okm = marker_centroids(img, cam.project(np.asarray(marker_pred, float)), window_px, level)
        missing += [(names_m[i], name) for i in np.flatnonzero(~okm)]
        uvc.append(uv)
        uvm.append(um)
    x = _triangulated(rig, uvc, T_head_arm_inv, GRASP_CORNERS, missing)
    m = _triangulated(rig, uvm, T_head_arm_inv, names_m, missing)
    layout = MARKERS_IN_TOOL if markers_in_tool is None else markers_in_tool
    G = fit_rigid(layout, m) if np.all(np.isfinite(m)) else np.full((4, 4), np.nan)
    return GraspMeasurement("lost" if missing else "ok", missing, x, m, G, tuple(uvc), tuple(uvm))


@dataclass
class GraspLoopStep:
    """One period: the ``measurement``, the controller's ``step`` (None when lost), the
    ``status`` ("moving", "converged", "unreachable", "lost"), the measured errors
    ``distance`` (m) and ``angle`` (rad) between the circles, the errors against the
    simulator's truth ``true_distance``, ``true_angle``, and the joints ``q`` before it."""

    status: str
    measurement: GraspMeasurement
    step: object
    distance: float
    angle: float
    true_distance: float
    true_angle: float
    q: np.ndarray
    z_t: object = None
    z_h: object = None
    object_held: bool = False  # corners hidden or crowded by the gripper: the object's estimate was used
    left: np.ndarray = None  # the left image, when the loop keeps them (keep_images)


@dataclass
class GraspLoop:
    """The closed grasp loop on a simulator with an arm (:class:`cgakin.sim.GraspSim` or
    ``cgakin.sim_mujoco.MujocoSim``): see the module docstring.

    world_from_arm (4,4) the arm's base in the head frame; box_half (m) and box_prior (4,4)
    the object model; rho (m) the circles' radius; dt (s) the control period; the
    controller's gains in ``gains`` (defaults: :attr:`DEFAULT_GAINS`).  hold_object: the
    object is still, so its estimate is the mean of its clean measurements (all four corners
    found, no gripper marker within clear_px of a corner in either image); a step whose
    corners are hidden or crowded by the gripper uses that mean (``object_held``).  Before
    any clean measurement, and whenever a marker is not found, the step is "lost" and the
    arm is held."""

    sim: object
    arm: object
    world_from_arm: np.ndarray
    box_half: float
    box_prior: np.ndarray
    rho: float = 0.03
    dt: float = 0.1
    gate_px: float = 6.0
    gains: dict = field(default_factory=dict)
    hold_object: bool = True
    keep_images: bool = False
    clear_px: float = 15.0
    markers_in_tool: np.ndarray = None  # the marker layout (3,3) in the tool frame; default MARKERS_IN_TOOL

    #: vision-level tolerances: 1.5 mm and 0.02 rad on the measured circles (the tests bound
    #: the truth separately); gains 0.5 as the geometric loop, the step capped at 4 cm
    DEFAULT_GAINS = {"tol_distance_rel": 0.0015 / 0.43, "tol_angle": 0.02, "max_translation_step_rel": 0.04 / 0.43}

    def __post_init__(self):
        g = dict(self.DEFAULT_GAINS)
        g.update(self.gains)
        self.controller = mp.GraspController(self.arm, **g)
        self.T_arm_head = np.linalg.inv(np.asarray(self.world_from_arm, float))
        self._corner_idx = None
        self._x_sum, self._x_n = None, 0
        if self.markers_in_tool is None:
            self.markers_in_tool = MARKERS_IN_TOOL

    def _clear_of_gripper(self, rig, marker_pred):
        """No marker predicted within clear_px of a corner's prior projection (both images):
        a corner next to the gripper may be hidden or pulled by it."""
        Xc = box_corners(self.box_prior, self.box_half)[self._corner_idx]
        for cam in (rig.left, rig.right):
            d = np.linalg.norm(cam.project(Xc)[:, None] - cam.project(marker_pred)[None], axis=2)
            if d.min() < self.clear_px:
                return False
        return True

    def _truth_errors(self, tr):
        """Centre distance and axis angle of the true gripper circle against the true grasping
        circle (from the simulator's box corners and gripper pose, arm frame)."""
        T = self.T_arm_head
        C = tr["box_corners"][self._corner_idx] @ T[:3, :3].T + T[:3, 3]
        g = mp.grasping_circle(C).target
        G = T @ tr["gripper"]
        d = float(np.linalg.norm(G[:3, 3] - g.center))
        a = float(np.arccos(np.clip(G[:3, 2] @ g.normal, -1.0, 1.0)))
        return d, a

    def iterate(self) -> GraspLoopStep:
        """One pass of the loop (section 10): render, detect and triangulate, step, move the arm."""
        sim, rig = self.sim, self.sim.rig()
        if self._corner_idx is None:
            self._corner_idx = grasp_corner_indices(self.box_prior, self.box_half, rig.left.center)
        q = np.asarray(sim.q_arm, float)
        G_pred = self.world_from_arm @ self.arm.fk(q)  # where the encoders say the markers are
        marker_pred = self.markers_in_tool @ G_pred[:3, :3].T + G_pred[:3, 3]
        left, right = sim.render()
        meas = measure(left, right, rig, self.T_arm_head, self.box_prior, self.box_half, self._corner_idx,
                       marker_pred, gate_px=self.gate_px, markers_in_tool=self.markers_in_tool)
        td, ta = self._truth_errors(sim.truth())
        x, held = meas.x, False
        clean = meas.corners_found and self._clear_of_gripper(rig, marker_pred)
        if clean:  # the object is still: average its clean measurements
            self._x_sum = x + (self._x_sum if self._x_n else 0.0)
            self._x_n += 1
        if self.hold_object and self._x_n:
            x, held = self._x_sum / self._x_n, not clean
        elif not clean:
            x = np.full((4, 3), np.nan)
        if not meas.markers_found or not np.all(np.isfinite(x)):
            sim.step(np.zeros(2), self.dt, arm_rates=np.zeros(5))
            return GraspLoopStep("lost", meas, None, np.nan, np.nan, td, ta, q, object_held=held,
                                 left=left if self.keep_images else None)
        z_t = mp.grasping_circle(x).z_t
        G = meas.gripper
        p, x, y = G[:3, 3], G[:3, 0], G[:3, 1]
        z_h = mp.gripper_circle(p, p + self.rho * x, p + self.rho * y, self.rho).z_h
        s = self.controller.step(z_h, z_t, q)
        rates = np.zeros(5)
        if s.status == "moving":
            rates = (s.q - q) / self.dt  # reach the new joints in one period
        sim.step(np.zeros(2), self.dt, arm_rates=rates)
        return GraspLoopStep(s.status, meas, s, s.error.distance, s.error.angle, td, ta, q, z_t, z_h, held,
                             left if self.keep_images else None)

    def run(self, max_steps=40, settle=2) -> list:
        """Iterate until `settle` consecutive "converged" steps, an "unreachable" or "lost"
        step, or max_steps.  Returns the list of GraspLoopStep."""
        out, ok = [], 0
        for _ in range(int(max_steps)):
            s = self.iterate()
            out.append(s)
            if s.status in ("lost", "unreachable"):
                break
            ok = ok + 1 if s.status == "converged" else 0
            if ok >= settle:
                break
        return out
