"""Visual servoing of the UR5 (its URDF, a camera on tool0) on MuJoCo images: IBVS at the current
depth from ten random starts, the image error's decay against the law's prediction, the final
camera against the desired pose, and the two classical failures (the 180-degree roll for IBVS,
the dots leaving the image under PBVS).  Truths: the dots' true centres projected by MuJoCo's
camera, the scene's desired camera pose, the law's exponential decay e_k = (1 - lambda dt)^k e_0.
The other laws on the same starts: test_mujoco_servo_laws.py.  MuJoCo is required."""
import argparse
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.experiments import servo as ex  # noqa: E402
from cgakin.sim import servo_loop as sl  # noqa: E402
from cgakin.sim_mujoco import servo_ur5 as su  # noqa: E402

GAIN, DT = 2.5, 0.04          # lambda dt = 0.1 per step
STEPS = 62                    # stated: every start below 0.5 px within 62 steps (2.5 s)
TOL = 0.5
OPTS = su.UR5_OPTIONS


@pytest.fixture(scope="module")
def case():
    return su.ur5_case(1.0)


@pytest.fixture(scope="module")
def runs(case):
    starts = su.random_starts(case.sim, 10, seed=0)
    return [case.run(q, "current", STEPS, DT, GAIN, OPTS) for q in starts]


def _angle(R):
    return float(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))


def test_ibvs_converges_below_half_a_pixel_from_ten_random_starts(case, runs):
    assert len(runs) == 10
    for h in runs:
        k = sl.convergence_step(h, TOL)
        assert k is not None and k < STEPS, h.pixel_error[-5:]
        assert h.pixel_error[0] > 20.0                               # they start far
        assert h.true_pixel_error[-1] < TOL                          # the true centres too
        assert set(h.status) <= {"tracking", "saturated"}
        # the camera ends at the desired pose (the scene's, not the servo's).  Four dots seen with
        # a 56-degree lens pin a sideways shift coupled with a turn keeping the dots' centre only
        # weakly: 0.5 px allows a few mm and mrad
        T = h.camera[-1]
        D = case.desired_camera
        assert np.linalg.norm(T[:3, 3] - D[:3, 3]) < 6e-3
        assert _angle(T[:3, :3].T @ D[:3, :3]) < 0.02


def test_the_image_error_decays_as_the_law_predicts(runs):
    # IBVS at the current depth: e_{k+1} = (1 - lambda dt) e_k while not saturated (first order in dt);
    # measured on the dots found in the images, where the error is well above the noise
    ratios = []
    for h in runs:
        e = np.linalg.norm((h.uv - h.uv_desired[None]).reshape(len(h.t), -1), axis=1)
        for k in range(len(e) - 1):
            if h.status[k] == "tracking" and e[k] > 10.0:
                ratios.append(e[k + 1] / e[k])
    ratios = np.array(ratios)
    assert len(ratios) > 50
    assert abs(np.median(ratios) - (1 - GAIN * DT)) < 0.01
    assert np.abs(ratios - (1 - GAIN * DT)).max() < 0.05


def test_the_180_degree_roll_makes_ibvs_retreat_and_pbvs_turn(case):
    start = ex.roll_start(case)
    ibvs = case.run(start, "current", 100, DT, GAIN, OPTS)
    # Chaumette's conundrum: the dots move straight through the centre, so the camera backs away
    assert ibvs.distance.max() > 1.5 * case.sim.scene.standoff
    assert not (ibvs.pixel_error[-1] < TOL)
    pbvs = case.run(start, "pbvs", 100, DT, GAIN, OPTS)
    assert sl.convergence_step(pbvs, TOL) is not None
    assert pbvs.distance.max() < 1.05 * case.sim.scene.standoff       # it turns in place


def test_pbvs_loses_the_dots_from_a_start_where_ibvs_keeps_them(case):
    args = argparse.Namespace(seed=0, gain=GAIN, dt=DT, fail_steps=60, image_scale=1.0)
    start = ex.exit_start(case, args)
    pbvs = case.run(start, "pbvs", 100, DT, GAIN, OPTS)
    assert "lost_features" in pbvs.status
    k = pbvs.status.index("lost_features")
    assert not pbvs.visible[k].all()                                    # a dot was not found there
    # IBVS moves the dots along near-straight image paths: it keeps them, and converges (slowly:
    # the start is turned by ~2.4 rad about the optical axis, the rates saturate at 2 rad/s)
    ibvs = case.run(start, "current", 400, DT, GAIN, OPTS)
    assert "lost_features" not in ibvs.status and ibvs.visible.all()
    assert sl.convergence_step(ibvs, TOL) is not None
