"""Bad input of hand-eye calibration (cgakin.vision.hand_eye, robot_world_hand_eye,
board_poses): each probe must raise ValueError naming the value.  Counted by
test_bad_input_coverage.py."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin.vision as vis

nan = np.nan
I3 = np.tile(np.eye(4), (3, 1, 1))
CAM = vis.Camera(np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]]))
BOARD = np.array([[0.03 * c, 0.03 * r, 0.0] for r in range(3) for c in range(4)])
UV = [CAM.project(BOARD + [0, 0, 0.5])] * 3


def _with(i, value):
    a = I3.copy()
    a[i] = value
    return a


def _raises(match, f):
    with pytest.raises(ValueError, match=match):
        f()


BAD = {
    "hand_eye robot (3,4,3)": ("robot_poses", lambda: vis.hand_eye(np.zeros((3, 4, 3)), I3)),
    "hand_eye robot (4,4)": ("robot_poses", lambda: vis.hand_eye(np.eye(4), I3)),
    "hand_eye robot nan": ("robot_poses", lambda: vis.hand_eye(_with(1, np.full((4, 4), nan)), I3)),
    "hand_eye robot scaled": ("robot\\[2\\]", lambda: vis.hand_eye(_with(2, 2 * np.eye(4)), I3)),
    "hand_eye robot reflected": ("det R", lambda: vis.hand_eye(_with(0, np.diag([1.0, 1, -1, 1])), I3)),
    "hand_eye camera last row": ("camera\\[1\\]", lambda: vis.hand_eye(I3, _with(1, np.eye(4) + np.eye(4, k=-3)))),
    "hand_eye camera complex": ("dtype", lambda: vis.hand_eye(I3, I3.astype(complex))),
    "hand_eye counts differ": ("as many camera poses", lambda: vis.hand_eye(I3, I3[:2])),
    "hand_eye setup sideways": ("setup", lambda: vis.hand_eye(I3, I3, "eye_beside_hand")),
    "hand_eye min_angle -1": ("min_angle", lambda: vis.hand_eye(I3, I3, min_angle=-1.0)),
    "hand_eye min_axis_angle nan": ("min_axis_angle", lambda: vis.hand_eye(I3, I3, min_axis_angle=nan)),
    "hand_eye max_iterations -1": ("max_iterations", lambda: vis.hand_eye(I3, I3, max_iterations=-1)),
    "hand_eye no camera poses": ("camera_poses", lambda: vis.hand_eye(I3)),
    "hand_eye corners without camera": ("go together", lambda: vis.hand_eye(I3, I3, corners=UV, board_points=BOARD)),
    "hand_eye corners (M,3)": ("corners\\[0\\]", lambda: vis.hand_eye(I3, None, corners=[np.zeros((12, 3))] * 3,
                                                                    board_points=BOARD, camera=CAM)),
    "hand_eye corners two sets": ("one corner set", lambda: vis.hand_eye(I3, None, corners=UV[:2],
                                                                        board_points=BOARD, camera=CAM)),
    "hand_eye camera a matrix": ("Camera", lambda: vis.hand_eye(I3, None, corners=UV, board_points=BOARD,
                                                              camera=np.eye(3))),
    "robot_world_hand_eye camera (3,3,3)": ("camera_poses", lambda: vis.robot_world_hand_eye(I3, np.zeros((3, 3, 3)))),
    "robot_world_hand_eye robot nan": ("robot_poses", lambda: vis.robot_world_hand_eye(_with(0, nan), I3)),
    "board_poses board (M,2)": ("board_points", lambda: vis.board_poses(UV, BOARD[:, :2], CAM)),
    "board_poses 3 points": ("at least 4", lambda: vis.board_poses([u[:3] for u in UV], BOARD[:3], CAM)),
    "board_poses corners nan": ("corners\\[0\\]", lambda: vis.board_poses([np.full((12, 2), nan)], BOARD, CAM)),
    "board_poses corners a string": ("corners", lambda: vis.board_poses("corners", BOARD, CAM)),
    "board_poses corner count": ("corners\\[0\\] has 11", lambda: vis.board_poses([UV[0][:11]], BOARD, CAM)),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_value_error_naming_the_value(name):
    match, f = BAD[name]
    _raises(match, f)
