"""cgakin.vision: stereo vision in CGA (paper sections 7, 8.1, 9.5, 10.1).

* :class:`Camera` -- a calibrated pinhole camera (OpenCV conventions:
  x_cam = R x + t, pixels with origin at the top-left pixel's centre); its
  three conformal planes (eq 102), projection of conformal points (103-104),
  back-projected rays as CGA lines up(c) ^ up(c + d) ^ einf (153).
* :class:`StereoRig` -- two cameras, x_r = R x_l + T; ``load``/``save`` in
  OpenCV's stereo_calib names (M1 D1 M2 D2 R T), ``calibrate`` from
  chessboard pairs, ``load_ros``/``save_ros`` as the two ROS camera_info
  files of a rectified pair (stereo_image_proc's input), ``triangulate`` by the midpoint of the common
  perpendicular of the two rays (section 8.1).
* :class:`CentroidTracker`, :class:`StereoCentroidTracker` -- the
  background-subtracted centroid of section 9.5.
* :class:`StereoRenderer`, :class:`Scene` -- rendered stereo images with
  ground truth, for closed-loop simulation and tests.
* :func:`hand_eye`, :func:`robot_world_hand_eye`, :func:`board_poses` -- hand-eye
  calibration by motors (Bayro-Corrochano, Daniilidis & Sommer, JMIV 2000): the
  screw axes as lines, the linear SVD solution, Levenberg-Marquardt on the pose
  residuals or on the corners' reprojection error; a :class:`HandEyeResult`
  whose ``status`` names a missing motion (docs/hand-eye.md).
* :func:`target_pose`, :func:`target_pose_stereo` -- the pose of a known target
  from its pixels (position-based visual servoing): PnP (SQPnP, then
  Levenberg-Marquardt) with one camera, triangulation by lines and a rigid fit
  with a rig; a :class:`TargetPose` with the reprojection errors and a status.

Bad input raises ValueError; a board not found is ``None``, parallel rays
have status 1, no target is a falsy :class:`Centroid`.
"""
from ._core.vision import (  # noqa: F401
    Camera,
    Centroid,
    CentroidTracker,
    HandEyeResult,
    Scene,
    StereoCalibration,
    StereoCentroidTracker,
    StereoRenderer,
    StereoRig,
    StereoTrack,
    TargetPose,
    TriangulationResult,
    board_poses,
    detect_corners,
    find_chessboard,
    hand_eye,
    load_camera,
    read_image,
    read_video,
    robot_world_hand_eye,
    save_camera,
    target_pose,
    target_pose_stereo,
)

#: Triangulation status codes (TriangulationResult.status).
OK, PARALLEL, BEHIND = 0, 1, 2

__all__ = [
    "Camera",
    "Centroid",
    "CentroidTracker",
    "HandEyeResult",
    "Scene",
    "StereoCalibration",
    "StereoCentroidTracker",
    "StereoRenderer",
    "StereoRig",
    "StereoTrack",
    "TargetPose",
    "TriangulationResult",
    "board_poses",
    "detect_corners",
    "find_chessboard",
    "hand_eye",
    "load_camera",
    "read_image",
    "read_video",
    "robot_world_hand_eye",
    "save_camera",
    "target_pose",
    "target_pose_stereo",
    "OK",
    "PARALLEL",
    "BEHIND",
]
