"""The 7R arm with a spherical shoulder and wrist (the "SRS" arms: KUKA LBR iiwa) and
its closed-form IK by spheres at an arm angle (cgakin/ik/srs_arm.hpp).  Re-exported by
:mod:`cgakin.ik`."""
from __future__ import annotations

import numpy as np

from ._core import SrsArmCore
from ._ik_results import _batch, _branches

__all__ = ["SrsArm"]

# KUKA's data sheets (m): d_bs, d_se, d_ew, d_wf.  The iiwa 14 R820's are also the DH
# table of Faria et al., Mech. Mach. Theory 121 (2018), and the joint offsets of KUKA's
# and Drake's iiwa14 URDFs (0.1575 + 0.2025, 0.2045 + 0.2155, 0.1845 + 0.2155, 0.081 + 0.045).
_PRESETS = {
    "iiwa14": (0.360, 0.420, 0.400, 0.126),
    "iiwa7": (0.340, 0.400, 0.400, 0.126),
}


class SrsArm:
    """A 7R arm with a spherical shoulder and a spherical wrist (KUKA LBR iiwa 14 by default;
    :meth:`preset` ``"iiwa14"``, ``"iiwa7"``).

    The model is the iiwa's own (KUKA's and Drake's URDFs): world z up, all joints zero
    the arm upright; axes 1, 3, 5, 7 along z, axes 2 and 6 along y, axis 4 along -y; the
    shoulder S = (0, 0, d_bs) where axes 1-3 meet, the elbow d_se above it on axis 4,
    the wrist centre d_ew above that where axes 5-7 meet, the flange d_wf above the
    wrist centre with the world's axes.  ``limits``: (lower (7,), upper (7,)) rad,
    default the iiwa 14's (+-170, +-120, +-170, +-120, +-170, +-120, +-175 degrees).
    Lengths in any unit.

    The arm angle psi picks the elbow on the elbow circle, the meet of the shoulder
    sphere (S, d_se) and the wrist sphere (wrist centre, d_ew) (eq 25; see
    :meth:`elbow_circle`).  psi = 0: the elbow up, in the vertical plane through the
    shoulder and the wrist centre; psi turns right-handedly about the line from the
    shoulder to the wrist centre.  :meth:`ik` returns, for one psi, every branch (up
    to 8), labelled ``"q2+|q2-/q4+|q4-/q6+|q6-"`` (the signs of the shoulder, elbow
    and wrist pivots), angles in (-pi, pi].  Verdicts: ``"finite"``; ``"singular"``
    (the reason names the free joint: q1 when the elbow is on axis 1, q3 when the
    arm is stretched, q5 when axes 5 and 7 coincide; the representative 0 is
    returned); ``"unreachable"`` (the spheres do not meet).  With the wrist centre on
    axis 1 psi is measured from the base x axis (reason says so; verdict finite).
    """

    def __init__(self, d_bs=0.360, d_se=0.420, d_ew=0.400, d_wf=0.126, limits=None):
        lower, upper = limits if limits is not None else (None, None)
        self._core = SrsArmCore(float(d_bs), float(d_se), float(d_ew), float(d_wf), lower, upper)

    @classmethod
    def preset(cls, name: str, limits=None) -> "SrsArm":
        """The arm of KUKA's data sheet ``name`` ("iiwa14": LBR iiwa 14 R820, "iiwa7": LBR iiwa 7 R800)."""
        if name not in _PRESETS:
            raise ValueError(f"name: expected one of {sorted(_PRESETS)}, got {name!r}")
        return cls(*_PRESETS[name], limits=limits)

    @property
    def parameters(self) -> dict:
        """d_bs, d_se, d_ew, d_wf: base to shoulder, shoulder to elbow, elbow to wrist centre, wrist centre to flange."""
        return dict(zip(("d_bs", "d_se", "d_ew", "d_wf"), self._core.parameters))

    @property
    def limits(self):
        """(lower (7,), upper (7,)) joint limits in rad, new arrays."""
        return np.array(self._core.lower), np.array(self._core.upper)

    def __repr__(self):
        return "SrsArm(" + ", ".join(f"{k}={v}" for k, v in self.parameters.items()) + ")"

    def __reduce__(self):
        return (_make_srs, (self._core.parameters, self.limits))

    def fk(self, q) -> np.ndarray:
        """Flange pose: q (7,) -> (4,4), or (N,7) -> (N,4,4)."""
        return self._core.fk(q)

    def arm_angle(self, q):
        """The arm angle psi (rad, (-pi, pi]) of q (7,) -> float, or (N,7) -> (N,): where its
        elbow lies on the elbow circle of its own flange pose (0 for a stretched arm)."""
        return self._core.arm_angle(q)

    def elbow_circle(self, pose) -> dict:
        """The elbow circle of a (4,4) flange pose: ``centre`` (3,), ``normal`` (3,) (unit, from
        the shoulder to the wrist centre), ``radius``, ``reference`` (3,) (the unit direction of
        psi = 0 from the centre), ``real`` (False: the spheres do not meet; then the radius is
        0 and there is no elbow) and ``reference_from_x`` (the wrist centre on axis 1)."""
        return self._core.elbow_circle(pose)

    def elbow_circle_entity(self, pose):
        """The elbow circle as the conformal meet S_s ^ S_w of the shoulder and wrist spheres
        (eq 25), a :class:`cgakin.Multivector` (IPNS).  ValueError if they do not meet."""
        return self._core.elbow_circle_entity(pose)

    def chain(self):
        """The arm as a :class:`cgakin.Chain` (its seven axis lines at home): the same fk."""
        return self._core.chain()

    def ik(self, pose, psi=0.0):
        """Every branch of a (4,4) flange pose at the arm angle ``psi`` (rad): an
        :class:`cgakin.ik.IkBranches` with (k, 7) solutions."""
        return _branches(self._core.ik(pose, float(psi)))

    def ik_batch(self, poses, psi=0.0, threads: int = 1):
        """IK of N poses (N,4,4) at ``psi`` (a number, or (N,) one per pose), GIL released: an
        :class:`cgakin.ik.IkBatch` with 8 fixed slots (slot = 4 q2- + 2 q4- + q6-).
        ``threads``: how many threads share the poses (0: one per core; the same answers)."""
        return _batch(self._core.ik_batch(poses, psi, int(threads)))

    def arm_angle_intervals(self, pose) -> dict:
        """For each branch label, the arm angles at which that branch keeps all seven joints
        within the limits: a (k, 2) array of closed intervals [lo, hi] in [-pi, pi], sorted
        (k = 0: never; [[-pi, pi]]: always; an interval ending at pi and one starting at -pi
        are one arc across pi).  The boundaries are exact: each joint angle is a ratio of
        terms linear in sin psi and cos psi (Shimizu et al. 2008), so a limit is met where
        a sin psi + b cos psi + c = 0.  ValueError if the pose is unreachable."""
        return self._core.arm_angle_intervals(pose)


def _make_srs(params, limits):
    return SrsArm(*params, limits=limits)
