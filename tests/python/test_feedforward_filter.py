"""cgakin.control.ConstantVelocityKalman and PanTiltController.step(target_velocity=)
from Python: against a dense numpy Kalman filter, the two-point start's closed form,
numpy's solves and finite differences of the fixation point; pickling mid-run."""
import copy
import pickle

import numpy as np
import pytest

from cgakin.control import ConstantVelocityKalman, PanTiltController, StereoHead
from cgakin.ik import PanTilt


def dense_step(x, P, q, r, T, z):
    """One predict (+ update) of the CV model with numpy matrices (Joseph form)."""
    F = np.array([[1.0, T], [0.0, 1.0]])
    Q = q * np.array([[T ** 3 / 3, T ** 2 / 2], [T ** 2 / 2, T]])
    x, P = F @ x, F @ P @ F.T + Q
    if z is not None:
        H = np.array([[1.0, 0.0]])
        S = (H @ P @ H.T)[0, 0] + r * r
        K = P @ H.T / S
        x = x + (K * (z - x[0])).ravel()
        A = np.eye(2) - K @ H
        P = A @ P @ A.T + r * r * K @ K.T
    return x, P


def test_filter_equals_a_dense_kalman_filter_per_coordinate():
    rng = np.random.default_rng(5)
    q, r, s0 = np.array([0.3, 2.0, 10.0]), np.array([0.01, 0.002, 0.05]), 1.5
    kf = ConstantVelocityKalman(3, q, r, initial_velocity_std=s0)
    z0 = rng.uniform(-1, 1, 3)
    kf.update(z0)
    dense = [(np.array([z0[i], 0.0]), np.diag([r[i] ** 2, s0 ** 2])) for i in range(3)]
    for k in range(200):
        T = rng.uniform(0.01, 0.08)
        z = np.sin(0.2 * k + np.arange(3)) + rng.normal(0, r) if rng.random() > 0.25 else None
        kf.step(T, z)
        dense = [dense_step(x, P, q[i], r[i], T, None if z is None else z[i]) for i, (x, P) in enumerate(dense)]
        np.testing.assert_allclose(kf.position, [x[0] for x, _ in dense], rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(kf.velocity, [x[1] for x, _ in dense], rtol=1e-9, atol=1e-11)
        np.testing.assert_allclose(kf.covariance, np.array([P for _, P in dense]), rtol=1e-9, atol=1e-15)
    assert kf.covariance.shape == (3, 2, 2) and kf.position.shape == (3,)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_two_point_start_in_metres_and_millimetres(scale):
    q, r, D = 0.8 * scale ** 2, 0.003 * scale, 0.04
    kf = ConstantVelocityKalman(2, q, r)
    z1, z2 = np.array([0.1, -0.2]) * scale, np.array([0.11, -0.19]) * scale
    kf.update(z1)
    assert kf.stage == 1 and not kf.has_velocity and np.all(kf.velocity == 0)
    assert np.isnan(kf.nis(z2))
    kf.step(D, z2)
    assert kf.stage == 2
    np.testing.assert_allclose(kf.velocity, (z2 - z1) / D, rtol=1e-12)
    P = kf.covariance[0]
    np.testing.assert_allclose(P, [[r * r, r * r / D], [r * r / D, (2 * r * r + q * D ** 3 / 3) / D ** 2]], rtol=1e-12)


def test_pickle_keeps_the_state_and_reset_forgets():
    kf = ConstantVelocityKalman(3, 1.0, [0.01, 0.01, 0.05])
    kf.update([0.0, 0.0, 1.0])
    for k in range(1, 5):
        kf.step(0.04, [0.1 * k, 0.0, 1.0 + 0.01 * k])
    restored = pickle.loads(pickle.dumps(kf))
    assert restored.stage == kf.stage and np.array_equal(restored.covariance, kf.covariance)
    for f in (kf, restored):
        f.step(0.04, [0.5, 0.01, 1.05])
    assert np.array_equal(restored.position, kf.position) and np.array_equal(restored.velocity, kf.velocity)
    assert restored.last_nis == kf.last_nis and np.array_equal(restored.q, kf.q) and np.array_equal(restored.r, kf.r)
    deep = copy.deepcopy(kf)
    deep.step(0.04, [0.6, 0.02, 1.06])
    kf.reset()
    assert kf.stage == 0 and np.isnan(kf.position).all() and np.isnan(kf.last_nis)
    assert deep.stage == 2 and restored.stage == 2  # the copies are independent


def _heads():
    return [(1.0, StereoHead()), (1000.0, StereoHead(PanTilt(300.0, 50.0), 120.0))]


@pytest.mark.parametrize("scale,head", _heads(), ids=["m", "mm"])
def test_step_feeds_the_velocity_forward(scale, head):
    """3-DOF: U = J^-1 (v - k e), so that xdot'_p = v - k e (finite differences); 2-DOF:
    the pseudo-inverse of the same V at the target's depth."""
    k = 5.0
    ctl = PanTiltController(head, gain=k, max_rate=1e9)
    rng = np.random.default_rng(2)
    for _ in range(30):
        q = np.array([rng.uniform(-1, 1), rng.uniform(-0.6, 0.6), rng.uniform(0.8, 2.0) * scale])
        target = head.fixation_point(q) + rng.uniform(-0.1, 0.1, 3) * scale
        v = rng.uniform(-0.3, 0.3, 3) * scale
        r = ctl.step(q, target, 1e-9, target_velocity=v)
        assert r.status == "tracking"
        xp, J = head.fixation_jacobian(q)
        V = v - k * (xp - target)
        np.testing.assert_allclose(r.rates, np.linalg.solve(J, V), rtol=1e-9, atol=1e-12 * scale)
        h = 1e-6
        xdot = (head.fixation_point(q + h * r.rates) - head.fixation_point(q - h * r.rates)) / (2 * h)
        np.testing.assert_allclose(xdot, V, rtol=1e-6, atol=1e-9 * scale)
        r2 = ctl.step(q[:2], target, 1e-9, target_velocity=v)
        xp2, J2 = head.fixation_jacobian(np.r_[q[:2], r2.depth])
        np.testing.assert_allclose(r2.rates, np.linalg.pinv(J2[:, :2]) @ (v - k * (xp2 - target)), rtol=1e-9)
        # None is the feedback law of eq 132
        np.testing.assert_array_equal(ctl.step(q, target, 1e-9, None).rates, ctl.step(q, target, 1e-9).rates)


def test_the_loops_default_filter_follows_the_noise_and_the_unit():
    """default_kalman: r across the optical axis sigma Z / f, along it sqrt(2) sigma Z^2 / (f b)
    (at home the axis is world z); q = (KALMAN_ACCEL size)^2 dt; lengths scale with the head."""
    from cgakin.sim.loop import KALMAN_ACCEL, KALMAN_MIN_PIXEL_NOISE, default_kalman

    for scale, head in _heads():
        f, b, Z = 600.0, 0.12 * scale, 1.2 * scale
        kf = default_kalman(head, [0.0, 0.0], Z, 1.0, 0.04)
        np.testing.assert_allclose(kf.r, [Z / f, Z / f, np.sqrt(2) * Z * Z / (f * b)], rtol=1e-12)
        np.testing.assert_allclose(kf.q, (KALMAN_ACCEL * 0.35 * scale) ** 2 * 0.04, rtol=1e-12)
        assert kf.stage == 0 and kf.initial_velocity_std == np.inf
        clean = default_kalman(head, [0.0, 0.0], Z, 0.0, 0.04)  # the floor: the tracker's own error
        np.testing.assert_allclose(clean.r, KALMAN_MIN_PIXEL_NOISE * kf.r, rtol=1e-12)
        # turned by 90 degrees of pan the optical axis is world x: the rough axis moves with it
        turned = default_kalman(head, [np.pi / 2, 0.0], Z, 1.0, 0.04)
        assert np.argmax(turned.r) == 0 and turned.r[0] > 10 * turned.r[2]
