"""The UR-type 6R arm (cgakin/ik/ur_arm.hpp): closed-form IK by spheres for
Universal Robots arms.  Re-exported by :mod:`cgakin.ik`."""
from __future__ import annotations

import numpy as np

from ._core import UrArmCore
from ._ik_results import _batch, _branches

__all__ = ["UrArm"]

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

    def ik_batch(self, poses):
        """IK of N poses (N,4,4), GIL released: an :class:`cgakin.ik.IkBatch` with 8 fixed
        slots (slot = 4 shoulder + 2 wrist + elbow, labels as :meth:`ik`)."""
        return _batch(self._core.ik_batch(poses))


def _make_ur(params, limits):
    return UrArm(*params, limits=limits)
