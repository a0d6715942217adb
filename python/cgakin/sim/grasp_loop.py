"""The grasp loop on stereo images (section 10, Figs. 29-32).

At every step: render both cameras -> find the box's corners and the gripper's markers in
each image -> triangulate -> the grasping circle (155-158) from the corners, the gripper
circle (159-161) from the markers -> the error motor (162-169) and the control step
(170-172) of :class:`cgakin.manipulation.GraspController` -> the arm's IK -> joint rates
that reach the new joints in one period -> the simulator moves the arm -> render again.

The iteration from the two images to the joint command is C++
(``cgakin/control/grasp_loop.hpp``, bound as ``cgakin._core.manipulation.GraspLoopCore``,
GIL released); this module fetches the images from the simulator, calls it, applies the
joint rates and records the step with the simulator's truth.

What the loop knows and what it sees:

* known: the rig (``sim.rig()``), the arm model and its placement ``world_from_arm`` in
  the head frame (hand-eye calibration), the joint encoders ``sim.q_arm``, the box's size
  and a coarse prior of its pose (an object model), the marker layout on the gripper;
* seen: the corners and the markers, found in each image near where the prior (box) and
  the encoders (markers) predict them (a gated search, ``gate_px``); the circles and the
  error motor are built from the triangulated points alone.

A marker not found in one image, or a corner of the object never yet found, is the status
``"lost"`` of the step, naming the feature and the image; the arm is then held.  Corners
found by the detector count only if they pass three checks (``GraspMeasurement.corners``,
``.reason``): an absolute minimum corner strength, rays that meet (the triangulation gap in
pixels) and a rigid fit to the box model (the residual against a tolerance of model_px pixels
of disparity at the corners' depth); corners that fail are lost, never averaged into the held
object (``cgakin/control/grasp_measurement.hpp``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import manipulation as mp
from .._core import manipulation as _m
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
    x1 being the base corner nearest the point `eye` (the left camera's centre).  The loop's
    own choice (C++)."""
    return _m.grasp_corner_indices(np.asarray(T_box, float), float(half), np.asarray(eye, float))


def find_features(corners, predicted, gate_px):
    """For each predicted pixel (k,2): the detected corner (N,2) nearest it within gate_px, else
    NaN.  Returns (uv (k,2), found (k,) bool).  (numpy; the loop's C++ gate does the same.)"""
    predicted = np.asarray(predicted, float)
    corners = np.asarray(corners, float).reshape(-1, 2)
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
    half size window_px about each predicted pixel (k,2) of the grey uint8 `image`.  Returns
    (uv (k,2), found (k,)).  The loop's own (C++) centroid."""
    p = np.asarray(predicted, float).reshape(-1, 2)
    return _m.marker_centroids(np.ascontiguousarray(image), p, float(window_px), float(level))


def fit_rigid(local, world) -> np.ndarray:
    """The pose T (4,4) minimising sum |T local_i - world_i|^2 (Kabsch, det +1; numpy, the
    loop's C++ fit does the same)."""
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
    (an image name, "triangulation" for rays that do not meet in front of the rig or miss
    each other by more than max_ray_gap_px, or "geometry" for corners that do not fit the box
    model or give no circle), the corners ``x`` (4,3) and the markers (3,3) in the ARM's frame
    (NaN where not found), the gripper pose (4,4) fitted to the markers (arm frame), and the
    pixels found (left, right).  ``corners``: the corners' verdict ("found", "not_found",
    "not_in_front", "rays_apart", "off_model"), ``reason`` the same in words with its numbers
    ("" when found); ``ray_gap_px`` the corners' largest ray gap (px) and its bound,
    ``model_residual`` the largest residual of the rigid fit to the box model (model units)
    and its tolerance (NaN where the check was not reached)."""

    status: str
    missing: list
    x: np.ndarray
    markers: np.ndarray
    gripper: np.ndarray
    uv_corners: tuple
    uv_markers: tuple
    corners: str = "found"
    reason: str = ""
    ray_gap_px: float = float("nan")
    max_ray_gap_px: float = float("nan")
    model_residual: float = float("nan")
    model_tolerance: float = float("nan")

    @property
    def corners_found(self) -> bool:
        """All four corners found and triangulated."""
        return bool(np.all(np.isfinite(self.x)))

    @property
    def markers_found(self) -> bool:
        """All three markers found and triangulated."""
        return bool(np.all(np.isfinite(self.markers)))


def measure(left, right, rig, T_head_arm_inv, T_box_prior, half, corner_idx, marker_pred, *, gate_px=6.0,
            window_px=5.0, level=200.0, max_corners=300, roi_px=20.0, markers_in_tool=None,
            **checks) -> GraspMeasurement:
    """Corners near the prior's projections (searched within roi_px of them) and markers near
    the predicted ones (head frame, (3,3)), in both images; triangulated and mapped to the
    arm's frame by T_head_arm_inv (the arm's base from the head frame, (4,4)); the corners
    checked against the box model (``checks``: min_corner_strength, max_ray_gap_px,
    model_px; defaults those of the C++ options).  The loop's own (C++) measurement."""
    Xc = box_corners(T_box_prior, half)[np.asarray(corner_idx)]
    layout = MARKERS_IN_TOOL if markers_in_tool is None else markers_in_tool
    d = _m.grasp_measure(np.ascontiguousarray(left), np.ascontiguousarray(right), rig,
                         np.asarray(T_head_arm_inv, float), Xc, np.asarray(marker_pred, float),
                         np.asarray(layout, float), float(gate_px), float(window_px), float(level), int(max_corners),
                         float(roi_px), **{k: float(v) for k, v in checks.items()})
    return GraspMeasurement(**d)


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
    found and passing the checks of the box model, ``checks``; no gripper marker within
    clear_px of a corner in either image); a step whose corners are hidden, rejected or
    crowded by the gripper uses that mean (``object_held``).  Before
    any clean measurement, and whenever a marker is not found, the step is "lost" and the
    arm is held.  Each iteration from the two images to the joint rates is one call of the
    C++ loop (``cgakin._core.manipulation.GraspLoopCore``, ``cgakin/control/grasp_loop.hpp``)
    built from these fields when the loop is made."""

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
    #: the corners' checks (GraspImageOptions): min_corner_strength ((grey level/px)^2),
    #: max_ray_gap_px, model_px; absent keys keep the C++ defaults
    checks: dict = field(default_factory=dict)

    #: vision-level tolerances: 1.5 mm and 0.02 rad on the measured circles (the tests bound
    #: the truth separately); gains 0.5 as the geometric loop, the step capped at 4 cm
    DEFAULT_GAINS = {"tol_distance_rel": 0.0015 / 0.43, "tol_angle": 0.02, "max_translation_step_rel": 0.04 / 0.43}

    def __post_init__(self):
        g = dict(self.DEFAULT_GAINS)
        g.update(self.gains)
        self.controller = mp.GraspController(self.arm, **g)
        self.T_arm_head = np.linalg.inv(np.asarray(self.world_from_arm, float))
        if self.markers_in_tool is None:
            self.markers_in_tool = MARKERS_IN_TOOL
        self._core = _m.GraspLoopCore(self.controller._core, np.asarray(self.world_from_arm, float), float(self.box_half),
                                      np.asarray(self.box_prior, float), np.asarray(self.markers_in_tool, float),
                                      rho=float(self.rho), dt=float(self.dt), gate_px=float(self.gate_px),
                                      clear_px=float(self.clear_px), hold_object=bool(self.hold_object),
                                      **{k: float(v) for k, v in self.checks.items()})

    @property
    def _corner_idx(self):
        """x1..x4 as indices into box_corners() (None before the first step)."""
        return self._core.corner_index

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
        """One pass of the loop (section 10): render, the C++ iteration (detect, triangulate,
        circles, control step, IK), move the arm by its joint rates."""
        sim = self.sim
        rig = sim.rig()
        q = np.asarray(sim.q_arm, float)
        left, right = sim.render()
        d = self._core.step(rig, np.ascontiguousarray(left), np.ascontiguousarray(right), q)
        td, ta = self._truth_errors(sim.truth())
        sim.step(np.zeros(2), self.dt, arm_rates=d["rates"])  # zero unless moving
        meas = GraspMeasurement(**d["measurement"])
        step = None if d["step"] is None else mp._step(d["step"])
        return GraspLoopStep(d["status"], meas, step, d["distance"], d["angle"], td, ta, q, d["z_t"], d["z_h"],
                             d["object_held"], left if self.keep_images else None)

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
