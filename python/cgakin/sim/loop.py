"""The closed loop of section 9.5-9.6 on a :class:`~cgakin.sim.Simulator`.

Each step runs the real pipeline, seeing only the images and the rig:

1. render both images from the head's current pose (``sim.render()``);
2. the centroid tracker on each image (:class:`cgakin.vision.CentroidTracker`);
3. triangulate the two centroids by the back-projected lines (153)-(154),
   ``sim.rig().triangulate`` (midpoint of the common perpendicular);
4. the controller's step on (state, measurement, dt);
5. move the head: ``sim.step(rates, dt)``.

The moving background.  Section 9.5 differences each frame against the mean
of the last N frames and resets N to 0 when the camera moves.  On a head that
moves at every step that never sees a still target: the first frame after a
reset is background, and a target that does not move against the camera
leaves no difference (the loop holds, status ``no_target``, for ever).  So
the default here is better than the paper's: the tracker's ``level``
background segments the bright target by intensity in every frame, with no
memory, which does not care whether the head moves (``TRACKER_LEVEL``).
``tracker=TRACKER_PAPER`` runs the paper's running mean with a reset on
every motion of the head, for comparison.

Options: pixel noise (Gaussian, px, added to both centroids: the rough
measurements of section 9.6), dropped frames (random with ``drop_rate`` or
at given steps: the measurement is lost, the controller holds).  The
:class:`History` records every step for tests and experiments.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import vision
from .base import Simulator, check_dt

__all__ = ["ClosedLoop", "History", "Measurement", "TRACKER_LEVEL", "TRACKER_PAPER", "desired_pixels"]

#: The loop's default tracker: the bright ball segmented by intensity (grey >
#: 170 + 25), mask-weighted centroid (cgakin/vision/centroid_tracker.hpp).
TRACKER_LEVEL = {"background": "level", "level": 170.0, "threshold": 25.0, "min_mass": 300.0, "weighting": "mask"}
#: Section 9.5 as printed: the mean of the last 10 frames, reset when the head moves.
TRACKER_PAPER = {"background": "mean", "n": 10, "threshold": 25.0, "min_mass": 300.0, "weighting": "mask"}


@dataclasses.dataclass
class Measurement:
    """What the vision pipeline made of one stereo pair."""

    found: bool          #: both centroids found, triangulated in front of both cameras
    uv_left: np.ndarray  #: (2,) measured centroid (with the pixel noise), NaN if none
    uv_right: np.ndarray
    point: np.ndarray    #: (3,) triangulated target (world, m), NaN if none
    gap: float = math.nan  #: length of the common perpendicular of the rays (m)
    dropped: bool = False  #: the frame was dropped (no measurement by design)

    @property
    def target(self):
        """The point for a controller, or None (no target)."""
        return self.point if self.found else None


def desired_pixels(head, q, point) -> tuple[np.ndarray, np.ndarray]:
    """Where `point` would appear in each image if the head fixated it: the
    projections of the point of the optical axis at the point's depth along it
    (the fixation point x'_p of eq 128 at that depth).  The pixel error of a
    fixation is the distance of the true projections from these."""
    q = np.asarray(q, float)
    p2 = np.asarray(head.fixation_point(q, 0.0), float)
    z = np.asarray(head.fixation_point(q, 1.0), float) - p2
    depth = float((np.asarray(point, float) - p2) @ z)
    f = np.asarray(head.fixation_point(q, depth), float)
    rig = head.rig(q)
    return rig.left.project(f[None])[0], rig.right.project(f[None])[0]


@dataclasses.dataclass
class History:
    """Per-step record of a run (arrays of N steps; NaN where not defined)."""

    t: np.ndarray            #: (N,) time at the images (s)
    q: np.ndarray            #: (N,2) joint state at the images
    depth: np.ndarray        #: (N,) the controller's depth state (3-DOF law) or the measured depth used
    rates: np.ndarray        #: (N,2) joint rates commanded
    status: list             #: (N,) controller status strings
    found: np.ndarray        #: (N,) bool, a measurement reached the controller
    measured: np.ndarray     #: (N,3) triangulated target
    target: np.ndarray       #: (N,3) true target
    fixation: np.ndarray     #: (N,3) the head's focus of attention: x'_p at `depth`
    uv_measured: np.ndarray  #: (N,2,2) measured centroids [left, right]
    uv_true: np.ndarray      #: (N,2,2) true projections of the target
    uv_desired: np.ndarray   #: (N,2,2) where a fixated target would project (desired_pixels)
    visible: np.ndarray      #: (N,2) bool, target in front of and inside each image
    frames: dict             #: step -> (left, right, Measurement) for the steps in keep_frames

    @property
    def pixel_error(self) -> np.ndarray:
        """(N,2) true pixel error of the fixation in [left, right] (px)."""
        return np.linalg.norm(self.uv_true - self.uv_desired, axis=2)

    @property
    def steps(self) -> int:
        """N, the number of steps recorded."""
        return len(self.t)


class ClosedLoop:
    """Runs `controller` on `sim` through the vision pipeline.

    controller: a :class:`cgakin.control.PanTiltController` (the 2-DOF law
    on q = (pan, tilt), or the 3-DOF law with the virtual depth joint when
    ``dof=3``: the loop carries the depth state, starting at ``depth0``, by
    default the depth of the first measurement along the optical axis) or a
    :class:`cgakin.control.IbvsController` (fed the measured pixels and the
    triangulated depth).  tracker: CentroidTracker options (dict;
    ``TRACKER_LEVEL`` default, ``TRACKER_PAPER`` the paper's); with the
    running mean (``background="mean"``) the trackers are reset whenever
    the head moved (section 9.5).  dt: the control period (s); pixel_noise
    (px, Gaussian, on both centroids), drop_rate (probability of losing a
    frame), drop_steps (steps whose frame is lost), seed (of the noise and
    drops); keep_frames: steps whose images are kept in History.frames;
    coast: on a lost measurement keep the last rates (pan, tilt and the
    depth rate) for up to `coast` steps -- a constant-velocity prediction of
    the target over a dropped frame, status ``"coasting"`` -- then hold as
    the controller does (zero rates, ``"no_target"``); default 0: hold at once.
    """

    def __init__(self, sim: Simulator, controller, *, dt=0.04, dof=2, depth0=None, tracker=None, pixel_noise=0.0,
                 drop_rate=0.0, drop_steps=(), seed=0, keep_frames=(), coast=0):
        if not isinstance(sim, Simulator):
            raise ValueError(f"sim: expected a cgakin.sim.Simulator, got {type(sim).__name__}")
        self.sim, self.controller = sim, controller
        self.dt = check_dt(dt)
        if dof not in (2, 3):
            raise ValueError(f"dof: expected 2 (pan, tilt) or 3 (with the virtual depth joint), got {dof}")
        self.dof = dof
        self.ibvs = type(controller).__name__.startswith("Ibvs")
        if self.ibvs and dof != 2:
            raise ValueError("dof: the IBVS law drives (pan, tilt) only; use dof=2")
        self.depth0 = math.nan if depth0 is None else float(depth0)
        self.tracker_options = dict(TRACKER_LEVEL if tracker is None else tracker)
        self.reset_on_motion = self.tracker_options.get("background", "mean") == "mean"
        if not (pixel_noise >= 0 and 0 <= drop_rate <= 1):
            raise ValueError(f"pixel_noise must be >= 0 and drop_rate in [0, 1], got {pixel_noise}, {drop_rate}")
        self.pixel_noise, self.drop_rate = float(pixel_noise), float(drop_rate)
        self.drop_steps = set(int(k) for k in drop_steps)
        self.seed = seed
        self.keep_frames = set(int(k) for k in keep_frames)
        self.coast = int(coast)
        if self.coast < 0:
            raise ValueError(f"coast: expected a number of steps >= 0, got {coast}")

    # -- one step -----------------------------------------------------------
    def measure(self, left, right, rig, trackers, rng, k) -> Measurement:
        """Steps 2-3: the centroids and their triangulation."""
        cl, cr = trackers[0].update(left), trackers[1].update(right)
        nan2, nan3 = np.full(2, np.nan), np.full(3, np.nan)
        dropped = k in self.drop_steps or (self.drop_rate > 0 and rng.random() < self.drop_rate)
        if dropped or not (cl and cr):
            return Measurement(False, nan2, nan2.copy(), nan3, dropped=dropped)
        uvl, uvr = np.array([cl.u, cl.v]), np.array([cr.u, cr.v])
        if self.pixel_noise > 0:
            uvl = uvl + rng.normal(0.0, self.pixel_noise, 2)
            uvr = uvr + rng.normal(0.0, self.pixel_noise, 2)
        res = rig.triangulate(uvl[None], uvr[None])
        ok = int(np.asarray(res.status).ravel()[0]) == vision.OK
        return Measurement(ok, uvl, uvr, np.asarray(res.points, float).reshape(3) if ok else nan3,
                           float(np.asarray(res.gap).ravel()[0]))

    def _axis_depth(self, q, point) -> float:
        """Depth of a point along the optical axis at q (its camera z)."""
        p2 = np.asarray(self.sim.head.fixation_point(q, 0.0))
        z = np.asarray(self.sim.head.fixation_point(q, 1.0)) - p2
        return float((np.asarray(point) - p2) @ z)

    def _control(self, q, depth, m: Measurement):
        """Step 4: (rates (2,), depth rate, status, the depth of the focus of attention)."""
        c = self.controller
        if self.ibvs:
            if m.found:
                depth = self._axis_depth(q, m.point)
            if not math.isfinite(depth):
                depth = 1.0  # unused: IBVS holds without a measurement
            r = c.step(q, m.uv_left if m.found else None, m.uv_right if m.found else None, depth=depth, dt=self.dt)
            return np.asarray(r.rates, float)[:2], 0.0, str(r.status), depth
        if self.dof == 3:
            if not math.isfinite(depth):
                if not m.found:  # no depth state yet: hold until the first measurement
                    return np.zeros(2), 0.0, "no_target", depth
                depth = self._axis_depth(q, m.point)
            r = c.step(np.array([q[0], q[1], depth]), m.target, self.dt)
            rates = np.asarray(r.rates, float)
            return rates[:2], float(rates[2]), str(r.status), depth
        r = c.step(q, m.target, self.dt)
        if m.found:
            depth = self._axis_depth(q, m.point)
        return np.asarray(r.rates, float)[:2], 0.0, str(r.status), depth

    # -- a run ----------------------------------------------------------------
    def run(self, steps: int, q0=None, t0: float = 0.0) -> History:
        """Reset the sim to (q0, t0) and run `steps` control steps."""
        steps = int(steps)
        if steps < 1:
            raise ValueError(f"steps: expected >= 1, got {steps}")
        sim, head = self.sim, self.sim.head
        sim.reset(q0, t0)
        rng = np.random.default_rng(self.seed)
        trackers = [vision.CentroidTracker(**self.tracker_options) for _ in range(2)]
        N = steps
        h = History(t=np.zeros(N), q=np.zeros((N, 2)), depth=np.full(N, np.nan), rates=np.zeros((N, 2)),
                    status=[], found=np.zeros(N, bool), measured=np.full((N, 3), np.nan),
                    target=np.zeros((N, 3)), fixation=np.full((N, 3), np.nan),
                    uv_measured=np.full((N, 2, 2), np.nan), uv_true=np.full((N, 2, 2), np.nan),
                    uv_desired=np.full((N, 2, 2), np.nan), visible=np.zeros((N, 2), bool), frames={})
        depth = self.depth0
        last, lost = (np.zeros(2), 0.0), 0
        for k in range(N):
            q = sim.q_head
            left, right = sim.render()                                   # 1.
            rig = sim.rig()
            m = self.measure(left, right, rig, trackers, rng, k)         # 2.-3.
            rates, depth_rate, status, depth_used = self._control(q, depth, m)   # 4.
            if status == "no_target" and lost < self.coast and k > 0 and h.found[k - 1 - lost]:
                rates, depth_rate, status = last[0], last[1], "coasting"
                lost += 1
            elif status != "no_target":
                last, lost = (rates, depth_rate), 0
            tr = sim.truth()
            h.t[k], h.q[k], h.rates[k], h.found[k] = sim.t, q, rates, m.found
            h.status.append(status)
            h.measured[k] = m.point
            h.target[k] = tr["target"]
            h.uv_measured[k] = (m.uv_left, m.uv_right)
            h.uv_true[k] = (tr["uv_left"], tr["uv_right"])
            h.uv_desired[k] = desired_pixels(head, q, tr["target"])
            h.visible[k] = tr["visible"]
            h.depth[k] = depth_used
            if math.isfinite(depth_used):
                h.fixation[k] = head.fixation_point(q, depth_used)
            if k in self.keep_frames:
                h.frames[k] = (left, right, m)
            sim.step(rates, self.dt)                                     # 5.
            depth = depth_used + depth_rate * self.dt if self.dof == 3 else depth_used
            if self.reset_on_motion and np.any(sim.q_head != q):
                for t in trackers:  # section 9.5: the background changed
                    t.reset()
        return h
