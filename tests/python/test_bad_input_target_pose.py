"""Bad input of the target pose (cgakin.vision.target_pose, target_pose_stereo): each probe must
raise ValueError naming the value.  Counted by test_bad_input_coverage.py."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin.vision as vis

nan = np.nan
K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
CAM = vis.Camera(K)
RIG = vis.StereoRig.from_opencv(K, np.zeros(5), K, np.zeros(5), np.eye(3), np.array([-0.1, 0, 0]))
OBJ = np.array([[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0]])
UV = CAM.project(OBJ + [0, 0, 1.0])
UVR = vis.Camera(K, None, np.eye(3), np.array([-0.1, 0, 0])).project(OBJ + [0, 0, 1.0])
LINE = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]])


def _nan_at(a, i, j):
    b = np.array(a, dtype=float)
    b[i, j] = nan
    return b


BAD = {
    "target_pose object (N,2)": ("object_points", lambda: vis.target_pose(CAM, OBJ[:, :2], UV)),
    "target_pose pixels (N,3)": ("pixels", lambda: vis.target_pose(CAM, OBJ, OBJ)),
    "target_pose pixels nan": ("pixels", lambda: vis.target_pose(CAM, OBJ, _nan_at(UV, 1, 0))),
    "target_pose object inf": ("object_points", lambda: vis.target_pose(CAM, np.where(OBJ == 0.1, np.inf, OBJ), UV)),
    "target_pose counts differ": ("one pixel per object point", lambda: vis.target_pose(CAM, OBJ, UV[:3])),
    "target_pose 3 points": ("at least 4 points, got 3", lambda: vis.target_pose(CAM, OBJ[:3], UV[:3])),
    "target_pose collinear": ("collinear", lambda: vis.target_pose(CAM, LINE, UV)),
    "target_pose coincident": ("coincide", lambda: vis.target_pose(CAM, np.ones((4, 3)), UV)),
    "target_pose camera a matrix": ("camera: expected a cgakin.vision.Camera", lambda: vis.target_pose(K, OBJ, UV)),
    "target_pose complex": ("dtype", lambda: vis.target_pose(CAM, OBJ.astype(complex), UV)),
    "target_pose_stereo left (N,3)": ("left_pixels", lambda: vis.target_pose_stereo(RIG, OBJ, OBJ, UVR)),
    "target_pose_stereo right nan": ("right_pixels", lambda: vis.target_pose_stereo(RIG, OBJ, UV, _nan_at(UVR, 0, 1))),
    "target_pose_stereo right count": ("right_pixels", lambda: vis.target_pose_stereo(RIG, OBJ, UV, UVR[:2])),
    "target_pose_stereo 2 points": ("at least 3 points, got 2", lambda: vis.target_pose_stereo(RIG, OBJ[:2], UV[:2],
                                                                                                UVR[:2])),
    "target_pose_stereo collinear": ("collinear", lambda: vis.target_pose_stereo(RIG, LINE, UV, UVR)),
    "target_pose_stereo parallel rays": ("parallel", lambda: vis.target_pose_stereo(RIG, OBJ, UV, UV)),
    "target_pose_stereo rig a camera": ("rig: expected a cgakin.vision.StereoRig",
                                        lambda: vis.target_pose_stereo(CAM, OBJ, UV, UVR)),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_value_error_naming_the_value(name):
    match, f = BAD[name]
    with pytest.raises(ValueError, match=match):
        f()
