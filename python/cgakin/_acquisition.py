"""Acquiring the target (cgakin/control/acquisition.hpp, search.hpp): the
spiral search and the phases of a closed loop.  Re-exported by
:mod:`cgakin.control`; see that module and the control page of the manual."""
from __future__ import annotations

from typing import Optional

import numpy as np

from ._arrays import real_array
from ._core.control import AcquisitionCore, SpiralSearchCore

__all__ = ["SpiralSearch", "Acquisition", "PHASES"]

#: The phases of a closed loop (:attr:`Acquisition.phase`, ``History.phase``).
PHASES = ("tracking", "acquiring", "searching", "coasting", "holding")


def _head(head):
    from .control import StereoHead  # cgakin.control imports this module

    if not isinstance(head, StereoHead):
        raise ValueError(f"head: expected a cgakin.control.StereoHead, got {type(head).__name__}")
    return head


def _q2(q):
    a = real_array(q, "q")
    if a.shape not in ((2,), (3,)):
        raise ValueError(f"q: expected shape (2,) (pan, tilt) or (3,) (pan, tilt, depth), got {a.shape}")
    return np.ascontiguousarray(a[:2], float)


def _rates2(max_rate):
    r = np.atleast_1d(real_array(max_rate, "max_rate"))
    if r.shape == (1,):
        r = np.array([r[0], r[0]])
    if r.shape != (2,):
        raise ValueError(f"max_rate: expected a scalar or (2,) (pan, tilt), got shape {r.shape}")
    return r


class SpiralSearch:
    """The search for a target that neither camera sees: an Archimedean spiral in
    (pan, tilt) from ``centre`` (where the search starts), clamped to the head's
    joint limits, run at ``speed`` (rad/s along the spiral); ``pitch`` (rad) the
    distance between turns, default the half-angle of the cone inscribed in the
    image (:meth:`inscribed_half_angle`).  The rates follow the reference by
    feed-forward and feedback, qdot_s + ``gain`` (q_s - q), within ``max_rate``
    (scalar or (2,), rad/s) and the joint limits.

    Every (pan, tilt) within the limits comes within pitch/2 of the path by
    :meth:`coverage_time`, so every direction in the range comes within
    pitch/2 + speed dt/2 of the optical axis at some frame.  Bad options raise
    ValueError.
    """

    def __init__(self, head, speed: float = 1.5, pitch: Optional[float] = None, gain: float = 5.0, max_rate=3.0):
        self._head = _head(head)
        self._args = (speed, pitch, gain, max_rate)
        self._core = SpiralSearchCore(head._core, float(speed), np.nan if pitch is None else float(pitch),
                                      float(gain), _rates2(max_rate))

    head = property(lambda self: self._head, doc="the StereoHead whose joint limits bound the search")
    speed = property(lambda self: self._core.options[0], doc="rad/s along the spiral")
    pitch = property(lambda self: self._core.options[1], doc="distance between turns (rad), default resolved")
    lower = property(lambda self: np.asarray(self._core.lower), doc="lower joint limits (pan, tilt)")
    upper = property(lambda self: np.asarray(self._core.upper), doc="upper joint limits (pan, tilt)")

    def __repr__(self):
        return f"SpiralSearch(speed={self.speed:g}, pitch={self.pitch:.4g})"

    def __reduce__(self):
        return (SpiralSearch, (self._head,) + self._args)

    @staticmethod
    def inscribed_half_angle(camera) -> float:
        """The half-angle (rad) of the cone inscribed in ``camera``'s image."""
        return SpiralSearchCore.inscribed_half_angle(camera)

    def reference(self, centre, t: float):
        """(q (2,), qdot (2,)): the reference and its rate at ``t`` (s, >= 0) after a start at ``centre``."""
        q, qdot, _ = self._core.reference(centre, float(t))
        return np.asarray(q), np.asarray(qdot)

    def coverage_time(self, centre) -> float:
        """Seconds until every (pan, tilt) within the limits has come within pitch/2 of
        the path started at ``centre``."""
        return self._core.coverage_time(centre)

    def rates(self, centre, t: float, q, dt: float) -> np.ndarray:
        """The rates (2,) at ``q`` for the reference at ``t``, limited over ``dt``."""
        return np.asarray(self._core.rates(centre, float(t), q, float(dt)))


class Acquisition:
    """The phases of a closed loop and the rates of those that section 9.5 lacks.

    Per frame: ``phase = update(left, right, triangulated, dropped, q)`` from what
    the trackers saw, then the rates of that phase -- ``"tracking"``: the law on the
    triangulated target; ``"acquiring"`` (one camera sees it): the law on
    :meth:`ray_target`, the point of that camera's ray at the prior distance (the
    last :meth:`set_distance`, or ``prior_distance``, default 8 head sizes), or the
    IBVS law on that camera alone; ``"searching"`` (neither camera): :meth:`search_rates`
    of the :class:`SpiralSearch` ``pattern`` started where the head is;
    ``"coasting"`` (``coast`` frames after a loss): the last command; ``"holding"``: a
    dropped frame, or a disabled phase (``acquire``, ``search`` False) -- and last
    :meth:`command`, which fades a change between tracking, acquiring and searching in
    over ``handover_time`` (s):
    with delta the jump, frame j = 0..N-1 after it adds delta (N - j) / (N + 1),
    N = ceil(handover_time / dt).  A dropped frame during a search keeps searching.
    """

    def __init__(self, head, acquire: bool = True, search: bool = True, coast: int = 0, handover_time: float = 0.2,
                 prior_distance: Optional[float] = None, pattern: Optional[SpiralSearch] = None):
        self._head = _head(head)
        self._pattern = pattern if pattern is not None else SpiralSearch(head)
        if not isinstance(self._pattern, SpiralSearch):
            raise ValueError(f"pattern: expected a cgakin.control.SpiralSearch, got {type(pattern).__name__}")
        if int(coast) != coast:
            raise ValueError(f"coast: expected a whole number of frames >= 0, got {coast}")
        self._args = (bool(acquire), bool(search), int(coast), float(handover_time), prior_distance, self._pattern)
        self._core = AcquisitionCore(head._core, bool(acquire), bool(search), int(coast), float(handover_time),
                                     np.nan if prior_distance is None else float(prior_distance), self._pattern._core)

    head = property(lambda self: self._head, doc="the StereoHead")
    pattern = property(lambda self: self._pattern, doc="the SpiralSearch of the searching phase")
    phase = property(lambda self: self._core.phase, doc="the current phase, one of PHASES")
    prior_distance = property(lambda self: self._core.prior_distance, doc="distance along a ray while acquiring")
    search_time = property(lambda self: self._core.search_time, doc="seconds since the search started")
    search_centre = property(lambda self: np.asarray(self._core.search_centre), doc="where the search started")

    @property
    def options(self) -> dict:
        """acquire, search, coast, handover_time, prior_distance (defaults resolved)."""
        return dict(zip(("acquire", "search", "coast", "handover_time", "prior_distance"), self._core.options))

    def __repr__(self):
        o = self.options
        return (f"Acquisition(acquire={o['acquire']}, search={o['search']}, coast={o['coast']}, "
                f"handover_time={o['handover_time']:g}, phase={self.phase!r})")

    def __reduce__(self):  # the options; the state starts afresh
        return (Acquisition, (self._head,) + self._args)

    def update(self, left: bool, right: bool, triangulated: bool, dropped: bool, q) -> str:
        """The phase of this frame: which images had a centroid, whether they were
        triangulated, whether the frame was dropped, at q = (pan, tilt)."""
        return self._core.update(bool(left), bool(right), bool(triangulated), bool(dropped),
                                 _q2(q))

    def search_rates(self, q, dt: float) -> np.ndarray:
        """The search's rates (2,) at q; the search clock advances by ``dt``."""
        return np.asarray(self._core.search_rates(_q2(q), float(dt)))

    def ray_target(self, rig, camera: int, uv) -> np.ndarray:
        """The point (3,) of ``rig``'s camera (0 left, 1 right) ray through ``uv`` at the prior distance."""
        return np.asarray(self._core.ray_target(rig, int(camera), uv))

    def set_distance(self, distance: float) -> None:
        """Record a triangulated target's distance from the cameras' centre (the next prior)."""
        self._core.set_distance(float(distance))

    def command(self, rates, q, dt: float) -> np.ndarray:
        """The rates to command ((2,) or (3,), a new array): faded after a change of
        phase, the last command while coasting, zero while holding, within the joint
        limits over ``dt``."""
        return self._core.command(rates, _q2(q), float(dt))

    def reset(self) -> None:
        """Back to the state before the first frame."""
        self._core.reset()
