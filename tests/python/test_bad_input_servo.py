"""Bad input of visual servoing (cgakin.control.VisualServo, VisualServoOptions, motor_twist, twist_pose).  Each probe
must raise ValueError naming the value.  Counted by test_bad_input_coverage.py."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin as cg
from cgakin.control import VisualServo, VisualServoOptions, motor_twist, point_feature_rates, twist_pose

nan = np.nan
ARM = cg.ik.UrArm().chain()
FREE = VisualServo.free_camera()
HAND = VisualServo.eye_in_hand(ARM, np.eye(4))
P = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]])
Z = np.ones(4)
Q = np.full(6, 0.3)
SHEARED = np.eye(4)
SHEARED[0, 1] = 0.5

BAD = {
    "VisualServoOptions gain 0": lambda: VisualServoOptions(gain=0.0),
    "VisualServoOptions gain nan": lambda: VisualServo.free_camera(VisualServoOptions(gain=nan)),
    "VisualServoOptions interaction 'average'": lambda: VisualServoOptions(interaction="average"),
    "VisualServoOptions max_rate (2,) for a free camera": lambda: VisualServo.free_camera(VisualServoOptions(max_rate=[1, 2])),
    "VisualServoOptions max_rate -1": lambda: VisualServo.free_camera(VisualServoOptions(max_rate=-np.ones(6))),
    "VisualServoOptions pinv_threshold 1": lambda: VisualServo.free_camera(VisualServoOptions(pinv_threshold=1.0)),
    "VisualServoOptions damping -1": lambda: VisualServo.free_camera(VisualServoOptions(damping=-1.0)),
    "VisualServoOptions band 0.5": lambda: VisualServo.free_camera(VisualServoOptions(limit_avoidance_band=0.5)),
    "VisualServoOptions min_points 0": lambda: VisualServo.free_camera(VisualServoOptions(min_points=0)),
    "VisualServo.eye_in_hand sheared camera": lambda: VisualServo.eye_in_hand(ARM, SHEARED),
    "VisualServo.eye_in_hand camera (3,4)": lambda: VisualServo.eye_in_hand(ARM, np.eye(4)[:3]),
    "VisualServo.eye_to_hand camera nan": lambda: VisualServo.eye_to_hand(ARM, np.full((4, 4), nan)),
    "VisualServo.free_camera options 'fast'": lambda: VisualServo.free_camera("fast"),
    "VisualServo.eye_in_hand chain None": lambda: VisualServo.eye_in_hand(None, np.eye(4)),
    "VisualServo.ibvs points (4,3)": lambda: FREE.ibvs(None, np.zeros((4, 3)), Z, P, Z, dt=0.1),
    "VisualServo.ibvs desired (3,2)": lambda: FREE.ibvs(None, P, Z, P[:3], Z, dt=0.1),
    "VisualServo.ibvs depth 0": lambda: FREE.ibvs(None, P, np.zeros(4), P, Z, dt=0.1),
    "VisualServo.ibvs desired depth nan": lambda: FREE.ibvs(None, P, Z, P, np.full(4, nan), dt=0.1),
    "VisualServo.ibvs depths (3,)": lambda: FREE.ibvs(None, P, Z[:3], P, Z, dt=0.1),
    "VisualServo.ibvs point nan": lambda: FREE.ibvs(None, P * nan, Z, P, Z, dt=0.1),
    "VisualServo.ibvs dt 0": lambda: FREE.ibvs(None, P, Z, P, Z, dt=0.0),
    "VisualServo.ibvs q for a free camera": lambda: FREE.ibvs(np.zeros(6), P, Z, P, Z, dt=0.1),
    "VisualServo.ibvs q (5,)": lambda: HAND.ibvs(np.zeros(5), P, Z, P, Z, dt=0.1),
    "VisualServo.ibvs q None for a chain": lambda: HAND.ibvs(None, P, Z, P, Z, dt=0.1),
    "VisualServo.ibvs visible (3,)": lambda: FREE.ibvs(None, P, Z, P, Z, dt=0.1, visible=[True] * 3),
    "VisualServo.ibvs error_rate (4,)": lambda: FREE.ibvs(None, P, Z, P, Z, dt=0.1, error_rate=np.zeros(4)),
    "VisualServo.ibvs error_rate inf": lambda: FREE.ibvs(None, P, Z, P, Z, dt=0.1, error_rate=np.full(8, np.inf)),
    "VisualServo.ibvs no points": lambda: FREE.ibvs(None, np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0), dt=0.1),
    "VisualServo.pbvs target sheared": lambda: FREE.pbvs(None, SHEARED, np.eye(4), dt=0.1),
    "VisualServo.pbvs desired (4,)": lambda: FREE.pbvs(None, np.eye(4), np.zeros(4), dt=0.1),
    "VisualServo.pbvs dt -1": lambda: HAND.pbvs(Q, np.eye(4), np.eye(4), dt=-1.0),
    "VisualServo.pbvs error_rate (3,)": lambda: FREE.pbvs(None, np.eye(4), np.eye(4), dt=0.1, error_rate=np.zeros(3)),
    "VisualServo.camera_pose q nan": lambda: HAND.camera_pose(np.full(6, nan)),
    "point_feature_rates velocities (4,2)": lambda: point_feature_rates(P, Z, np.zeros((4, 2))),
    "point_feature_rates depth -1": lambda: point_feature_rates(P, -Z, np.zeros((4, 3))),
    "point_feature_rates velocity nan": lambda: point_feature_rates(P, Z, np.full((4, 3), nan)),
    "point_feature_rates depths (2,)": lambda: point_feature_rates(P, Z[:2], np.zeros((4, 3))),
    "motor_twist (3,3)": lambda: motor_twist(np.eye(3)),
    "motor_twist sheared": lambda: motor_twist(SHEARED),
    "twist_pose (5,)": lambda: twist_pose(np.zeros(5)),
    "twist_pose nan": lambda: twist_pose(np.full(6, nan)),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_value_error(name):
    with pytest.raises(ValueError):
        BAD[name]()
