"""Every law on the same ten random starts of the UR5 on MuJoCo images (cgakin.sim_mujoco.servo_ur5):
IBVS with the interaction at the desired depth and at the mean of both, and PBVS by the error
motor (its pose by PnP of the dots found), each below 0.5 px within a stated number of steps;
IBVS at the current depth is in test_mujoco_servo.py.  Truths: the true dot centres' projections
and the scene's desired camera.  MuJoCo is required."""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.sim import servo_loop as sl  # noqa: E402
from cgakin.sim_mujoco import servo_ur5 as su  # noqa: E402

GAIN, DT, TOL = 2.5, 0.04, 0.5
STEPS = {"desired": 62, "mean": 62, "pbvs": 62}   # stated: every start below 0.5 px within these (2.5 s)


@pytest.fixture(scope="module")
def case():
    return su.ur5_case(1.0)


@pytest.fixture(scope="module")
def starts(case):
    return su.random_starts(case.sim, 10, seed=0)      # the starts of test_mujoco_servo.py


@pytest.mark.parametrize("law", sorted(STEPS))
def test_every_law_converges_from_the_same_ten_starts(case, starts, law):
    assert len(starts) == 10
    worst = 0
    for q in starts:
        h = case.run(q, law, STEPS[law], DT, GAIN, su.UR5_OPTIONS)
        k = sl.convergence_step(h, TOL)
        assert k is not None, (law, h.pixel_error[-5:])
        worst = max(worst, k)
        assert h.true_pixel_error[-1] < TOL
        assert "lost_features" not in h.status and "limited" not in h.status
        D = case.desired_camera
        assert np.linalg.norm(h.camera[-1][:3, 3] - D[:3, 3]) < 6e-3
    assert worst < STEPS[law]
