"""Bad input of the visual-servoing loops on images (cgakin.sim.servo_features, cgakin.sim.servo_loop,
cgakin.sim_mujoco.servo_ur5, the servo experiment): each probe must raise ValueError naming the
value.  Counted by test_bad_input_coverage.py."""
from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.sim import servo_features as sf  # noqa: E402
from cgakin.sim import servo_loop as sl  # noqa: E402

nan = np.nan
IMG = np.full((20, 20), 200, np.uint8)


def _ff(kind):
    from cgakin.experiments.servo import feedforward_estimator

    return feedforward_estimator(kind, 0.0, 300.0)


def _free():
    return sl.FreeCameraSim(sl.scaled_camera(0.5))


def _ur5():
    from cgakin.sim_mujoco import servo_ur5 as su

    return su.ServoUr5Sim(su.ServoScene(camera=sl.scaled_camera(0.5)))


BAD = {
    "find_dots grey rgb": ("grey", lambda: sf.find_dots(np.zeros((4, 4, 3), np.uint8))),
    "find_dots grey empty": ("grey", lambda: sf.find_dots(np.zeros((0, 4), np.uint8))),
    "find_dots threshold 0": ("threshold", lambda: sf.find_dots(IMG, threshold=0.0)),
    "find_dots min_pixels 0": ("min_pixels", lambda: sf.find_dots(IMG, min_pixels=0)),
    "DotTarget centres (3,3)": ("centres", lambda: sf.DotTarget(centres=np.zeros((3, 3)))),
    "DotTarget centres off plane": ("centres", lambda: sf.DotTarget(centres=sf.DotTarget().centres + [0, 0, 0.01])),
    "DotTarget radii equal": ("radii", lambda: sf.DotTarget(radii=[0.01] * 4)),
    "DotTarget radii negative": ("radii", lambda: sf.DotTarget(radii=[0.01, 0.02, -0.03, 0.04])),
    "DotTracker gate 0": ("gate", lambda: sf.DotTracker(sf.DotTarget(), gate=0.0)),
    "FeatureRate tau -1": ("tau", lambda: sl.FeatureRate(-1.0)),
    "FeatureRate tau nan": ("tau", lambda: sl.FeatureRate(nan)),
    "KalmanFeatureRate q -1": ("q", lambda: sl.KalmanFeatureRate(-1.0, 1e-3)),
    "KalmanFeatureRate r 0": ("r", lambda: sl.KalmanFeatureRate(1e-3, 0.0)),
    "feedforward_estimator kind": ("feed-forward", lambda: _ff("wiener")),
    "scaled_camera scale 0": ("scale", lambda: sl.scaled_camera(0.0)),
    "FreeCameraSim.reset pose (3,3)": ("camera_pose", lambda: _free().reset(np.eye(3))),
    "FreeCameraSim.reset pose nan": ("camera_pose", lambda: _free().reset(np.full((4, 4), nan))),
    "FreeCameraSim.step dt 0": ("dt", lambda: _free().step(np.zeros(6), 0.0)),
    "run_servo law": ("law", lambda: sl.run_servo(_free(), None, "ibvs", np.zeros((4, 2)), np.eye(4), 3, 0.04)),
    "run_servo dt": ("dt", lambda: sl.run_servo(_free(), None, "pbvs", np.zeros((4, 2)), np.eye(4), 3, -1.0)),
    "random_camera_poses none fit": ("only 0 of 2", lambda: sl.random_camera_poses(
        np.eye(4), sl.scaled_camera(0.5), sf.DotTarget(), np.eye(4), 2)),
    "ServoCase.servo law": ("law", lambda: sl.free_camera_case(0.5).servo("vpServo", 1.0)),
    "ServoUr5Sim.reset q (5,)": ("q", lambda: _ur5().reset(np.zeros(5))),
    "ServoUr5Sim.step rates nan": ("rates", lambda: _ur5().step(np.full(6, nan), 0.04)),
}


def _experiment(argv):
    import contextlib
    import io
    import tempfile

    from cgakin.experiments import main

    err = io.StringIO()
    with tempfile.TemporaryDirectory() as d, contextlib.redirect_stderr(err):
        code = main(["servo", "--out", d, *argv])
    if code == 2:
        raise ValueError(err.getvalue())
    return code


BAD.update({
    "servo --plants": ("--plants", lambda: _experiment(["--plants", "panda"])),
    "servo --starts 0": ("--starts", lambda: _experiment(["--starts", "0"])),
    "servo --dt 0": ("--dt", lambda: _experiment(["--dt", "0"])),
})


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_value_error_naming_the_value(name):
    match, f = BAD[name]
    with pytest.raises(ValueError, match=match):
        f()
