"""The world frame of the MuJoCo scenes, written once.

The paper's world frame is y up (docs/design.md, section 2): the pan axis of the
head and the base axis of the arm are l_y.  MuJoCo has no preferred "up" except
its default gravity (0, 0, -9.81) and the local +z normal of its plane geoms.
We keep the paper's coordinates AS MuJoCo's world coordinates (no rotation
between them, so ``data.xpos`` / ``data.xmat`` are directly comparable with
``Arm5.fk`` / ``PanTilt.fk``) and instead:

* set gravity along -y (:data:`GRAVITY`);
* turn every plane geom so that its local +z (its normal) is world +y
  (:data:`PLANE_UP_QUAT`).

The test ``test_mujoco_models.py::test_gravity_is_minus_y`` drops a ball and
checks it falls along -y and comes to rest on the floor y = 0.

Poses are 4x4 homogeneous matrices ``T_a_b`` (frame b expressed in frame a), as
returned by ``Arm5.fk``; MJCF wants a position and a unit quaternion (w, x, y, z).
"""
from __future__ import annotations

import numpy as np

#: World up (the paper's e2) and the gravity vector of every scene (m/s^2).
UP = np.array([0.0, 1.0, 0.0])
GRAVITY = -9.81 * UP

#: Quaternion (w, x, y, z) of the rotation -pi/2 about x, taking a plane geom's
#: local +z normal onto +y (and its local +y onto -z).
PLANE_UP_QUAT = np.array([np.sqrt(0.5), -np.sqrt(0.5), 0.0, 0.0])


def quat_from_matrix(R) -> np.ndarray:
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (3,3) (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3):
        raise ValueError(f"rotation: expected shape (3,3), got {R.shape}")
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-9) or np.linalg.det(R) < 0:
        raise ValueError("rotation: expected an orthonormal matrix with det +1")
    tr = np.trace(R)
    i = int(np.argmax([tr, R[0, 0], R[1, 1], R[2, 2]]))
    if i == 0:
        s = 2.0 * np.sqrt(1.0 + tr)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif i == 1:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif i == 2:
        s = 2.0 * np.sqrt(1.0 - R[0, 0] + R[1, 1] - R[2, 2])
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 - R[0, 0] - R[1, 1] + R[2, 2])
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def pose(R=None, p=None) -> np.ndarray:
    """4x4 homogeneous pose from a rotation (3,3) and a translation (3,)."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = np.asarray(R, dtype=float)
    if p is not None:
        T[:3, 3] = np.asarray(p, dtype=float)
    return T


def yaw_pose(angle: float, p=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Pose of a robot base turned by ``angle`` (rad) about world up (+y) and placed at p."""
    c, s = np.cos(angle), np.sin(angle)
    return pose(np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]), p)


def check_pose(T, what: str) -> np.ndarray:
    """T as a validated rigid 4x4 pose (ValueError naming ``what`` otherwise)."""
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4):
        raise ValueError(f"{what}: expected a (4,4) pose, got shape {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError(f"{what} contains NaN or infinity")
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-9) or np.linalg.det(R) < 0 or not np.allclose(T[3], [0, 0, 0, 1]):
        raise ValueError(f"{what}: expected a rigid pose (orthonormal rotation, last row 0 0 0 1)")
    return T


def inverse(T) -> np.ndarray:
    """Inverse of a rigid 4x4 pose."""
    T = np.asarray(T, dtype=float)
    R, p = T[:3, :3], T[:3, 3]
    return pose(R.T, -R.T @ p)


def num(values) -> str:
    """MJCF attribute text of numbers, exact to the last bit (repr of each double)."""
    return " ".join(repr(float(v)) for v in np.atleast_1d(np.asarray(values, dtype=float)))
