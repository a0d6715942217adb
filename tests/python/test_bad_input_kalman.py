"""Bad input of the constant-velocity Kalman filter (cgakin.control.ConstantVelocityKalman),
the feed-forward argument of PanTiltController.step and ClosedLoop's feed-forward options:
each probe must raise ValueError naming the value, and leave a filter's state as it was.
Counted by test_bad_input_coverage.py."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin.control as ctl

nan, inf = np.nan, np.inf
KF = ctl.ConstantVelocityKalman


def _filter():
    f = KF(3, 1.0, 0.01)
    f.update([0.0, 0.1, 1.0])
    f.step(0.04, [0.01, 0.1, 1.0])
    return f


PTC = ctl.PanTiltController(ctl.StereoHead())
Q3, TARGET = np.array([0.0, 0.0, 1.0]), np.array([0.05, 0.4, 1.0])

BAD = {
    "ConstantVelocityKalman dims 0": ("dims", lambda: KF(0, 1.0, 0.01)),
    "ConstantVelocityKalman dims -1": ("dims", lambda: KF(-1, 1.0, 0.01)),
    "ConstantVelocityKalman dims 2.5": ("dims", lambda: KF(2.5, 1.0, 0.01)),
    "ConstantVelocityKalman dims NaN": ("dims", lambda: KF(nan, 1.0, 0.01)),
    "ConstantVelocityKalman dims string": ("dims", lambda: KF("3", 1.0, 0.01)),
    "ConstantVelocityKalman dims True": ("dims", lambda: KF(True, 1.0, 0.01)),
    "ConstantVelocityKalman q negative": ("q .*>= 0", lambda: KF(3, -1.0, 0.01)),
    "ConstantVelocityKalman q NaN": ("q ", lambda: KF(3, nan, 0.01)),
    "ConstantVelocityKalman q inf": ("q ", lambda: KF(3, inf, 0.01)),
    "ConstantVelocityKalman q (2,) for 3": ("q: expected a scalar or shape \\(3,\\)", lambda: KF(3, [1.0, 2.0], 0.01)),
    "ConstantVelocityKalman q (3,3)": ("q: expected", lambda: KF(3, np.ones((3, 3)), 0.01)),
    "ConstantVelocityKalman q complex": ("dtype", lambda: KF(3, 1.0 + 1j, 0.01)),
    "ConstantVelocityKalman q string": ("q: expected", lambda: KF(3, "1.0", 0.01)),
    "ConstantVelocityKalman r zero": ("r .*> 0", lambda: KF(3, 1.0, 0.0)),
    "ConstantVelocityKalman r negative": ("r .*> 0", lambda: KF(3, 1.0, -0.01)),
    "ConstantVelocityKalman r NaN entry": ("r .*dimension 1", lambda: KF(3, 1.0, [0.01, nan, 0.01])),
    "ConstantVelocityKalman r inf": ("r ", lambda: KF(3, 1.0, inf)),
    "ConstantVelocityKalman initial_velocity_std 0": ("initial_velocity_std", lambda: KF(3, 1.0, 0.01, 0.0)),
    "ConstantVelocityKalman initial_velocity_std NaN": ("initial_velocity_std", lambda: KF(3, 1.0, 0.01, nan)),
    "ConstantVelocityKalman.predict dt 0": ("dt", lambda: _filter().predict(0.0)),
    "ConstantVelocityKalman.predict dt negative": ("dt", lambda: _filter().predict(-0.04)),
    "ConstantVelocityKalman.predict dt NaN": ("dt", lambda: _filter().predict(nan)),
    "ConstantVelocityKalman.predict dt inf": ("dt", lambda: _filter().predict(inf)),
    "ConstantVelocityKalman.update z (2,)": ("z: expected shape \\(3,\\)", lambda: _filter().update([0.0, 1.0])),
    "ConstantVelocityKalman.update z (3,1)": ("z: expected shape", lambda: _filter().update(np.zeros((3, 1)))),
    "ConstantVelocityKalman.update z NaN": ("z contains NaN", lambda: _filter().update([0.0, nan, 1.0])),
    "ConstantVelocityKalman.update z inf": ("z contains NaN or infinity", lambda: _filter().update([inf, 0, 1.0])),
    "ConstantVelocityKalman.update z complex": ("dtype", lambda: _filter().update(np.zeros(3, complex))),
    "ConstantVelocityKalman.update z string": ("z: expected", lambda: _filter().update("abc")),
    "ConstantVelocityKalman.step z NaN": ("z contains NaN", lambda: _filter().step(0.04, [nan, 0, 1.0])),
    "ConstantVelocityKalman.step dt 0": ("dt", lambda: _filter().step(0.0, [0.0, 0.1, 1.0])),
    "ConstantVelocityKalman.nis z (4,)": ("z: expected shape", lambda: _filter().nis(np.zeros(4))),
    "ConstantVelocityKalman.nis z NaN": ("z contains NaN", lambda: _filter().nis([nan, 0, 1.0])),
    "ConstantVelocityKalman unpickle corrupt": ("corrupt", lambda: KF.__new__(KF).__setstate__((1, 2))),
    "PanTiltController.step target_velocity (2,)": ("target_velocity: expected shape \\(3,\\)",
                                                    lambda: PTC.step(Q3, TARGET, 0.04, [0.1, 0.0])),
    "PanTiltController.step target_velocity NaN": ("target_velocity contains NaN",
                                                   lambda: PTC.step(Q3, TARGET, 0.04, [0.1, nan, 0.0])),
    "PanTiltController.step target_velocity inf (2-DOF)": ("target_velocity contains NaN or infinity",
                                                           lambda: PTC.step(Q3[:2], TARGET, 0.04, [inf, 0, 0])),
    "PanTiltController.step target_velocity complex": ("dtype",
                                                       lambda: PTC.step(Q3, TARGET, 0.04, np.zeros(3, complex))),
}


def _closed_loop(**kw):
    from cgakin import sim as S
    from cgakin.sim.loop import ClosedLoop

    head = ctl.StereoHead()
    return ClosedLoop(S.RendererSim(head, S.StaticPoint([0.0, 0.35, 1.0])), kw.pop("controller", ctl.PanTiltController(head)),
                      **kw)


BAD.update({
    "ClosedLoop feedforward with IBVS": ("IBVS", lambda: _closed_loop(
        controller=ctl.IbvsController(ctl.StereoHead()), feedforward=True)),
    "ClosedLoop kalman of 6 dimensions": ("kalman", lambda: _closed_loop(feedforward=True, kalman=KF(6, 1.0, 0.01))),
    "ClosedLoop kalman not a filter": ("kalman", lambda: _closed_loop(feedforward=True, kalman=object())),
    "default_kalman depth 0": ("depth", lambda: __import__("cgakin.sim.loop", fromlist=["x"]).default_kalman(
        ctl.StereoHead(), [0.0, 0.0], 0.0, 1.0, 0.04)),
    "default_kalman dt NaN": ("dt", lambda: __import__("cgakin.sim.loop", fromlist=["x"]).default_kalman(
        ctl.StereoHead(), [0.0, 0.0], 1.0, 1.0, nan)),
})


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_value_error_naming_the_value(name):
    match, f = BAD[name]
    with pytest.raises(ValueError, match=match):
        f()


@pytest.mark.parametrize("bad", [lambda f: f.update([nan, 0, 0]), lambda f: f.step(0.04, [0, 0]),
                                 lambda f: f.step(-1.0, [0, 0.1, 1.0]), lambda f: f.predict(nan)])
def test_bad_input_leaves_the_filter_as_it_was(bad):
    f = _filter()
    before = (f.position, f.velocity, f.covariance, f.stage)
    with pytest.raises(ValueError):
        bad(f)
    after = (f.position, f.velocity, f.covariance, f.stage)
    for a, b in zip(before, after):
        assert np.array_equal(a, b)
