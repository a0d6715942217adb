"""A moving target on the UR5 in MuJoCo: the dot plate on a circle of 40 mm radius at 20 mm/s in
its own plane, IBVS at the current depth without and with the feed-forward of the error rate
estimated by finite differences (cgakin.sim.servo_loop.FeatureRate) or by the constant-velocity
Kalman filter (KalmanFeatureRate on cgakin.control.ConstantVelocityKalman).  Truths: the true dot centres'
projections, and the lag f v / (Z lambda) of a proportional law.  MuJoCo is required."""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.experiments import servo as ex  # noqa: E402
from cgakin.sim import servo_loop as sl  # noqa: E402
from cgakin.sim_mujoco import servo_ur5 as su  # noqa: E402

GAIN, DT = 2.5, 0.04
RADIUS, OMEGA = 0.04, 0.5        # 20 mm/s
STEPS = 150                      # 6 s; the steady error is taken over the last 3 s
# stated: the steady error with feed-forward under 1 px of pixel noise (measured 3.1 / 2.7 px)
NOISY_BOUND_PX = {"difference": 4.0, "kalman": 3.5}


@pytest.fixture(scope="module")
def case():
    c = su.ur5_case(1.0)
    c.sim.path = sl.circle_path(c.sim.scene.target_pose, RADIUS, OMEGA)
    return c


def _run(case, noise, kind):
    est = ex.feedforward_estimator(kind, noise, 300.0)
    return case.run(case.sim.q_desired, "current", STEPS, DT, GAIN, su.UR5_OPTIONS, pixel_noise=noise, seed=0,
                    feedforward=est)


def test_without_feed_forward_the_arm_lags_by_the_predicted_amount(case):
    h = _run(case, 0.0, "none")
    f, Z = 300.0, case.sim.scene.standoff
    predicted = f * RADIUS * OMEGA / (Z * GAIN)      # 6.9 px
    steady = h.true_pixel_error[STEPS // 2:]
    assert abs(np.median(steady) - predicted) < 0.1 * predicted


@pytest.mark.parametrize("kind", ["difference", "kalman"])
def test_with_feed_forward_the_steady_error_is_below_a_pixel(case, kind):
    h = _run(case, 0.0, kind)
    assert h.true_pixel_error[STEPS // 2:].max() < 1.0
    assert set(h.status[STEPS // 2:]) == {"tracking"}


def test_with_one_pixel_of_noise_the_feed_forward_stays_within_its_bound(case):
    lag = _run(case, 1.0, "none")
    e_lag = lag.true_pixel_error[STEPS // 2:]
    for kind in ("difference", "kalman"):
        e_ff = _run(case, 1.0, kind).true_pixel_error[STEPS // 2:]
        assert e_ff.max() < NOISY_BOUND_PX[kind], kind
        assert np.mean(e_ff) < 0.5 * np.mean(e_lag), kind


def test_the_experiment_writes_its_figures_and_numbers(tmp_path):
    import json

    from cgakin.experiments import main

    argv = ["servo", "--starts", "1", "--steps", "30", "--fail-steps", "20", "--track-time", "1",
            "--image-scale", "0.5", "--out", str(tmp_path)]
    assert main(argv) == 0
    for name in ("servo_image", "servo_error", "servo_camera_path", "servo_rates", "servo_failures", "servo_moving",
                 "servo_scene"):
        assert (tmp_path / f"{name}.png").stat().st_size > 20_000
    out = json.loads((tmp_path / "results.json").read_text())
    assert out["image_size"] == [160, 120] and out["starts"] == 1
    for plant in ("free", "ur5"):
        assert set(out[plant]["laws"]) == {"current", "desired", "mean", "pbvs"}
        assert out[plant]["laws"]["current"]["runs"] == 1
        assert "lost_features" in out[plant]["pbvs_exit"]["pbvs"]["statuses"]
    assert set(out["moving"]["runs"]) == {f"{ff}_noise{n}" for ff in ("none", "difference", "kalman") for n in (0, 1)}
