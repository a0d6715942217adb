"""cgakin.ik: closed-form inverse kinematics by spheres (paper section 6.1, 7.1, 8.1).

* :class:`Arm5` - the paper's 5-DOF arm (Figs. 8-11, eqs 74-101): every branch,
  signed angles that agree with :meth:`Arm5.fk`, reachability verdicts (8.1).
* :class:`PanTilt` - the pan-tilt head (Fig. 12, eqs 114-118).
* :class:`UrArm` - a Universal-Robots-type 6R arm (UR3/5/10, e-series), the same
  construction by spheres on its DH table.
* :class:`OpwArm` - an ortho-parallel 6R arm with a spherical wrist (most industrial
  arms), by its seven OPW parameters.
* :class:`SphericalWristArm` - any 6R chain with a spherical wrist whose axes 1-2 meet or
  2-3 are parallel, with any offsets and angles: built from the chain itself.
* :class:`SrsArm` - a 7R arm with a spherical shoulder and wrist (KUKA LBR iiwa): the
  elbow circle of two spheres, every branch at an arm angle, the arm-angle intervals.
* :class:`FittedArm5`, :class:`FittedPanTilt` - a real (calibrated, URDF) arm or head
  close to those: the nominal model fitted, its closed-form branches polished by
  Gauss-Newton on the exact chain (:class:`PolishedBranches`, :class:`FitReport`).

Conventions (world frame y up).  Arm joints in the paper's order: theta_1 base
about +y; theta_2 shoulder (0 = upper arm along +y, positive leans away from the
base axis); theta_3 elbow (0 = straight); theta_4 forearm roll about l_2 (0 = wrist
plane pi_3 = arm plane pi_1); theta_5 wrist (0 = tool straight on).  Home pose
q = 0: the arm stands straight up in the xy-plane at p0 = (r0, h, 0),
r0 = sqrt(d0^2 - h^2).  Gripper frame returned by ``fk``: origin p_t; z = the tool
direction l_t (p2 -> p_t); y = the wrist axis (in the gripper plane); x = the
normal of the gripper plane pi_t.  Branch labels ``"front/up/near/+"``: shoulder
front|back (the two points of P_p0, eq 82), elbow up|down (P_n1, eq 85), wrist
point near|far (P_n2 = P_p2, eqs 76/101), wrist sign +|- ((theta_4, theta_5) or
(theta_4 + pi, -theta_5)).

Reachability verdicts (``result.reach``): ``"unreachable"``, ``"tangent"``
(a single solution), ``"circle"`` (a circle of solutions), ``"sphere"`` (S_t inside
S_e: every tool direction works), ``"singular_base_axis"`` (pi_1 undefined; a
default theta_1 is used); for the 6R and 7R arms (:class:`UrArm`, :class:`OpwArm`, :class:`SrsArm`) also ``"finite"`` (finitely many
branches) and ``"singular"`` (a free joint, named by the reason).  ``result.reason`` says why.  When p_t lies on l_y and the
request is symmetric about l_y (position only, or the tool direction / plane normal
along l_y; tolerance 1e-9 relative, see arm5.hpp) theta_1 is free: the reason says
"theta_1 is free", every rotation of a solution about l_y is a solution, and the
answer holds every branch of the one representative theta_1 = 0.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ._core import Arm5Core, FittedArm5Core, FittedPanTiltCore, PanTiltCore
from ._ik_results import _REASONS, _VERDICTS, REACH_VERDICTS, IkBatch, IkBranches, _batch, _branches  # noqa: F401
from ._ik_6r import OpwArm, SphericalWristArm, UrArm
from ._ik_7r import SrsArm
from ._ik_for_chain import ChainIk, for_chain
from ._core import Chain as _CoreChain
from ._core import arm5_base_pose, chain_in_nominal_frame, pan_tilt_base_pose

__all__ = ["Arm5", "PanTilt", "UrArm", "OpwArm", "SrsArm", "SphericalWristArm", "for_chain", "ChainIk", "IkBranches", "IkBatch", "REACH_VERDICTS", "FittedArm5", "FittedPanTilt",
           "FitReport", "PolishedBranches", "arm5_base_pose", "pan_tilt_base_pose"]

_BITS = {"back": 1, "down": 2, "far": 4, "-": 8}

UrArm.__module__ = OpwArm.__module__ = SrsArm.__module__ = ChainIk.__module__ = SphericalWristArm.__module__ = "cgakin.ik"


def _label_bits(label: str) -> int:
    bits = 0
    for part in label.split("#")[0].split("/"):
        bits |= _BITS.get(part, 0)
    return bits


class Arm5:
    """The paper's 5-DOF arm (section 6.1).

    Parameters (metres; defaults in the proportions of a small 5-DOF arm):
    ``d0`` = 0.125 distance origin -> shoulder p0 (eq 78), ``h`` = 0.10 height of the
    plane pi_0 of p0 (79), ``d1`` = 0.20 upper arm, ``d2`` = 0.15 forearm,
    ``d3`` = 0.08 wrist -> tool point.  ``limits``: (lower (5,), upper (5,)) in rad;
    default theta_1, theta_4 in [-pi, pi], theta_2 in [-pi/2, pi/2], theta_3, theta_5 in
    [-3pi/4, 3pi/4].  Negative or zero lengths, NaN, d0 < |h| raise ValueError.
    """

    def __init__(self, d0=0.125, h=0.10, d1=0.20, d2=0.15, d3=0.08, limits=None):
        lower, upper = limits if limits is not None else (None, None)
        self._core = Arm5Core(d0, h, d1, d2, d3, lower, upper)

    d0 = property(lambda self: self._core.d0, doc="distance origin -> shoulder p0 (78)")
    h = property(lambda self: self._core.h, doc="height of the plane pi_0: y = h of the shoulder p0 (79)")
    r0 = property(lambda self: self._core.r0, doc="horizontal radius of the circle z_0 of p0 (80)")
    d1 = property(lambda self: self._core.d1, doc="upper arm length p0 -> p1")
    d2 = property(lambda self: self._core.d2, doc="forearm length p1 -> p2")
    d3 = property(lambda self: self._core.d3, doc="wrist-to-tool length p2 -> p_t")

    @property
    def limits(self):
        """(lower (5,), upper (5,)) joint limits in rad, new arrays."""
        return np.array(self._core.lower), np.array(self._core.upper)

    def __repr__(self):
        return f"Arm5(d0={self.d0}, h={self.h}, d1={self.d1}, d2={self.d2}, d3={self.d3})"

    def fk(self, q) -> np.ndarray:
        """Gripper pose: q (5,) -> (4,4), or (N,5) -> (N,4,4) (product of joint motors, eq 58)."""
        return self._core.fk(q)

    def chain(self):
        """The arm's forward kinematics as a :class:`cgakin.Chain` (built in C++ by
        ``Arm5::chain``): the joint lines L1..L5 at the home pose and the home gripper
        frame, so ``chain.fk(q) == arm.fk(q)`` (eq 58), with the line Jacobian of eq (71)-(73)."""
        return self._core.chain()

    def joint_points(self, q) -> np.ndarray:
        """(4,3) rows p0, p1, p2, p_t at q."""
        return self._core.joint_points(q)

    def reachability(self, position):
        """(verdict, reason) of section 8.1 for a position alone (joint limits ignored)."""
        return self._core.reachability(position)

    def ik(self, target, plane=None, direction=None, *, return_entities=False, match_plane=True,
           plane_tol=1e-7) -> IkBranches:
        """Every IK branch for a target (steps 1-5 of section 6.1).

        * ``target`` (4,4) pose as :meth:`fk` returns it: p_t, l_t (z column) and the
          gripper plane (normal = x column).  With ``match_plane`` (default) only the
          branches whose gripper plane is pi_t (within ``plane_tol`` rad) are kept, so
          fk of every solution is the pose up to the sign of the x, y axes; with
          ``match_plane=False`` all branches reaching p_t along l_t.
        * ``target`` (3,) with ``direction`` (3,): the line l_t through p_t; both
          points of P_n2 = l_t ^ S_t (76) are used (labels near/far: the tool points
          along +l_t / -l_t).  Add ``plane`` (normal (3,) of pi_t, or a (4,) plane
          n + d einf as [n, d]) to keep only branches with that gripper plane (l_t must
          lie in it).
        * ``target`` (3,) alone (touching a point, section 8.1): the documented
          default of the family, the highest reachable wrist point p2 on S_t in the
          plane of l_y and p_t ("the paper picks the upper point"); pass
          ``direction`` to choose another member.
        * ``target`` (3,) with ``plane`` only: the paper's 5-DOF case (96-101), the
          gripper plane parallel to pi_t (only its normal is used) and the tool
          direction in it free.  The paper's pi_j (99-101) is exact only when the
          normal of pi_t lies in the arm plane, so the condition "l_2 meets j_z" is
          solved on z_t instead (a trigonometric polynomial of degree <= 12 (10 in fact) in the angle of
          p2 on z_t, its real roots isolated by a certified scan, each root polished and
          verified); labels carry the root number ("front/up/near/+#2").
        """
        if np.shape(target) == (4, 4):
            if plane is not None or direction is not None:
                raise ValueError("a (4,4) pose target carries its own plane and direction")
            answer = self._core.ik_pose(target, match_plane, plane_tol)
        elif np.shape(target) != (3,):
            raise ValueError(f"target: expected a pose (4,4) or a position (3,), got shape {np.shape(target)}")
        elif direction is not None and plane is not None:
            answer = self._core.ik_direction_plane(target, direction, plane, plane_tol)
        elif direction is not None:
            answer = self._core.ik_direction(target, direction, True)
        elif plane is not None:
            answer = self._core.ik_plane(target, plane, plane_tol)
        else:
            answer = self._core.ik_position(target)
        r = _branches(answer)
        if return_entities and len(r):
            T0 = self.fk(r.solutions[0])  # the entities of the first branch, rebuilt from its own l_t
            r.entities = self._core.entities(T0[:3, 3], T0[:3, 2], _label_bits(r.labels[0]) & ~4)
        return r

    def ik_batch(self, poses, match_plane=True, plane_tol=1e-7) -> IkBatch:
        """IK of N poses (N,4,4), GIL released: an :class:`IkBatch` with the 8 fixed slots
        of a pose target (shoulder x elbow x wrist sign, labels ``front/up/near/+`` ...)."""
        return _batch(self._core.ik_batch(poses, match_plane, plane_tol))


class PanTilt:
    """The pan-tilt head (section 7.1, Fig. 12).

    ``h`` = 0.30 height of the tilt centre p1 on the pan axis l_y, ``d2`` = 0.05
    offset from p1 to the cameras' centre p2 (perpendicular to the optical axis).
    Pan about +y (0 = looking along +z), tilt about the pan-rotated +x through p1
    (positive looks down).  ``fk`` gives the camera frame: origin p2, z = optical
    axis, y down, x right.  ``limits``: (lower (2,), upper (2,)), default pan in
    [-pi, pi], tilt in [-pi/2, pi/2].
    """

    def __init__(self, h=0.30, d2=0.05, limits=None):
        lower, upper = limits if limits is not None else (None, None)
        self._core = PanTiltCore(h, d2, lower, upper)

    h = property(lambda self: self._core.h, doc="height of the tilt centre p1 = (0, h, 0) on the pan axis l_y")
    d2 = property(lambda self: self._core.d2, doc="offset from the tilt centre p1 to the cameras' centre p2")

    def __repr__(self):
        return f"PanTilt(h={self.h}, d2={self.d2})"

    def fk(self, q) -> np.ndarray:
        """Camera pose: q (2,) -> (4,4), or (N,2) -> (N,4,4)."""
        return self._core.fk(q)

    def chain(self):
        """The head's forward kinematics as a :class:`cgakin.Chain` (pan, tilt; built in C++
        by ``PanTilt::chain``), so ``chain.fk(q) == head.fk(q)``, plus the line Jacobian of
        eq (71)-(73) (used by the pan-tilt tracker, section 9)."""
        return self._core.chain()

    def ik(self, target, *, return_entities=False) -> IkBranches:
        """Both (pan, tilt) branches that make the optical axis pass through target (3,)
        (eqs 114-118; labels front/back).  Inside S_1 (closer than d2 to p1): unreachable."""
        r = _branches(self._core.ik(target))
        if return_entities and len(r) and r.reach != "singular_base_axis":
            r.entities = self._core.entities(target, 1 if r.labels[0] == "back" else 0)
        return r

    def ik_batch(self, targets) -> IkBatch:
        """IK of N targets (N,3), GIL released: an :class:`IkBatch` with the slots front, back."""
        return _batch(self._core.ik_batch(targets))


# ---------------------------------------------------------------- real arms


@dataclass
class FitReport:
    """How close an exact chain is to its fitted nominal model (see ``cgakin/ik/fitted_arm.hpp``).

    ``names`` the chain's joint names and, last, ``"tool"`` / ``"camera"``; ``angle`` (k,) rad:
    the angle between each axis and its nominal direction (last: the rotation angle between
    the home tip frames); ``offset`` (k,) in the chain's length unit: the distance of each
    nominal joint point from the chain's axis line (last: between the home tip points);
    ``max_angle``, ``max_offset``; ``size`` the fitted model's size (arm: d0 + d1 + d2 + d3,
    head: |h| + d2), the scale of ``max_offset_rel``.
    """

    names: list
    angle: np.ndarray
    offset: np.ndarray
    max_angle: float
    max_offset: float
    size: float


@dataclass
class PolishedBranches:
    """The nominal model's branches polished on the exact chain.

    Solutions (the converged branches): ``solutions`` (k, dof) rad, ``labels``,
    ``within_limits`` (of the chain's limits), ``position_residual`` (k,) in the chain's
    length unit, ``orientation_residual`` (k,) rad, ``iterations`` (k,) Gauss-Newton
    steps.  Not solutions, but reported: ``lost`` (the branches whose polish did not
    converge, and duplicates of an earlier solution) with ``lost_labels``, ``lost_status``
    (``"lost"``, ``"duplicate"``; for a pose also ``"other_plane"``: the tool line is reached
    with another gripper plane), ``lost_position_residual`` and ``lost_orientation_residual``
    of their last iterate.  ``reach`` / ``reason``: the nominal solver's verdict;
    ``nominal_count`` the number of entries (= ``len(self) + len(self.lost_labels)``): the
    nominal solver's branches, and also the solutions found from extra seeds (position +
    plane: fold, corrected-target, reach-extended, fold-partner and wrist-twin seeds; tool
    line and pose: corrected-target, reach-extended, fold-partner, ring and wrist-twin seeds;
    kept only when converged onto a new solution).
    """

    reach: str
    reason: str
    solutions: np.ndarray
    labels: list
    within_limits: np.ndarray
    position_residual: np.ndarray
    orientation_residual: np.ndarray
    iterations: np.ndarray
    lost: np.ndarray
    lost_labels: list
    lost_status: list
    lost_position_residual: np.ndarray
    lost_orientation_residual: np.ndarray

    @property
    def nominal_count(self) -> int:
        """The number of entries: the polished seeds (solutions and lost ones), see the class."""
        return len(self.labels) + len(self.lost_labels)

    def __len__(self) -> int:
        return len(self.labels)


def _flag(value, name: str) -> bool:
    """A boolean option, strictly (a string such as "no" would otherwise read as True)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: expected True or False, got {value!r}")
    return bool(value)


def _polished(answer) -> PolishedBranches:
    reach, reason, q, labels, ok, status, pr, orr, it = answer
    good = np.array([s == "converged" for s in status], dtype=bool)
    bad = ~good
    return PolishedBranches(reach, reason, q[good], [l for l, g in zip(labels, good) if g], ok[good], pr[good],
                            orr[good], it[good], q[bad], [l for l, g in zip(labels, good) if not g],
                            [s for s in status if s != "converged"], pr[bad], orr[bad])


def _report(d) -> FitReport:
    return FitReport(list(d["names"]), d["angle"], d["offset"], d["max_angle"], d["max_offset"], d["size"])


class _Fitted:
    """Shared construction and accessors of :class:`FittedArm5` / :class:`FittedPanTilt`."""

    _Core = None
    _auto_pose = None  # the C++ placement of base_pose="auto" (arm5_base_pose / pan_tilt_base_pose)

    def __init__(self, chain, max_angle=0.05, max_offset_rel=0.05, base_pose=None):
        """``base_pose`` (4,4), rigid: the nominal frame's pose in the chain's base frame
        (x_chain = base_pose x_nominal, e.g. a z-up URDF); the chain is re-expressed in the
        nominal frame (``chain``, :meth:`fk` and the ik targets are then in that frame).
        ``base_pose="auto"`` derives it from the chain's first two axes (y along the base /
        pan axis, the azimuth from the second axis, the origin at the foot of their common
        perpendicular, so the fitted h is ~0: see ``cgakin.ik.arm5_base_pose``); the pose used
        is :attr:`base_pose`."""
        if isinstance(base_pose, str):
            if base_pose != "auto":
                raise ValueError(f"base_pose: expected a (4,4) rigid pose, None or 'auto', got {base_pose!r}")
            base_pose = type(self)._auto_pose(chain)
        if base_pose is not None:
            chain = chain_in_nominal_frame(chain, base_pose)
            base_pose = np.array(base_pose, dtype=float)
        self._core = self._Core(chain, max_angle, max_offset_rel)
        self._base_pose = base_pose

    @classmethod
    def from_urdf(cls, path, tip="", base="", max_angle=0.05, max_offset_rel=0.05, base_pose=None):
        """Fit the model to the chain of a URDF file (base and tip links as :meth:`cgakin.Chain.from_urdf`;
        ``base_pose`` as in the constructor, e.g. ``"auto"``)."""
        if base_pose is not None:
            return cls(_CoreChain.from_urdf(str(path), tip, base), max_angle, max_offset_rel, base_pose)
        self = cls.__new__(cls)
        self._core = cls._Core.from_urdf(str(path), tip, base, max_angle, max_offset_rel)
        self._base_pose = None
        return self

    @classmethod
    def from_urdf_string(cls, xml, tip="", base="", max_angle=0.05, max_offset_rel=0.05, base_pose=None):
        """As :meth:`from_urdf`, from the URDF text."""
        if base_pose is not None:
            return cls(_CoreChain.from_urdf_string(xml, tip, base), max_angle, max_offset_rel, base_pose)
        self = cls.__new__(cls)
        self._core = cls._Core.from_urdf_string(xml, tip, base, max_angle, max_offset_rel)
        self._base_pose = None
        return self

    @property
    def base_pose(self) -> np.ndarray:
        """(4,4): the nominal frame's pose in the original chain's base frame (the given or the
        ``"auto"`` one; the identity without ``base_pose``)."""
        return np.eye(4) if self._base_pose is None else self._base_pose.copy()

    @property
    def chain(self):
        """The exact chain (a :class:`cgakin.Chain`)."""
        return self._core.chain

    @property
    def report(self) -> FitReport:
        """The :class:`FitReport`: per axis the angle (rad) and offset from the nominal."""
        return _report(self._core.report)

    def fk(self, q) -> np.ndarray:
        """The exact chain's tip pose: q (dof,) -> (4,4), or (N,dof) -> (N,4,4)."""
        return self._core.fk(q)

    def __reduce__(self):
        return (type(self), (self.chain, self._core.max_angle, self._core.max_offset_rel), {"_base_pose": self._base_pose})


class FittedArm5(_Fitted):
    """A real 5-revolute arm close to :class:`Arm5`: the exact chain and the fitted nominal arm.

    ``FittedArm5(chain)``, ``FittedArm5.from_urdf(path)`` or ``.from_urdf_string(xml)``.  The
    chain's base frame is the nominal arm's world frame (y up, the base axis through the
    origin; else pass ``base_pose``, the nominal frame's pose in the chain's base frame, or
    ``base_pose="auto"`` to derive it from the chain's axes), its joints in the paper's order with the nominal zero angles.  The nominal
    (d0, h, d1, d2, d3) are the least-squares fit of the nominal joint points to the chain's
    axis lines; ``report`` says how far each axis is.  A chain farther than ``max_angle``
    rad or ``max_offset_rel`` times the arm's size from the fit, or of another family (not 5
    revolute joints, mimic joints), raises ValueError naming the deviation and the bound.
    """

    _Core = FittedArm5Core
    _auto_pose = staticmethod(arm5_base_pose)

    @property
    def nominal(self) -> Arm5:
        """The fitted nominal :class:`Arm5` (limits: the chain's where finite, else [-pi, pi])."""
        arm = Arm5.__new__(Arm5)
        arm._core = self._core.nominal
        return arm

    def __repr__(self):
        r = self.report
        return f"FittedArm5({self.nominal!r}, max angle {r.max_angle:.3g} rad, max offset {r.max_offset:.3g})"

    def ik(self, target, direction=None, *, plane=None, max_iterations=10, tol_rel=1e-12, tol_rad=1e-12, damping=1e-9,
           plane_tol=1e-7, extra_seeds=True) -> PolishedBranches:
        """Every closed-form branch of the nominal arm, polished on the exact chain.

        The target kinds of :meth:`Arm5.ik`, each with its own residual (``direction`` is the
        second positional argument here, ``plane`` keyword-only):

        * ``target`` (4,4) pose: the tool-line branches (``Arm5.ik(..., match_plane=False)``)
          polished on position and tool axis; those whose gripper plane is then within
          ``plane_tol`` rad of the pose's are polished on the whole pose (orientation up to
          the sign of x and y, as :meth:`Arm5.ik`), the others are reported as
          ``other_plane``.  On a real arm the nominal wrist twin (theta_4 + pi, -theta_5)
          generically reaches the tool line with another gripper plane.
        * ``target`` (3,) with ``direction`` (3,): the oriented tool line, the near-point
          branches (as ``Arm5.ik(target, direction=...)`` with only P_n2's near point).
        * ``target`` (3,) with ``direction`` and ``plane`` (normal (3,) or [n, d] (4,)): the
          pose with z = direction, x = the normal made orthogonal to it (as :meth:`Arm5.ik`).
        * ``target`` (3,) with ``plane`` only (eqs 96-101, the tool direction in the plane
          free): the branches of ``Arm5.ik(target, plane=...)`` polished on the tool point
          and on the tool and wrist axes lying in the plane (5 rows); orientation residual:
          the angle between the gripper plane's normal (x) and +-n.
        * ``target`` (3,) alone (touching a point): the branches of the nominal default
          wrist point polished on the position alone, by minimum-norm least-squares steps;
          orientation residual 0.

        Damped Gauss-Newton (at most ``max_iterations`` steps, initial damping ``damping``);
        converged when the position residual is <= ``tol_rel`` times the arm's size and the
        orientation residual <= ``tol_rad``.  Position + plane, tool-line and pose targets
        also polish extra seeds (position + plane: the nominal condition's folds; all: the
        reach-extended arm, corrected targets, fold partners, wrist twins; tool line and pose:
        the rings of a nearly straight wrist or of a wrist point near the base axis), kept
        only when they converge onto a new solution: they find the chain's roots that have no
        nominal branch nearby, at about 5-6x the time; ``extra_seeds=False`` polishes the
        nominal branches only.  Returns
        :class:`PolishedBranches`.
        """
        opts = (max_iterations, tol_rel, tol_rad, damping, plane_tol, _flag(extra_seeds, "extra_seeds"))
        if np.shape(target) == (4, 4):
            if direction is not None or plane is not None:
                raise ValueError("a (4,4) pose target carries its own plane and direction")
            return _polished(self._core.ik_pose(target, *opts))
        if np.shape(target) != (3,):
            raise ValueError(f"target: expected a pose (4,4), or a position (3,); got shape {np.shape(target)}")
        if direction is not None and plane is not None:
            return _polished(self._core.ik_direction_plane(target, direction, plane, *opts))
        if direction is not None:
            return _polished(self._core.ik_direction(target, direction, *opts))
        if plane is not None:
            return _polished(self._core.ik_plane(target, plane, *opts))
        return _polished(self._core.ik_position(target, *opts))

    def ik_batch(self, targets, *, plane=None, max_iterations=10, tol_rel=1e-12, tol_rad=1e-12, damping=1e-9,
                 plane_tol=1e-7, extra_seeds=True) -> dict:
        """Polished IK of N targets at once, GIL released, as :meth:`ik` (same options): a dict
        of arrays, entry for entry the single calls' answers.

        * ``targets`` (N,4,4) poses, or (N,3) positions alone: the 8 slots of a pose target
          (``labels``; slot k holds the first solution with that label, else the last seed):
          ``q`` (N,8,5) (NaN where a slot has no nominal branch), ``status`` (N,8) (-1 no
          branch, 0 converged, 1 lost, 2 duplicate, 3 other_plane), ``within_limits``,
          ``position_residual``, ``orientation_residual`` (N,8), ``branch`` (N,8) the label
          bits and ``count`` (N,) the filled slots.
        * ``targets`` (N,3) positions with ``plane`` (N,3) normals or (N,4) [n, d] (eqs
          96-101): every entry of ``ik(target, plane=...)`` in its order, K = 32 per target:
          ``q`` (N,32,5), ``status``, ``within_limits``, the residuals and ``branch`` (N,32)
          (the label bits, the root number in bits 4..), ``count`` (N,) the entries (the
          solutions are those with status 0).
        """
        opts = (max_iterations, tol_rel, tol_rad, damping, plane_tol, _flag(extra_seeds, "extra_seeds"))
        shape = np.shape(targets)
        if len(shape) == 3:
            if plane is not None:
                raise ValueError("a batch of (4,4) pose targets carries its own planes")
            return self._core.ik_batch(targets, *opts)
        if len(shape) != 2 or shape[1] != 3:
            raise ValueError("targets: expected poses (N,4,4), or positions (N,3) (with plane: normals (N,3) or "
                             f"[n, d] (N,4)); got shape {shape}")
        if plane is not None:
            return self._core.ik_plane_batch(targets, plane, *opts)
        return self._core.ik_position_batch(targets, *opts)


class FittedPanTilt(_Fitted):
    """A real pan-tilt head close to :class:`PanTilt`: the exact chain and the fitted nominal head.

    As :class:`FittedArm5` (same constructors, tolerances and ``report``), for a chain of two
    revolute joints (pan about +y through the origin, tilt about +x at (0, h, 0), the camera
    frame at home x = -e1, y = -e2, z = e3); the nominal (h, d2) are fitted.
    """

    _Core = FittedPanTiltCore
    _auto_pose = staticmethod(pan_tilt_base_pose)

    @property
    def nominal(self) -> PanTilt:
        """The fitted nominal :class:`PanTilt`."""
        head = PanTilt.__new__(PanTilt)
        head._core = self._core.nominal
        return head

    def __repr__(self):
        r = self.report
        return f"FittedPanTilt({self.nominal!r}, max angle {r.max_angle:.3g} rad, max offset {r.max_offset:.3g})"

    def ik(self, target, *, max_iterations=10, tol_rad=1e-12, damping=1e-9) -> PolishedBranches:
        """Both nominal branches (front, back) polished so that the exact chain's optical axis
        passes through ``target`` (3,), the target in front.  Residuals: the distance of the
        target from the optical axis and the angle between the axis and the target's
        direction; converged when the angle is <= ``tol_rad``."""
        return _polished(self._core.ik(target, max_iterations, 1e-12, tol_rad, damping, 1e-7, False))
