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

Acquisition.  Section 9.5 needs the target in both images.  The loop goes
further (:class:`cgakin.control.Acquisition`): with the target in one image it
turns towards it from that camera alone (phase ``acquiring``: the 3-DOF or
2-DOF law on the point of that camera's back-projected ray at the last
triangulated distance, or IBVS on that camera's rows at that depth); with the
target in neither it searches (``searching``: the spiral of
:class:`cgakin.control.SpiralSearch` from where the head is, within the joint
limits) until a camera finds it; the hand-over between phases fades the jump in
the rates out over ``handover_time``.

Options: pixel noise (Gaussian, px, added to the centroids: the rough
measurements of section 9.6), dropped frames (random with ``drop_rate`` or
at given steps: the measurement is lost, the controller holds).  The
:class:`History` records every step for tests and experiments.

Feed-forward (beyond the paper).  A proportional law lags a moving target by
omega / k.  With ``feedforward=True`` a constant-velocity Kalman filter
(:class:`cgakin.control.ConstantVelocityKalman`) runs on the triangulated target
at every step (a lost frame: predict only) and its velocity is fed forward,
``PanTiltController.step(..., target_velocity=)``: V = xdot_t - k e, no lag for
a target at constant velocity.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import control, vision
from .base import Simulator, check_dt

__all__ = ["ClosedLoop", "History", "Measurement", "TRACKER_LEVEL", "TRACKER_PAPER", "KALMAN_ACCEL",
           "KALMAN_MIN_PIXEL_NOISE", "desired_pixels", "default_kalman"]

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
    dropped: bool = False  #: the frame was dropped (no measurement by design, or no background yet)
    found_left: bool = False   #: a centroid in the left image
    found_right: bool = False  #: a centroid in the right image

    @property
    def target(self):
        """The point for a controller, or None (no target)."""
        return self.point if self.found else None


#: The default filter's expected target acceleration (head sizes |h| + d2 per s^2):
#: q = (KALMAN_ACCEL size)^2 dt, the spectral density of a white acceleration of
#: that standard deviation per control period.
KALMAN_ACCEL = 3.0

#: The centroid noise (px) assumed by the default filter when the loop adds none:
#: below the tracker's own error on rendered images (about 0.1 px RMS), so that the
#: noise-free filter follows the measurements closely (tracking index about 17 on
#: the scenarios of docs/control.md), which lags the least.
KALMAN_MIN_PIXEL_NOISE = 0.05


def default_kalman(head, q, depth: float, pixel_noise: float, dt: float) -> "control.ConstantVelocityKalman":
    """The feed-forward's default :class:`cgakin.control.ConstantVelocityKalman` of a
    target at ``depth`` along the optical axis of ``head`` at q (2,): per world
    axis i, the measurement std r_i^2 = s_lat^2 + (s_ax^2 - s_lat^2) z_i^2 (z the
    optical axis) with s_lat = sigma Z / f and s_ax = sqrt(2) sigma Z^2 / (f b), the
    triangulation's spread for ``sigma = max(pixel_noise, KALMAN_MIN_PIXEL_NOISE)`` px
    of centroid noise (f the focal length in px, b the baseline); the process noise
    q = (KALMAN_ACCEL (|h| + d2))^2 dt; the two-point start."""
    sigma = max(float(pixel_noise), KALMAN_MIN_PIXEL_NOISE)
    f, b, Z = float(head.camera.K[0, 0]), float(head.baseline), float(depth)
    if not (math.isfinite(Z) and Z > 0):
        raise ValueError(f"depth: expected a finite depth > 0, got {depth}")
    R, _ = head.head_frame(q)
    z = np.asarray(R, float)[:, 2]
    s_lat, s_ax = sigma * Z / f, math.sqrt(2.0) * sigma * Z * Z / (f * b)
    r = np.sqrt(s_lat ** 2 + (s_ax ** 2 - s_lat ** 2) * z ** 2)
    accel = KALMAN_ACCEL * float(head.size)
    return control.ConstantVelocityKalman(3, accel * accel * float(check_dt(dt)), r)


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
    phase: list              #: (N,) the loop's phase strings (cgakin.control.PHASES)
    found: np.ndarray        #: (N,) bool, a measurement reached the controller
    measured: np.ndarray     #: (N,3) triangulated target
    target: np.ndarray       #: (N,3) true target
    fixation: np.ndarray     #: (N,3) the head's focus of attention: x'_p at `depth`
    uv_measured: np.ndarray  #: (N,2,2) measured centroids [left, right]
    uv_true: np.ndarray      #: (N,2,2) true projections of the target
    uv_desired: np.ndarray   #: (N,2,2) where a fixated target would project (desired_pixels)
    visible: np.ndarray      #: (N,2) bool, target in front of and inside each image
    frames: dict             #: step -> (left, right, Measurement) for the steps in keep_frames
    velocity: np.ndarray = None  #: (N,3) the target velocity fed forward (length/s), NaN where none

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
    the head moved (section 9.5), and the first frame after a reset is no
    measurement.  dt: the control period (s); pixel_noise (px, Gaussian, on
    the centroids), drop_rate (probability of losing a frame), drop_steps
    (steps whose frame is lost), seed (of the noise and drops); keep_frames:
    steps whose images are kept in History.frames; coast: on a lost target
    keep the last rates (pan, tilt and the depth rate) for up to `coast` steps
    -- a constant-velocity prediction over a dropped frame, phase and status
    ``"coasting"``; default 0.  acquisition: a :class:`cgakin.control.Acquisition`
    (default ``Acquisition(sim.head, coast=coast)``: a target in one image is
    acquired, one in neither is searched for; see the module docstring), or
    False for the paper's loop (a target not triangulated holds: zero rates,
    status ``"no_target"``, phase ``"holding"``).

    feedforward: run a :class:`cgakin.control.ConstantVelocityKalman` on the
    triangulated target (world coordinates) and feed its velocity forward to the
    PanTiltController (``target_velocity``; not for IBVS) while tracking; recorded
    in ``History.velocity``.  kalman: the filter to use (3 dimensions; reset at the
    start of each run), or None for the default, built at the first measurement
    from the scenario's noise (:func:`default_kalman`): the measurement std r of
    each world axis from the triangulation of sigma = max(pixel_noise,
    ``KALMAN_MIN_PIXEL_NOISE`` = 0.05) px of centroid noise at the target's depth
    (sigma Z / f across the optical axis, sqrt(2) sigma Z^2 / (f b) along it), and
    the acceleration's spectral density q = (``KALMAN_ACCEL`` (|h| + d2))^2 dt,
    ``KALMAN_ACCEL`` = 3 head sizes per s^2 (length^2/s^3).
    """

    def __init__(self, sim: Simulator, controller, *, dt=0.04, dof=2, depth0=None, tracker=None, pixel_noise=0.0,
                 drop_rate=0.0, drop_steps=(), seed=0, keep_frames=(), coast=0, acquisition=None, feedforward=False,
                 kalman=None):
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
        self.acquisition = self._acquisition(acquisition)
        self.feedforward = bool(feedforward)
        if self.feedforward and self.ibvs:
            raise ValueError("feedforward: the IBVS law takes no target velocity; use a PanTiltController")
        if kalman is not None and not (isinstance(kalman, control.ConstantVelocityKalman) and kalman.dims == 3):
            raise ValueError(f"kalman: expected a cgakin.control.ConstantVelocityKalman of 3 dimensions or None, "
                             f"got {kalman!r}")
        self.kalman = kalman

    def _acquisition(self, acquisition):
        if acquisition is None or acquisition is False:
            on = acquisition is None
            return control.Acquisition(self.sim.head, acquire=on, search=on, coast=self.coast)
        if not isinstance(acquisition, control.Acquisition):
            raise ValueError(f"acquisition: expected a cgakin.control.Acquisition, None or False, "
                             f"got {type(acquisition).__name__}")
        if self.coast and acquisition.options["coast"] != self.coast:
            raise ValueError(f"coast={self.coast} differs from the acquisition's coast="
                             f"{acquisition.options['coast']}: give it once")
        return acquisition

    # -- one step -----------------------------------------------------------
    def measure(self, left, right, rig, trackers, rng, k) -> Measurement:
        """Steps 2-3: the centroids and their triangulation."""
        no_background = self.reset_on_motion and any(t.frames_in_background == 0 for t in trackers)
        cl, cr = trackers[0].update(left), trackers[1].update(right)
        nan2, nan3 = np.full(2, np.nan), np.full(3, np.nan)
        dropped = k in self.drop_steps or (self.drop_rate > 0 and rng.random() < self.drop_rate) or no_background
        if dropped:
            return Measurement(False, nan2, nan2.copy(), nan3, dropped=True)
        uv = []
        for c in (cl, cr):
            u = np.array([c.u, c.v]) if c else nan2.copy()
            if c and self.pixel_noise > 0:
                u = u + rng.normal(0.0, self.pixel_noise, 2)
            uv.append(u)
        m = Measurement(False, uv[0], uv[1], nan3, found_left=bool(cl), found_right=bool(cr))
        if cl and cr:
            res = rig.triangulate(uv[0][None], uv[1][None])
            m.found = int(np.asarray(res.status).ravel()[0]) == vision.OK
            m.gap = float(np.asarray(res.gap).ravel()[0])
            if m.found:
                m.point = np.asarray(res.points, float).reshape(3)
        return m

    def _axis_depth(self, q, point) -> float:
        """Depth of a point along the optical axis at q (its camera z)."""
        p2 = np.asarray(self.sim.head.fixation_point(q, 0.0))
        z = np.asarray(self.sim.head.fixation_point(q, 1.0)) - p2
        return float((np.asarray(point) - p2) @ z)

    def _filter(self, kf, k, q, m: Measurement):
        """The Kalman filter's step on the measurement: (the filter, the velocity to
        feed forward (3,) or None)."""
        if not self.feedforward:
            return kf, None
        if kf is None and m.found:
            depth = self._axis_depth(q, m.point)
            kf = default_kalman(self.sim.head, q, depth, self.pixel_noise, self.dt)
        if kf is None:
            return kf, None
        if kf.stage > 0 and k > 0:
            kf.predict(self.dt)
        if m.found:
            kf.update(m.point)
        return kf, (kf.velocity if kf.has_velocity else None)

    def _law(self, q, depth, target, uv=(None, None), velocity=None):
        """The chosen law on a 3-D target (or, for IBVS, the pixels uv at `depth`),
        with the target velocity fed forward (or None):
        (rates (2,), depth rate, status, the depth of the focus of attention)."""
        c = self.controller
        if self.ibvs:
            r = c.step(q, uv[0], uv[1], depth=depth, dt=self.dt)
            return np.asarray(r.rates, float)[:2], 0.0, str(r.status), depth
        if self.dof == 3:
            if not math.isfinite(depth):  # no depth state yet: start it at the target's depth
                depth = self._axis_depth(q, target)
            r = c.step(np.array([q[0], q[1], depth]), target, self.dt, velocity)
            rates = np.asarray(r.rates, float)
            return rates[:2], float(rates[2]), str(r.status), depth
        r = c.step(q, target, self.dt, velocity)
        return np.asarray(r.rates, float)[:2], 0.0, str(r.status), self._axis_depth(q, target)

    def _control(self, q, depth, m: Measurement, rig, velocity=None):
        """Step 4: (rates (2,), depth rate, status, depth of the focus, phase)."""
        acq = self.acquisition
        phase = acq.update(m.found_left, m.found_right, m.found, m.dropped, q)
        if phase == "tracking":
            centre = 0.5 * (np.asarray(rig.left.center) + np.asarray(rig.right.center))
            acq.set_distance(float(np.linalg.norm(m.point - centre.ravel())))
            d = self._axis_depth(q, m.point) if self.ibvs else depth
            rates, depth_rate, status, depth = self._law(q, d, m.point, (m.uv_left, m.uv_right), velocity)
        elif phase == "acquiring":
            cam = 0 if m.found_left else 1
            uv = (m.uv_left, None) if cam == 0 else (None, m.uv_right)
            d = acq.prior_distance if self.ibvs else depth
            rates, depth_rate, status, depth = self._law(q, d, acq.ray_target(rig, cam, (uv[cam])), uv)
        elif phase == "searching":
            rates, depth_rate, status = acq.search_rates(q, self.dt), 0.0, "searching"
        else:
            rates, depth_rate, status = np.zeros(2), 0.0, "coasting" if phase == "coasting" else "no_target"
        u = acq.command(np.array([rates[0], rates[1], depth_rate]), q, self.dt)
        return u[:2], float(u[2]), status, depth, phase

    # -- a run ----------------------------------------------------------------
    def run(self, steps: int, q0=None, t0: float = 0.0) -> History:
        """Reset the sim to (q0, t0) and run `steps` control steps."""
        steps = int(steps)
        if steps < 1:
            raise ValueError(f"steps: expected >= 1, got {steps}")
        sim, head = self.sim, self.sim.head
        sim.reset(q0, t0)
        self.acquisition.reset()
        rng = np.random.default_rng(self.seed)
        trackers = [vision.CentroidTracker(**self.tracker_options) for _ in range(2)]
        N = steps
        h = History(t=np.zeros(N), q=np.zeros((N, 2)), depth=np.full(N, np.nan), rates=np.zeros((N, 2)),
                    status=[], phase=[], found=np.zeros(N, bool), measured=np.full((N, 3), np.nan),
                    target=np.zeros((N, 3)), fixation=np.full((N, 3), np.nan),
                    uv_measured=np.full((N, 2, 2), np.nan), uv_true=np.full((N, 2, 2), np.nan),
                    uv_desired=np.full((N, 2, 2), np.nan), visible=np.zeros((N, 2), bool), frames={},
                    velocity=np.full((N, 3), np.nan))
        depth = self.depth0
        kf = self.kalman
        if kf is not None:
            kf.reset()
        for k in range(N):
            q = sim.q_head
            left, right = sim.render()                                   # 1.
            rig = sim.rig()
            m = self.measure(left, right, rig, trackers, rng, k)         # 2.-3.
            kf, vel = self._filter(kf, k, q, m)                          # the feed-forward's estimate
            rates, depth_rate, status, depth_used, phase = self._control(q, depth, m, rig, vel)   # 4.
            if vel is not None and phase == "tracking":
                h.velocity[k] = vel
            self._record(h, k, q, rates, status, phase, m, depth_used)
            if k in self.keep_frames:
                h.frames[k] = (left, right, m)
            sim.step(rates, self.dt)                                     # 5.
            depth = depth_used + depth_rate * self.dt if self.dof == 3 else depth_used
            if self.reset_on_motion and np.any(sim.q_head != q):
                for t in trackers:  # section 9.5: the background changed
                    t.reset()
        return h

    def _record(self, h: History, k, q, rates, status, phase, m: Measurement, depth_used):
        tr = self.sim.truth()
        h.t[k], h.q[k], h.rates[k], h.found[k] = self.sim.t, q, rates, m.found
        h.status.append(status)
        h.phase.append(phase)
        h.measured[k] = m.point
        h.target[k] = tr["target"]
        h.uv_measured[k] = (m.uv_left, m.uv_right)
        h.uv_true[k] = (tr["uv_left"], tr["uv_right"])
        h.uv_desired[k] = desired_pixels(self.sim.head, q, tr["target"])
        h.visible[k] = tr["visible"]
        h.depth[k] = depth_used
        if math.isfinite(depth_used):
            h.fixation[k] = self.sim.head.fixation_point(q, depth_used)
