"""Hand-eye calibration on images rendered by MuJoCo (cgakin.sim_mujoco.hand_eye): a UR5 with a
camera on its tool views a chessboard.  Truths: the camera mount X and the board pose Y the
scene was built with; OpenCV's cv::calibrateHandEye (five methods) on the solvePnP poses of the
same corners.  MuJoCo is required: this file fails without it."""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402

import cgakin.vision as vis  # noqa: E402
from cgakin._core.vision import _opencv_hand_eye  # noqa: E402
from cgakin.sim_mujoco import hand_eye as he  # noqa: E402
from test_hand_eye import OPENCV_METHODS, rot_err, trans_err  # noqa: E402


def test_rendered_views_give_the_mount_to_a_tenth_of_a_millimetre():
    r, d = he.calibrate(10, seed=0)
    assert r.ok, r.message
    assert len(d["corners"]) == 10 and d["corners"][0].shape == (54, 2)
    assert r.reprojection_rms < 0.2                                   # px
    assert rot_err(r.X, d["X"]) < 2e-4 and trans_err(r.X, d["X"]) < 1e-4
    assert rot_err(r.Y, d["Y"]) < 2e-4 and trans_err(r.Y, d["Y"]) < 1e-4


def test_reprojection_refinement_beats_every_opencv_method_on_the_same_images():
    ours, cv = np.zeros(2), {m: np.zeros(2) for m in OPENCV_METHODS}
    for seed in (1, 2, 3):
        r, d = he.calibrate(10, seed=seed)
        assert r.ok, r.message
        C = vis.board_poses(d["corners"], d["board_points"], d["camera"])
        ours += [rot_err(r.X, d["X"]), trans_err(r.X, d["X"])]
        for m in OPENCV_METHODS:
            Xc = _opencv_hand_eye(d["robot"], C, m)
            cv[m] += [rot_err(Xc, d["X"]), trans_err(Xc, d["X"])]
    best = np.min(np.array(list(cv.values())), axis=0)
    assert np.all(ours <= best), (ours / 3, {m: v / 3 for m, v in cv.items()})
