"""Visual servoing of a free camera on our renderer (cgakin.sim.servo_loop.FreeCameraSim, the
renderer's blur and sensor noise): every law from the same ten random starts below 0.5 px within
a stated number of steps, the 180-degree roll (IBVS at the current depth retreats, at the desired
depth advances; PBVS turns in place), a PBVS start that loses the dots, and the finite-difference
feed-forward on a moving target.  Truths: the true dot centres' projections, the desired camera
pose, the lag f v / (Z lambda) of a proportional law on a target moving at v."""
import argparse

import numpy as np
import pytest

from cgakin.control import point_feature_rates
from cgakin.experiments import servo as ex
from cgakin.sim import servo_loop as sl

GAIN, DT, TOL = 2.5, 0.04, 0.5
STEPS = 62                     # stated: every law, every start, below 0.5 px within 62 steps (2.5 s)


@pytest.fixture(scope="module")
def case():
    return sl.free_camera_case(0.75)            # 240 x 180, f = 225 px: a quicker render


@pytest.fixture(scope="module")
def starts(case):
    poses, _ = sl.random_camera_poses(case.desired_camera, case.sim.camera(), case.sim.target, case.sim.target_pose(),
                                      10, seed=0)
    return poses


@pytest.mark.parametrize("law", sl.LAWS)
def test_every_law_converges_from_ten_random_starts(case, starts, law):
    assert len(starts) == 10
    for T in starts:
        h = case.run(T, law, STEPS, DT, GAIN)
        assert sl.convergence_step(h, TOL) is not None, (law, h.pixel_error[-5:])
        assert h.pixel_error[0] > 20.0 and h.true_pixel_error[-1] < TOL
        assert set(h.status) == {"tracking"}
        assert np.linalg.norm(h.camera[-1][:3, 3] - case.desired_camera[:3, 3]) < 6e-3


def test_the_180_degree_roll(case):
    start = ex.roll_start(case)
    runs = {law: case.run(start, law, 100, DT, GAIN) for law in sl.LAWS}
    d = case.sim.target.points_in(np.eye(4))  # noqa: F841  (the plate is the world frame)
    standoff = -case.desired_camera[2, 3]
    # current: the camera backs away along its axis; desired: it advances until the dots leave
    assert runs["current"].distance.max() > 2 * standoff and not (runs["current"].pixel_error[-1] < TOL)
    assert runs["desired"].distance.min() < 0.5 * standoff and "lost_features" in runs["desired"].status
    # PBVS turns about the optical axis, staying at the standoff
    assert sl.convergence_step(runs["pbvs"], TOL) is not None
    assert abs(runs["pbvs"].distance - standoff).max() < 0.01


def test_pbvs_loses_the_dots_where_ibvs_keeps_them(case):
    start = ex.exit_start(case, argparse.Namespace(seed=0, gain=GAIN, dt=DT, fail_steps=100, image_scale=0.75))
    pbvs = case.run(start, "pbvs", 60, DT, GAIN)
    assert "lost_features" in pbvs.status and pbvs.visible[0].all()
    ibvs = case.run(start, "current", 150, DT, GAIN)
    assert ibvs.visible.all() and sl.convergence_step(ibvs, TOL) is not None


def test_the_feed_forward_removes_the_lag_on_a_moving_target():
    radius, omega = 0.04, 0.5                        # 20 mm/s on a circle in the plate's plane
    case = sl.free_camera_case(1.0, target_path=sl.circle_path(np.eye(4), radius, omega), noise_sigma=0.0)
    T0 = case.desired_camera
    lag = case.run(T0, "current", 150, DT, GAIN)
    est = sl.FeatureRate(0.0)
    ff = case.run(T0, "current", 150, DT, GAIN, feedforward=est)
    # the estimate against point_feature_rates of the dots' true velocity in the camera, at the
    # middle of the last difference (the circle's velocity turns by omega dt / 2 = 0.01 rad there)
    t = ff.t[-1] - DT / 2
    v_world = radius * omega * np.array([-np.sin(omega * t), np.cos(omega * t), 0.0])
    R_cw = ff.camera[-1][:3, :3].T
    p = case.sim.target.points_in(np.linalg.inv(ff.camera[-1]) @ ff.target[-1])
    truth = point_feature_rates(p[:, :2] / p[:, 2:], p[:, 2], np.tile(R_cw @ v_world, (4, 1)))
    assert np.linalg.norm(est.rate - truth) < 0.05 * np.linalg.norm(truth)      # measured 2 %
    # a proportional law lags by the dots' image speed over lambda: f v / (Z lambda)
    predicted = 300.0 * radius * omega / (-T0[2, 3] * GAIN)
    steady = lag.true_pixel_error[75:]
    assert abs(np.median(steady) - predicted) < 0.1 * predicted
    assert ff.true_pixel_error[75:].max() < 1.0 < 0.5 * predicted


def test_the_loop_is_the_same_in_millimetres():
    # the same scene, start and law with every length in mm: the same images, so the same dots at
    # every step (the law's translation comes out in mm/s, its rotation unchanged)
    from cgakin.control import VisualServo, VisualServoOptions
    from cgakin.sim import servo_features as sf

    runs = []
    for unit in (1.0, 1000.0):
        t = sf.DotTarget(centres=sf.DotTarget().centres * unit, radii=sf.DotTarget().radii * unit,
                         plate_half=0.09 * unit)
        sim = sl.FreeCameraSim(sl.scaled_camera(0.75), target=t)
        T_des = np.eye(4)
        T_des[2, 3] = -0.35 * unit
        sim.reset(T_des)
        uv, vis = sf.DotTracker(t).update(sim.render())
        goal = sf.dot_pose(sim.camera(), t, uv, vis)
        start = T_des @ sl.twist_pose([0.03 * unit, -0.02 * unit, -0.05 * unit, 0.1, -0.1, 0.3])
        sim.reset(start)
        servo = VisualServo.free_camera(VisualServoOptions(gain=GAIN))
        runs.append(sl.run_servo(sim, servo, "current", uv, goal, 40, DT))
    m, mm = runs
    assert m.pixel_error[0] > 20 and m.pixel_error[-1] < 1.0
    assert np.abs(m.uv - mm.uv).max() < 0.01                                     # px
    assert np.abs(m.rates[:, :3] * 1000.0 - mm.rates[:, :3]).max() < 1e-3 * np.abs(mm.rates[:, :3]).max()
    assert np.abs(m.rates[:, 3:] - mm.rates[:, 3:]).max() < 1e-3 * np.abs(m.rates[:, 3:]).max()
