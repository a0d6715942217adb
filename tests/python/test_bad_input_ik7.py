"""Bad input of the 7R arm, the general spherical-wrist 6R arm and the solver recognition
(cgakin.ik.SrsArm, SphericalWristArm, for_chain, ChainIk).  Each probe must raise ValueError naming the value.  Counted by
test_bad_input_coverage.py."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin as cg

nan = np.nan
SRS = cg.ik.SrsArm()
SRS_T = SRS.fk(np.full(7, 0.3))
FIT = cg.ik.for_chain(cg.ik.UrArm().chain())
SW = cg.ik.SphericalWristArm(cg.ik.OpwArm().chain())
FAR = np.eye(4)
FAR[2, 3] = 9.0

BAD = {
    "SrsArm d_se 0": lambda: cg.ik.SrsArm(d_se=0.0),
    "SrsArm d_ew -0.4": lambda: cg.ik.SrsArm(d_ew=-0.4),
    "SrsArm d_wf nan": lambda: cg.ik.SrsArm(d_wf=nan),
    "SrsArm limits (6,)": lambda: cg.ik.SrsArm(limits=(np.zeros(6), np.ones(6))),
    "SrsArm limits lower > upper": lambda: cg.ik.SrsArm(limits=(np.ones(7), np.zeros(7))),
    "SrsArm.preset iiwa99": lambda: cg.ik.SrsArm.preset("iiwa99"),
    "SrsArm.fk q (6,)": lambda: SRS.fk(np.zeros(6)),
    "SrsArm.fk q nan": lambda: SRS.fk(np.full(7, nan)),
    "SrsArm.arm_angle q (7,1)": lambda: SRS.arm_angle(np.zeros((7, 1))),
    "SrsArm.ik scaled pose": lambda: SRS.ik(2.0 * SRS_T),
    "SrsArm.ik psi nan": lambda: SRS.ik(SRS_T, nan),
    "SrsArm.ik psi 'up'": lambda: SRS.ik(SRS_T, "up"),
    "SrsArm.ik (3,4)": lambda: SRS.ik(SRS_T[:3]),
    "SrsArm.ik_batch (4,4)": lambda: SRS.ik_batch(SRS_T),
    "SrsArm.ik_batch psi (3,) for 2 poses": lambda: SRS.ik_batch(np.array([SRS_T, SRS_T]), np.zeros(3)),
    "SrsArm.ik_batch psi inf": lambda: SRS.ik_batch(np.array([SRS_T]), np.inf),
    "SrsArm.ik_batch threads -1": lambda: SRS.ik_batch(np.array([SRS_T]), 0.0, threads=-1),
    "SrsArm.elbow_circle sheared": lambda: SRS.elbow_circle(SRS_T + np.eye(4) * [0.1, 0, 0, 0]),
    "SrsArm.elbow_circle_entity unreachable": lambda: SRS.elbow_circle_entity(FAR),
    "SrsArm.arm_angle_intervals unreachable": lambda: SRS.arm_angle_intervals(FAR),
    "SrsArm.arm_angle_intervals (4,)": lambda: SRS.arm_angle_intervals(np.zeros(4)),
    "SphericalWristArm UR5 chain": lambda: cg.ik.SphericalWristArm(cg.ik.UrArm().chain()),
    "SphericalWristArm None": lambda: cg.ik.SphericalWristArm(None),
    "SphericalWristArm tol -1": lambda: cg.ik.SphericalWristArm(cg.ik.OpwArm().chain(), tol=-1.0),
    "SphericalWristArm.why_not None": lambda: cg.ik.SphericalWristArm.why_not(None),
    "SphericalWristArm.ik scaled pose": lambda: SW.ik(2.0 * SW.fk(np.zeros(6))),
    "SphericalWristArm.ik (4,3)": lambda: SW.ik(np.zeros((4, 3))),
    "SphericalWristArm.ik_batch (4,4)": lambda: SW.ik_batch(np.eye(4)),
    "SphericalWristArm.fk q (5,)": lambda: SW.fk(np.zeros(5)),
    "for_chain two joints": lambda: cg.ik.for_chain(cg.Chain.from_dh([[0.3, 0, 0, 0], [0.2, 0, 0, 0]])),
    "for_chain tol 0": lambda: cg.ik.for_chain(cg.ik.UrArm().chain(), tol=0.0),
    "for_chain tol nan": lambda: cg.ik.for_chain(cg.ik.UrArm().chain(), tol=nan),
    "ChainIk.ik (3,3)": lambda: FIT.ik(np.eye(3)),
    "ChainIk.ik psi for a UR arm": lambda: FIT.ik(np.eye(4), psi=0.2),
    "ChainIk.ik_batch (4,4)": lambda: FIT.ik_batch(np.eye(4)),
    "ChainIk.ik scaled pose": lambda: FIT.ik(2.0 * FIT.fk(np.zeros(6))),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_value_error(name):
    with pytest.raises(ValueError):
        BAD[name]()
