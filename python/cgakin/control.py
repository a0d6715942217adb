"""cgakin.control: visual control of the stereo head (paper sections 7 and 9).

* :func:`camera_lines`, :func:`image_velocity`, :func:`visual_jacobian` -- the
  visual Jacobian of section 7 (eqs 102-113) for any camera and chain, in both
  cases: ``"eye_in_hand"`` (the camera carried by the chain, a fixed point) and
  ``"eye_to_hand"`` (a fixed camera, a point carried by the chain).
* :class:`StereoHead` -- the pan-tilt head with two cameras; the paper's 3-DOF
  system of section 9.1 (pan, tilt and a virtual prismatic depth joint along
  the optical axis, eqs 125-129).
* :class:`PanTiltController` -- exact linearization by state feedback
  (sections 9.2-9.4, eqs 130-148).
* :class:`ConstantVelocityKalman` -- a constant-velocity Kalman filter of a target's
  motion, for the feed-forward of ``PanTiltController.step(..., target_velocity=)``.
* :class:`IbvsController` -- the classical baseline: ViSP's point-feature
  image-based visual servoing, qdot = -lambda (L J)^+ (s - s*).
* :class:`VisualServo` -- visual servoing of a free camera or any chain (eye in
  hand or to hand): IBVS on image points (ViSP's CURRENT / DESIRED / MEAN
  interaction), PBVS by the error motor's screw, with rate bounds, joint limits,
  limit avoidance and statuses (docs/servo.md).
* :class:`FixationLoop` -- one closed-loop iteration in C++: track two frames,
  triangulate, step (section 9.5), with acquisition.
* :class:`Acquisition`, :class:`SpiralSearch` -- beyond section 9.5: turn towards
  a target that one camera sees, search for one that neither sees; the phases
  :data:`PHASES` of a closed loop.

Departures from the printed equations (docs/paper-errata.md): (108)/(111)
have the sign of m1 mdot3 - m3 mdot1, the negative of (107); (113) as printed
is the eye-in-hand form (the eye-to-hand form has the opposite sign); the error
(132) is e = x'_p - x_t (the printed (x'_p ^ x_t) . e_inf is x_t - x'_p); the
second equality of (147) needs (j1 ^ j2)^-1 for row 1 and (j2 ^ j1)^-1 for row 2.

Units: lengths in the head's unit (metres by default), angles in radians,
pixels of the distortion-free camera.  Bad input raises ValueError; a lost
target, a singular configuration or a cut rate is a ``status``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ._acquisition import PHASES, Acquisition, SpiralSearch
from ._arrays import real_array
from ._core.control import ConstantVelocityKalman
from ._core.control import (
    ServoResult,
    VisualServo,
    VisualServoOptions,
    motor_twist,
    point_feature_rates,
    twist_pose,
    FixationLoopCore,
    IbvsControllerCore,
    PanTiltControllerCore,
    StereoHeadCore,
    camera_lines,
    damped_solve,
    image_velocity,
    point_interaction_matrix,
    visual_jacobian_chain,
    visual_jacobian_lines,
    wedge_pinv2,
    wedge_pinv2_apply,
    wedge_solve3,
)
from .ik import PanTilt
from .vision import Camera

__all__ = [
    "StereoHead",
    "PanTiltController",
    "ConstantVelocityKalman",
    "IbvsController",
    "VisualServo",
    "VisualServoOptions",
    "ServoResult",
    "motor_twist",
    "point_feature_rates",
    "twist_pose",
    "SERVO_STATUSES",
    "FixationLoop",
    "Acquisition",
    "SpiralSearch",
    "PHASES",
    "ControlResult",
    "camera_lines",
    "image_velocity",
    "visual_jacobian",
    "point_interaction_matrix",
    "wedge_solve3",
    "wedge_pinv2",
    "wedge_pinv2_apply",
    "damped_solve",
    "default_camera",
    "STATUSES",
]

#: The values of ControlResult.status.
STATUSES = ("tracking", "saturated", "singular", "no_target", "turning", "no_direction", "searching")

#: The values of ServoResult.status.
SERVO_STATUSES = ("tracking", "saturated", "limited", "singular", "lost_features")

Acquisition.__module__ = SpiralSearch.__module__ = "cgakin.control"

_inf = float("inf")
_nan = float("nan")


def default_camera() -> Camera:
    """640 x 480, fx = fy = 600 px, principal point (319.5, 239.5), no distortion."""
    return Camera(np.array([[600.0, 0.0, 319.5], [0.0, 600.0, 239.5], [0.0, 0.0, 1.0]]))


def visual_jacobian(camera, chain=None, q=None, point=None, *, lines=None, case="eye_in_hand") -> np.ndarray:
    """The visual Jacobian (eq 113): pixel velocities per joint rate.

    ``camera`` is a :class:`cgakin.vision.Camera` (result (2, dof): rows u, v) or a
    :class:`cgakin.vision.StereoRig` (result (4, dof): u_l, v_l, u_r, v_r).

    With a chain (``chain``, ``q`` (dof,)):

    * ``case="eye_in_hand"``: the camera is mounted on the chain's tip; its pose
      (R, t) is relative to the tip frame (x_cam = R x_tip + t); ``point`` (3,) is
      a fixed world point.  Column j = +kappa (X . L'_x) . (X . L'_j) -- (113) as printed.
    * ``case="eye_to_hand"``: the camera is fixed in the world (its own pose);
      ``point`` (3,) is a point of the tip in tip-frame coordinates (as
      ``Chain.point_jacobian``).  Column j = -kappa (X' . L_x) . (X' . L'_j).

    With ``lines`` (a list of moved joint axis lines L'_j as Multivectors, e.g.
    ``chain.lines(q)``) instead of a chain: the camera at its current pose and
    ``point`` the current world point, in either case.  kappa = 1/(pi3 . X)^2.
    Distortion is ignored (the paper's linear camera).
    """
    if lines is not None:
        if chain is not None or q is not None:
            raise ValueError("visual_jacobian: give either chain and q, or lines")
        return visual_jacobian_lines(camera, list(lines), point, case)
    if chain is None or q is None or point is None:
        raise ValueError("visual_jacobian: expected chain, q and point (or lines and point)")
    return visual_jacobian_chain(camera, chain, real_array(q, "q"), point, case)


def _q(q, n, what="q") -> np.ndarray:
    a = real_array(q, "q")
    if a.shape != (n,):
        raise ValueError(f"{what}: expected shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what} contains NaN or infinity")
    return a


def _q23(q) -> np.ndarray:
    """q (2,) = (pan, tilt) or (3,) = (pan, tilt, depth)."""
    a = real_array(q, "q")
    if a.shape not in ((2,), (3,)):
        raise ValueError(f"q: expected shape (2,) (pan, tilt) or (3,) (pan, tilt, depth), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError("q contains NaN or infinity")
    return a


class StereoHead:
    """The pan-tilt head carrying two cameras (sections 7.1, 9.1).

    ``pan_tilt`` a :class:`cgakin.ik.PanTilt` (default ``PanTilt()``: h = 0.30, d2 = 0.05),
    ``baseline`` the distance between the optical centres (the cameras sit at
    -+baseline/2 along the head camera's x axis, both looking along the optical
    axis), ``camera`` a :class:`cgakin.vision.Camera` giving both cameras'
    intrinsics, distortion and image size (its pose is ignored; default
    :func:`default_camera`).  A baseline <= 0 raises ValueError: with both cameras in one
    place their rays never meet, so nothing could be triangulated.

    Frame (the PanTilt's): world y up; at q = 0 the optical axis is +z from the
    cameras' centre p2 = (0, h + d2, 0).  The paper's home point
    x_p = d3 e1 + (d1 + d2) e2 (eq 128, optical axis e1) is here
    (d1 + d2) e2 + d3 e3 with d1 = h: the paper's e1 is our e3.
    """

    def __init__(self, pan_tilt: Optional[PanTilt] = None, baseline: float = 0.12, camera: Optional[Camera] = None):
        self._pan_tilt = pan_tilt if pan_tilt is not None else PanTilt()
        self._camera = camera if camera is not None else default_camera()
        self._core = StereoHeadCore(self._pan_tilt._core, float(baseline), self._camera)

    pan_tilt = property(lambda self: self._pan_tilt, doc="the cgakin.ik.PanTilt")
    baseline = property(lambda self: self._core.baseline, doc="distance between the two optical centres (length)")
    camera = property(lambda self: self._core.camera, doc="the intrinsic camera (identity pose)")
    home_center = property(lambda self: self._core.home_center, doc="p2, the cameras' centre at q = 0")
    size = property(lambda self: self._core.size, doc="|h| + d2: the scale of the controllers' defaults")

    def __repr__(self):
        return f"StereoHead(pan_tilt={self._pan_tilt!r}, baseline={self.baseline})"

    def __reduce__(self):
        pt = self._pan_tilt
        limits = (np.asarray(pt._core.lower), np.asarray(pt._core.upper))
        cam = self._camera
        return (_make_head, (pt.h, pt.d2, limits, self.baseline, cam.K, cam.dist, cam.image_size))

    def chain(self):
        """The (pan, tilt) :class:`cgakin.Chain`; its tip is the head camera frame
        (origin p2, x right, y down, z the optical axis)."""
        return self._core.chain

    def fixation_chain(self):
        """The 3-DOF chain of section 9.1 (pan, tilt, depth): L1, L2 and the virtual
        prismatic joint L3 along the home optical axis (eq 127); its tip's origin is
        x'_p (eq 128)."""
        return self._core.fixation_chain

    def head_frame(self, q):
        """(R_wc (3,3), origin (3,)) of the head camera frame (x right, y down, z the
        optical axis; origin the cameras' centre) at q (2,) = (pan, tilt) or (3,)
        (the depth is not used)."""
        return self._core.head_frame(_q23(q))

    def rig(self, q):
        """The :class:`cgakin.vision.StereoRig` of the two cameras at q (2,) = (pan, tilt)
        or (3,) (the depth is not used)."""
        return self._core.rig(_q23(q))

    def fixation_point(self, q, depth: Optional[float] = None) -> np.ndarray:
        """x'_p (3,): the point at ``depth`` on the optical axis at q (eq 128); with
        q (3,) = (pan, tilt, depth) the depth may be omitted."""
        q = _q23(q)
        if depth is None:
            if q.shape != (3,):
                raise ValueError("fixation_point: give depth, or q of shape (3,) = (pan, tilt, depth)")
            depth = q[2]
        return self._core.fixation_point(q[:2], float(depth))

    def axis_depth(self, q, point) -> float:
        """The depth of a world point (3,) along the optical axis at q: (x - p2') . z."""
        R, o = self.head_frame(q)
        p = real_array(point, "point")
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"point: expected a finite (3,), got shape {p.shape}")
        return float((p - o) @ R[:, 2])

    def fixation_jacobian(self, q):
        """(x'_p (3,), J (3,3)) at q (3,) = (pan, tilt, depth): the columns
        j_i = x'_p . L'_i of the state equation (129), eqs 134-136."""
        return self._core.fixation_jacobian(_q(q, 3))

    def visual_jacobian(self, q, point) -> np.ndarray:
        """(4,2) eye-in-hand visual Jacobian (eq 113) of the fixed world point (3,) at
        q (2,) [or (3,), the depth not used]: rows (u_left, v_left, u_right, v_right)
        pixels per rad of (pan, tilt)."""
        return self._core.visual_jacobian(_q23(q), point)


def _make_head(h, d2, limits, baseline, K, dist, image_size):
    return StereoHead(PanTilt(h, d2, limits), baseline, Camera(K, dist, image_size=tuple(image_size)))


@dataclass(frozen=True)
class ControlResult:
    """One controller step.

    ``rates``: joint rates in the shape of q -- (pan, tilt, depth) for
    PanTiltController with q (3,), (pan, tilt) otherwise; ``error``: the task
    error (PanTiltController: x'_p - x_t (3,), NaN without a target; IBVS: s - s*
    (4,) pixels, NaN for a camera without a measurement); ``status``: one of
    :data:`STATUSES`; ``fixation_point``: x'_p (3,) (NaN for IBVS and when
    unknown); ``depth``: the depth of x'_p along the optical axis; ``depth_rate``;
    ``singularity``: the measure h of the damping; ``damping``: the lambda used
    (0: the exact inverse); ``saturated``: a rate bound scaled the rates;
    ``limited``: a joint limit clipped a rate; ``cameras``: measurements used (IBVS);
    ``off_axis``: the angle (rad) between the optical axis and the direction from the
    cameras' centre to the target (PanTiltController; NaN otherwise).
    """

    rates: np.ndarray
    error: np.ndarray
    status: str
    fixation_point: np.ndarray
    depth: float
    depth_rate: float
    singularity: float
    damping: float
    saturated: bool
    limited: bool
    cameras: int = 2
    off_axis: float = _nan

    def __bool__(self):
        return self.status != "no_target"


def _control_result(t) -> ControlResult:
    rates, error, status, fix, depth, h, lam, sat, lim, dof, off_axis = t
    return ControlResult(rates, error, status, fix, depth, float(rates[2]) if dof == 3 else 0.0, h, lam, sat, lim,
                         off_axis=off_axis)


def _rates3(max_rate, what="max_rate"):
    r = np.atleast_1d(real_array(max_rate, "max_rate"))
    if r.shape == (1,):
        r = np.array([r[0], r[0], _inf])
    elif r.shape == (2,):
        r = np.array([r[0], r[1], _inf])
    elif r.shape != (3,):
        raise ValueError(f"{what}: expected a scalar, (2,) or (3,), got shape {r.shape}")
    return r


class PanTiltController:
    """Exact linearization of the head by state feedback (sections 9.2-9.4).

    The state is the 3-DOF system of section 9.1: q = (pan, tilt, depth), the
    depth a virtual prismatic joint along the optical axis (the distance of the
    fixation point x'_p from the cameras' centre).  The caller carries it: the
    step returns ``rates`` (3,) = (pan rate, tilt rate, depth rate) and the next
    state is q + rates dt (Euler) or the ODE solution.  Law: e = x'_p - x_t
    (eq 132 with the sign corrected), V = -gain e, U = J^-1 V (eq 133) by Cramer's
    rule in wedges (eq 137) with j_i = x'_p . L'_i (134-136); so xdot'_p = V and
    e(t) = e(0) exp(-gain t).

    With q (2,) = (pan, tilt) the 2-DOF head is used instead: the
    pseudo-inverse in wedges (eqs 139-148) at the fixation point at the target's
    depth along the optical axis; ``rates`` (2,).

    ``gain`` k (1/s); ``max_rate``: bounds on |rates| -- a scalar for pan and tilt
    (rad/s), or (2,), or (3,) including the depth rate (length/s; default
    unbounded); rates are scaled together to respect them (status
    ``"saturated"``).  ``damping``: lambda_max of the damped least squares near
    the singularity (the fixation point on the pan axis), in lengths; it acts
    when the singularity measure h = |j1 ^ j2 ^ j3| / |j2 ^ j3| (the distance of
    x'_p from the pan axis) falls below ``singular_threshold``, as
    lambda^2 = damping^2 (1 - (h/h0)^2), so |(u1, u2, u3 / l)| <= |V| / (2 lambda)
    (status ``"singular"``; the depth column is scaled by the head's size
    l = |h| + d2 in the solve, so the damping is the same in any length unit).  Defaults: damping = singular_threshold = min_depth =
    0.15 (|h| + d2) of the head.  Joint limits: the PanTilt's for pan and tilt,
    [min_depth, max_depth] for the depth; rates are clipped so that q + rates dt
    stays within them.  A lost target (``target=None``) holds: zero rates, status
    ``"no_target"``.  NaN in q, target or dt raises ValueError.

    Targets far off the optical axis: the law above acts on x'_p - x_t, which for a
    target behind the head lies along the optical axis (only the depth joint could
    follow it; pan and tilt would not turn).  Beyond ``turn_angle`` (rad, in (0, pi];
    default 2 pi / 3) between the optical axis and the target direction the
    controller turns instead, towards the nearest branch of the closed-form pan-tilt
    IK (section 7.1): rates gain (q* - q), within the same bounds and limits (status
    ``"turning"``), until the linearized law takes over.  A target at the cameras'
    centre, or within d2 of the tilt centre (no optical axis passes through it), has no
    direction to turn to: zero rates, status ``"no_direction"``.  ``off_axis`` of the
    result is that angle.
    """

    def __init__(self, head: StereoHead, gain: float = 2.0, max_rate=3.0, damping: Optional[float] = None,
                 singular_threshold: Optional[float] = None, min_depth: Optional[float] = None,
                 max_depth: float = _inf, turn_angle: float = 2.0 * np.pi / 3.0):
        if not isinstance(head, StereoHead):
            raise ValueError("head: expected a cgakin.control.StereoHead")
        self._head = head
        self._args = (gain, max_rate, damping, singular_threshold, min_depth, max_depth, turn_angle)
        self._core = PanTiltControllerCore(
            head._core, float(gain), _rates3(max_rate), _nan if damping is None else float(damping),
            _nan if singular_threshold is None else float(singular_threshold),
            _nan if min_depth is None else float(min_depth), float(max_depth), float(turn_angle))

    head = property(lambda self: self._head, doc="the StereoHead the controller steers")
    options = property(lambda self: self._core.options, doc="the options with the defaults resolved")

    def __reduce__(self):
        return (PanTiltController, (self._head,) + self._args)

    def step(self, q, target, dt: float, target_velocity=None) -> ControlResult:
        """One step at q (3,) = (pan, tilt, depth) [or (2,) = (pan, tilt)] for the
        target (3,) world point, or None (lost target), over the step dt (s, > 0,
        used for the joint limits).

        ``target_velocity`` (3,), length/s: an estimate of the target's velocity
        xdot_t (e.g. :class:`ConstantVelocityKalman`), fed forward: V = xdot_t - gain e,
        so that edot = -gain e for a target at constant velocity (no lag; without it a
        proportional law lags by |xdot_t| / gain).  The 2-DOF law uses the same V in
        its pseudo-inverse.  None: V = -gain e (eq 132)."""
        return _control_result(self._core.step(q, None if target is None else target, float(dt), target_velocity))


class IbvsController:
    """The classical baseline: image-based visual servoing (ViSP's vpFeaturePoint).

    Features s = (u_l, v_l, u_r, v_r) pixels, e = s - s*, and
    qdot = -gain (L J)^+ e on q = (pan, tilt), with L the interaction matrix of
    each image point at its depth Z (:func:`point_interaction_matrix`, times the
    intrinsics) and J the camera twist of each joint.  Only the cameras that see
    the target are stacked (rows of a missing camera are dropped); none: hold
    (``"no_target"``).  The pseudo-inverse is damped below ``singular_threshold``
    (h = |c1 ^ c2| / |c2| of the columns of L J, px/rad; default
    damping = threshold = 0.1 fx), then ``max_rate`` (scalar or (2,), rad/s) and
    the joint limits apply as in :class:`PanTiltController`.
    """

    def __init__(self, head: StereoHead, gain: float = 1.0, max_rate=3.0, damping: Optional[float] = None,
                 singular_threshold: Optional[float] = None):
        if not isinstance(head, StereoHead):
            raise ValueError("head: expected a cgakin.control.StereoHead")
        self._head = head
        self._args = (gain, max_rate, damping, singular_threshold)
        r = _rates3(max_rate)[:2]
        self._core = IbvsControllerCore(head._core, float(gain), r, _nan if damping is None else float(damping),
                                        _nan if singular_threshold is None else float(singular_threshold))

    head = property(lambda self: self._head, doc="the StereoHead the controller steers")
    options = property(lambda self: self._core.options,
                       doc="dict of gain, max_rate (2,), damping, singular_threshold (px/rad), defaults resolved")

    def __reduce__(self):
        return (IbvsController, (self._head,) + self._args)

    def desired_features(self, depth: float):
        """(uv_left, uv_right): the distortion-free pixels of the fixation point at
        ``depth`` on the optical axis, (cx + fx b / (2 depth), cy) and
        (cx - fx b / (2 depth), cy) whatever q -- the default s*."""
        return self._core.desired_features(float(depth))

    def feature_jacobian(self, q, camera: int, uv, depth: float) -> np.ndarray:
        """L J (2,2) for one camera (0 left, 1 right) at the pixel uv and depth Z."""
        return self._core.feature_jacobian(_q(q, 2), int(camera), uv, float(depth))

    def step(self, q, uv_left, uv_right, uv_desired_left=None, uv_desired_right=None, depth=1.0,
             dt: float = 0.01) -> ControlResult:
        """One step at q (2,) = (pan, tilt).

        ``uv_left``, ``uv_right``: measured pixels (2,) or None (not seen);
        ``uv_desired_*``: s* (2,), default the pixels of the fixation point at
        the mean ``depth`` on the optical axis (:meth:`desired_features`); ``depth``: the
        point's depth Z in the cameras, a scalar or (2,) (left, right);
        ``dt``: the step for the joint limits.  Returns a :class:`ControlResult`
        with ``rates`` (2,) and ``error`` = s - s* (4,).
        """
        d = (float(depth), float(depth)) if np.ndim(depth) == 0 else depth
        if np.shape(d) != (2,):
            raise ValueError(f"depth: expected a scalar or (2,), got shape {np.shape(d)}")
        rates, err, status, cams, h, lam, sat, lim = self._core.step(
            q, uv_left, uv_right, uv_desired_left, uv_desired_right, d, float(dt))
        nan3 = np.full(3, np.nan)
        dm = 0.5 * (float(d[0]) + float(d[1]))
        return ControlResult(rates, err, status, nan3, dm, 0.0, h, lam, sat, lim, cams)


class FixationLoop:
    """One closed-loop iteration in C++ (section 9.5): the centroid in both frames
    (``n``, ``threshold``, ``min_mass``, ``background`` ("mean" or "level") and
    ``level`` as :class:`cgakin.vision.CentroidTracker`), triangulation from the
    head's rig at q, one :class:`PanTiltController` step.  With ``reset_on_motion``
    the trackers are reset after a step that moved the head (the paper's "reset N
    to 0"); the first frame after a reset is no measurement (a dropped frame).

    Beyond section 9.5, ``acquisition`` (an :class:`Acquisition`, default
    ``Acquisition(controller.head)``): a target in one image is approached by the
    law on that camera's ray at the prior distance (phase ``"acquiring"``), one in
    neither is searched for (``"searching"``, status ``"searching"``).  The search
    needs the ``level`` background: the running mean, reset at every motion, sees
    nothing while the head scans.

    ``iterate(left, right, q (3,), dt)`` -> (ControlResult, track dict with found,
    target, gap, uv_left, uv_right, found_left, found_right, triangulation, reset,
    phase).
    """

    def __init__(self, controller: PanTiltController, n: int = 10, threshold: float = 20.0,
                 min_mass: float = 2000.0, reset_on_motion: bool = True, background: str = "mean",
                 level: float = 0.0, acquisition: Optional[Acquisition] = None):
        if not isinstance(controller, PanTiltController):
            raise ValueError(f"controller: expected a cgakin.control.PanTiltController, got {type(controller).__name__}")
        acq = acquisition if acquisition is not None else Acquisition(controller.head)
        if not isinstance(acq, Acquisition):
            raise ValueError(f"acquisition: expected a cgakin.control.Acquisition, got {type(acq).__name__}")
        self._core = FixationLoopCore(controller._core, int(n), float(threshold), float(min_mass),
                                      bool(reset_on_motion), str(background), float(level), acq._core)

    def reset(self):
        """Forget both trackers' background (the next frames rebuild it; no target
        meanwhile) and the acquisition's state."""
        self._core.reset()

    def iterate(self, left, right, q, dt: float):
        """Track the uint8 frames ``left``, ``right`` ((H,W) grey or (H,W,3) BGR), triangulate
        at q (3,) = (pan, tilt, depth) and command the phase's rates over ``dt`` (s).

        Returns (:class:`ControlResult`, track dict: ``found``, ``target`` (3,),
        ``gap``, ``uv_left``, ``uv_right``, ``found_left``, ``found_right``,
        ``triangulation`` (status code), ``reset`` (the trackers were reset before
        these frames), ``phase`` (one of :data:`PHASES`)).  Bad frames, q or dt raise ValueError.
        """
        c, track = self._core.iterate(np.ascontiguousarray(left), np.ascontiguousarray(right), _q(q, 3), float(dt))
        return _control_result(c), track
