"""cgakin cameras <-> MuJoCo cameras, written once.

Frames.  A cgakin :class:`~cgakin.vision.Camera` follows OpenCV: x_cam = R x + t,
the camera looks down its +z with x right and y down.  A MuJoCo camera looks
down its -z with x right and y up.  The two frames share x and differ by a turn
of pi about it: R_world_mj = R_world_cv @ :data:`CV_FROM_MJ` (and back, since the
matrix is its own inverse).  Nothing else in this package converts camera frames.

Intrinsics.  MuJoCo 3.x/4.x cameras take ``resolution``, ``sensorsize`` and
``focalpixel`` / ``principalpixel`` (the latter an OFFSET of the principal point),
which give exact pinhole intrinsics instead of a vertical ``fovy``.  Established on
rendered images (tests/python/test_mujoco_cameras.py, the sphere-centroid test):
with image coordinates whose origin is the top-left CORNER of the image, x right,
y down, MuJoCo's principal point is (W/2 - ox, H/2 - oy) for ``principalpixel =
(ox, oy)``.  OpenCV's pixel coordinates have their origin at the CENTRE of the
top-left pixel, half a pixel further in, so

    focalpixel = (fx, fy),   principalpixel = (W/2 - cx - 1/2, H/2 - cy - 1/2).

A principal point off the image centre is therefore supported exactly.  What
MuJoCo cannot render: lens distortion (``dist`` must be zero) and skew (K[0,1]
must be 0); :func:`mjcf_camera_attributes` raises ValueError for them.  MuJoCo
stores the intrinsics as float32, so they hold to ~1e-7 relative (3e-5 px at
f = 500 px).
"""
from __future__ import annotations

import numpy as np

from ..vision import Camera
from .frames import num

#: diag(1, -1, -1): MuJoCo camera axes expressed in the OpenCV camera frame (and vice versa).
CV_FROM_MJ = np.diag([1.0, -1.0, -1.0])

#: Quaternion (w, x, y, z) of CV_FROM_MJ (a turn of pi about x): the orientation of a
#: MuJoCo camera inside a body whose axes are an OpenCV camera frame.
MJ_CAMERA_IN_CV_FRAME_QUAT = np.array([0.0, 1.0, 0.0, 0.0])

#: Sensor pixel pitch used to express the intrinsics in length units (MuJoCo's
#: ``sensorsize``); any value gives the same image.
PIXEL_PITCH = 1e-5


def cv_rotation_from_mujoco(R_world_mj) -> np.ndarray:
    """World rotation of the OpenCV camera frame from MuJoCo's camera frame (``data.cam_xmat``)."""
    return np.asarray(R_world_mj, dtype=float).reshape(3, 3) @ CV_FROM_MJ


def mujoco_rotation_from_cv(R_world_cv) -> np.ndarray:
    """World rotation of MuJoCo's camera frame from an OpenCV camera frame."""
    return np.asarray(R_world_cv, dtype=float).reshape(3, 3) @ CV_FROM_MJ


def check_renderable(camera: Camera) -> None:
    """ValueError unless MuJoCo can render ``camera`` exactly (no distortion, no skew)."""
    if np.any(np.asarray(camera.dist) != 0.0):
        raise ValueError(f"camera: MuJoCo renders ideal pinhole cameras only; got distortion {np.asarray(camera.dist)}")
    K = np.asarray(camera.K)
    if K[0, 1] != 0.0:
        raise ValueError(f"camera: MuJoCo cannot render skew; got K[0,1] = {K[0, 1]}")


def mjcf_camera_attributes(camera: Camera) -> dict:
    """The MJCF ``<camera>`` attributes that give ``camera``'s intrinsics exactly."""
    check_renderable(camera)
    K = np.asarray(camera.K)
    W, H = camera.image_size
    fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
    return {
        "resolution": f"{int(W)} {int(H)}",
        "sensorsize": num([W * PIXEL_PITCH, H * PIXEL_PITCH]),
        "focalpixel": num([fx, fy]),
        "principalpixel": num([W / 2.0 - cx - 0.5, H / 2.0 - cy - 0.5]),
    }


def intrinsics_from_model(model, cam_id: int) -> np.ndarray:
    """K (3,3) of MuJoCo camera ``cam_id`` as MuJoCo renders it, in OpenCV's pixel convention.

    Cameras given by ``fovy`` only (no sensor size) have square pixels and the
    principal point at the image centre, (W-1)/2, (H-1)/2 in OpenCV pixels.
    """
    W, H = (int(v) for v in model.cam_resolution[cam_id])
    if W <= 0 or H <= 0:
        raise ValueError(f"camera {cam_id}: no resolution in the model")
    sensor = np.asarray(model.cam_sensorsize[cam_id], dtype=float)
    if sensor[0] > 0 and sensor[1] > 0:
        f0, f1, o0, o1 = (float(v) for v in model.cam_intrinsic[cam_id])
        fx, fy = f0 / sensor[0] * W, f1 / sensor[1] * H
        cx, cy = W / 2.0 - o0 / sensor[0] * W - 0.5, H / 2.0 - o1 / sensor[1] * H - 0.5
    else:
        fy = (H / 2.0) / np.tan(np.deg2rad(float(model.cam_fovy[cam_id])) / 2.0)
        fx, cx, cy = fy, (W - 1) / 2.0, (H - 1) / 2.0
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def camera_from_pose(K, T_frame_cv, image_size) -> Camera:
    """A cgakin Camera with intrinsics K whose OpenCV camera frame has pose T_frame_cv (4,4)."""
    T = np.asarray(T_frame_cv, dtype=float)
    R = T[:3, :3].T
    return Camera(np.asarray(K, dtype=float), R=R, t=-R @ T[:3, 3], image_size=tuple(int(v) for v in image_size))


def camera_from_data(model, data, cam_id: int, K=None, T_frame_world=None) -> Camera:
    """The cgakin Camera of MuJoCo camera ``cam_id`` at the current ``data``.

    The pose comes from ``data.cam_xpos`` / ``data.cam_xmat`` (double precision),
    expressed in another frame if ``T_frame_world`` (4,4) is given.  K defaults to
    :func:`intrinsics_from_model`; pass the exact K the model was built from to
    avoid MuJoCo's float32 rounding.
    """
    T = np.eye(4)
    T[:3, :3] = cv_rotation_from_mujoco(data.cam_xmat[cam_id])
    T[:3, 3] = data.cam_xpos[cam_id]
    if T_frame_world is not None:
        T = np.asarray(T_frame_world, dtype=float) @ T
    if K is None:
        K = intrinsics_from_model(model, cam_id)
    return camera_from_pose(K, T, tuple(int(v) for v in model.cam_resolution[cam_id]))
