"""The 6R arms with closed-form IK by spheres: the UR-type arm (cgakin/ik/ur_arm.hpp)
and the ortho-parallel spherical-wrist arm (cgakin/ik/opw_arm.hpp).  Re-exported by
:mod:`cgakin.ik`."""
from __future__ import annotations

import numpy as np

from ._core import OpwArmCore, UrArmCore
from ._ik_results import _batch, _branches

__all__ = ["UrArm", "OpwArm", "SphericalWristArm"]

# Universal Robots' published standard DH tables (m): d1, a2, a3, d4, d5, d6.
_PRESETS = {
    "ur3": (0.1519, -0.24365, -0.21325, 0.11235, 0.08535, 0.0819),
    "ur5": (0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823),
    "ur10": (0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922),
    "ur3e": (0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921),
    "ur5e": (0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996),
    "ur10e": (0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655),
}


class UrArm:
    """A Universal-Robots-type 6R arm: three parallel middle axes and an offset wrist.

    The model is UR's standard Denavit-Hartenberg table, A_i = Rz(q_i) Tz(d_i)
    Tx(a_i) Rx(alpha_i) with alpha = (pi/2, 0, 0, pi/2, -pi/2, 0), a = (0, a2, a3, 0,
    0, 0), d = (d1, 0, 0, d4, d5, d6); :meth:`fk` is the flange pose A_1 ... A_6.
    Defaults: the UR5 (CB3); :meth:`preset` gives ``"ur3"``, ``"ur5"``, ``"ur10"``
    and the e-series ``"ur3e"``, ``"ur5e"``, ``"ur10e"``.  ``limits``: (lower (6,),
    upper (6,)) rad, default UR's [-2 pi, 2 pi].  Lengths in any unit (the
    tolerances scale with the arm).

    :meth:`ik` solves by spheres (the header ur_arm.hpp has the construction): the
    wrist point p5 = p - d6 a; the shoulder angle from the point pair of planes
    tangent to the cylinder of radius |d4| through p5; the wrist from the tool
    axes on the shoulder normal; the elbow from the meet of the spheres of radii
    |a2| and |a3| in the arm plane (the paper's P_n1, eq 85).  Every branch (up to
    8), labelled ``"left|right/up|down/up|down"`` (shoulder / wrist: sign of sin q5 /
    elbow: sign of q3), angles in (-pi, pi] (with UR's +-2 pi limits q +- 2 pi is the
    same branch).  Verdicts: ``"finite"``; ``"tangent"`` (the two shoulders or two
    elbows coincide, the reason says which); ``"singular"`` (sin q5 = 0: q6 is
    free, those branches carry the representative q6 = 0); ``"unreachable"`` (the
    wrist point inside the shoulder cylinder, or the elbow spheres do not meet).
    """

    def __init__(self, d1=0.089159, a2=-0.425, a3=-0.39225, d4=0.10915, d5=0.09465, d6=0.0823, limits=None):
        lower, upper = limits if limits is not None else (None, None)
        self._core = UrArmCore(float(d1), float(a2), float(a3), float(d4), float(d5), float(d6), lower, upper)
        self._limits = limits

    @classmethod
    def preset(cls, name: str, limits=None) -> "UrArm":
        """The arm of UR's published DH table ``name`` ("ur3", "ur5", "ur10", "ur3e", "ur5e", "ur10e")."""
        if name not in _PRESETS:
            raise ValueError(f"name: expected one of {sorted(_PRESETS)}, got {name!r}")
        return cls(*_PRESETS[name], limits=limits)

    @property
    def parameters(self) -> dict:
        """d1, a2, a3, d4, d5, d6: the DH lengths."""
        return dict(zip(("d1", "a2", "a3", "d4", "d5", "d6"), self._core.parameters))

    @property
    def limits(self):
        """(lower (6,), upper (6,)) joint limits in rad, new arrays."""
        return np.array(self._core.lower), np.array(self._core.upper)

    def __repr__(self):
        p = self.parameters
        return "UrArm(" + ", ".join(f"{k}={v}" for k, v in p.items()) + ")"

    def __reduce__(self):
        return (_make_ur, (self._core.parameters, self.limits))

    def fk(self, q) -> np.ndarray:
        """Flange pose: q (6,) -> (4,4), or (N,6) -> (N,4,4)."""
        return self._core.fk(q)

    def chain(self):
        """The arm as a :class:`cgakin.Chain` (the DH table through ``chain_from_dh``): the
        same fk, with the line Jacobian of eqs (71)-(73)."""
        return self._core.chain()

    def ik(self, pose):
        """Every branch of a (4,4) flange pose: an :class:`cgakin.ik.IkBranches`."""
        return _branches(self._core.ik(pose))

    def ik_batch(self, poses, threads: int = 1):
        """IK of N poses (N,4,4), GIL released: an :class:`cgakin.ik.IkBatch` with 8 fixed
        slots (slot = 4 shoulder + 2 wrist + elbow, labels as :meth:`ik`).  ``threads``: how
        many threads share the poses (0: one per core; the answers are the same)."""
        return _batch(self._core.ik_batch(poses, int(threads)))


def _make_ur(params, limits):
    return UrArm(*params, limits=limits)


# Published OPW tables (m): a1, a2, b, c1, c2, c3, c4 (the opw_kinematics package's).
_OPW_PRESETS = {
    "kuka_kr6_r700": (0.025, -0.035, 0.0, 0.400, 0.315, 0.365, 0.080),
    "abb_irb2400": (0.100, -0.135, 0.0, 0.615, 0.705, 0.755, 0.085),
}


class OpwArm:
    """An ortho-parallel 6R arm with a spherical wrist (KUKA, ABB, Fanuc, Staubli...),
    by its seven OPW parameters ``a1, a2, b, c1, c2, c3, c4`` (Brandstotter et al.
    2014; default the KUKA KR 6 R700; :meth:`preset` ``"kuka_kr6_r700"``,
    ``"abb_irb2400"``).  World z up; all joints zero is the arm upright: axis 1 z
    through the origin, axes 2 and 3 y through (a1, 0, c1) and (a1, 0, c1 + c2),
    axes 4 and 6 z and axis 5 y through the wrist centre (a1 + a2, b, c1 + c2 +
    c3), the flange c4 above it with the world's axes.  (A controller's zeros and
    signs may differ per robot: q_robot = sign q + offset.)  ``limits`` default
    [-pi, pi].

    :meth:`ik`: the wrist centre c = p - c4 a; the shoulder from the point pair of
    the planes through c tangent to the cylinder |b|; the elbow from the spheres
    c2 around joint 2 and sqrt(a2^2 + c3^2) around c met in the arm plane (eq 85);
    the wrist as the Euler angles z-y-z of the rest.  Labels
    ``"front|back/up|down/+|-"``.  Verdicts as :class:`UrArm`, with the singular
    reasons "axes 4 and 6 coincide" (sin q5 = 0: q4 free, the representative 0)
    and "the wrist centre on axis 1" (q1 free, the representative 0).
    """

    def __init__(self, a1=0.025, a2=-0.035, b=0.0, c1=0.400, c2=0.315, c3=0.365, c4=0.080, limits=None):
        lower, upper = limits if limits is not None else (None, None)
        self._core = OpwArmCore(float(a1), float(a2), float(b), float(c1), float(c2), float(c3), float(c4), lower,
                                upper)

    @classmethod
    def preset(cls, name: str, limits=None) -> "OpwArm":
        """The arm of a published OPW table ``name`` ("kuka_kr6_r700", "abb_irb2400")."""
        if name not in _OPW_PRESETS:
            raise ValueError(f"name: expected one of {sorted(_OPW_PRESETS)}, got {name!r}")
        return cls(*_OPW_PRESETS[name], limits=limits)

    @property
    def parameters(self) -> dict:
        """a1, a2, b, c1, c2, c3, c4: the OPW parameters."""
        return dict(zip(("a1", "a2", "b", "c1", "c2", "c3", "c4"), self._core.parameters))

    @property
    def limits(self):
        """(lower (6,), upper (6,)) joint limits in rad, new arrays."""
        return np.array(self._core.lower), np.array(self._core.upper)

    def __repr__(self):
        return "OpwArm(" + ", ".join(f"{k}={v}" for k, v in self.parameters.items()) + ")"

    def __reduce__(self):
        return (_make_opw, (self._core.parameters, self.limits))

    def fk(self, q) -> np.ndarray:
        """Flange pose: q (6,) -> (4,4), or (N,6) -> (N,4,4)."""
        return self._core.fk(q)

    def chain(self):
        """The arm as a :class:`cgakin.Chain` (its six axis lines at home): the same fk."""
        return self._core.chain()

    def ik(self, pose):
        """Every branch of a (4,4) flange pose: an :class:`cgakin.ik.IkBranches`."""
        return _branches(self._core.ik(pose))

    def ik_batch(self, poses, threads: int = 1):
        """IK of N poses (N,4,4), GIL released: an :class:`cgakin.ik.IkBatch` with 8 fixed
        slots (slot = 4 back + 2 elbow down + wrist -).  ``threads``: as :meth:`UrArm.ik_batch`."""
        return _batch(self._core.ik_batch(poses, int(threads)))


def _make_opw(params, limits):
    return OpwArm(*params, limits=limits)


class SphericalWristArm:
    """Any 6R chain whose last three axes meet in a point (a spherical wrist), solved in closed
    form when its first three place that point so: axes 1 and 2 meet (``shoulder ==
    "point"``: PUMA-like) or axes 2 and 3 are parallel (``"planar_elbow"``: most industrial
    arms), with any offsets and any angles between the axes (cgakin/ik/spherical_wrist.hpp).

    Built from a :class:`cgakin.Chain` (a URDF's, say) and answering in its joint angles and
    frames: the target's wrist centre (the centre of the wrist's sphere), then joints 1-3 by
    the circle of the wrist centre about axis 3 met with the sphere about the shoulder point
    (or the cylinder about axis 2), then the wrist by the cones of axes 4 and 5.  Up to 8
    branches labelled ``"s1|s2/e1|e2/w1|w2"`` (the roots of the shoulder, elbow and wrist
    steps); verdicts ``"finite"``, ``"tangent"`` (two roots coincide), ``"singular"`` (the
    wrist centre on axis 1: q1 free; axes 4 and 6 in line: q4 free; the representative 0),
    ``"unreachable"`` (the reason says whether the position or the orientation).  ``tol``:
    how exactly the axes must meet (relative to the arm's size).  ValueError naming the
    reason for a chain of another kind (:meth:`why_not`).
    """

    def __init__(self, chain, tol: float = 1e-9):
        from ._core import SphericalWristArmCore

        self._chain, self._tol = chain, float(tol)
        self._core = SphericalWristArmCore(chain, float(tol))

    @staticmethod
    def why_not(chain, tol: float = 1e-9) -> str:
        """Why ``chain`` is not of this kind, or ``""`` if it is."""
        from ._core import SphericalWristArmCore

        return SphericalWristArmCore.why_not(chain, float(tol))

    @property
    def shoulder(self) -> str:
        """``"point"`` (axes 1 and 2 meet) or ``"planar_elbow"`` (axes 2 and 3 parallel)."""
        return self._core.shoulder

    @property
    def wrist_centre(self) -> np.ndarray:
        """The wrist centre at q = 0 (3,), where axes 4-6 meet."""
        return self._core.wrist_centre

    @property
    def parameters(self) -> dict:
        """The kind, the home wrist centre and the chain's size (the scale of the tolerances)."""
        return {"shoulder": self.shoulder, "wrist_centre": self.wrist_centre.tolist(), "size": self._core.size}

    @property
    def limits(self):
        """(lower (6,), upper (6,)): the chain's joint limits, new arrays."""
        return np.array(self._chain.lower), np.array(self._chain.upper)

    def __repr__(self):
        return f"SphericalWristArm(shoulder={self.shoulder!r}, wrist_centre={self.wrist_centre.round(6).tolist()})"

    def __reduce__(self):
        return (SphericalWristArm, (self._chain, self._tol))

    def chain(self):
        """The chain (whose fk this solver inverts)."""
        return self._chain

    def fk(self, q) -> np.ndarray:
        """Tip pose: q (6,) -> (4,4), or (N,6) -> (N,4,4) (the chain's fk)."""
        return self._core.fk(q)

    def ik(self, pose):
        """Every branch of a (4,4) tip pose: an :class:`cgakin.ik.IkBranches`."""
        return _branches(self._core.ik(pose))

    def ik_batch(self, poses, threads: int = 1):
        """IK of N poses (N,4,4), GIL released: an :class:`cgakin.ik.IkBatch` with 8 fixed slots
        (slot = 4 s2 + 2 e2 + w2).  ``threads``: as :meth:`UrArm.ik_batch`."""
        return _batch(self._core.ik_batch(poses, int(threads)))
