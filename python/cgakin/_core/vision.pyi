"""
Stereo vision: cameras as planes, calibration, triangulation, tracking.
"""
from __future__ import annotations
import cgakin._core
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Camera', 'Centroid', 'CentroidTracker', 'HandEyeResult', 'Scene', 'StereoCalibration', 'StereoCentroidTracker', 'StereoRenderer', 'StereoRig', 'StereoTrack', 'TargetPose', 'TriangulationResult', 'board_poses', 'detect_corners', 'find_chessboard', 'hand_eye', 'load_camera', 'read_image', 'read_video', 'robot_world_hand_eye', 'save_camera', 'target_pose', 'target_pose_stereo']
class Camera:
    """
    A calibrated pinhole camera: x_cam = R x + t, OpenCV's distortion model.
    """
    @staticmethod
    def from_projection(P: typing.Any, image_size: typing.Any = (640, 480)) -> Camera:
        """
        From a 3x4 projection matrix (decomposed by cv::decomposeProjectionMatrix).
        """
    def __getstate__(self) -> tuple[numpy.typing.NDArray[numpy.float64], list[float], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], tuple[int, int]]:
        ...
    def __init__(self, K: typing.Any, dist: typing.Any = None, R: typing.Any = None, t: typing.Any = None, image_size: typing.Any = (640, 480)) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def normalize(self, uv: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Normalized coordinates (x/z, y/z) of pixels, distortion removed.
        """
    def planes(self) -> list[cgakin._core.Multivector]:
        """
        The three conformal planes pi_i = P_i1 e1 + P_i2 e2 + P_i3 e3 - P_i4 einf (eq 102).
        """
    def project(self, points: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Pixels of (N,3) world points with distortion, as cv::projectPoints; NaN behind the camera.
        """
    def project_conformal(self, X: cgakin._core.Multivector) -> numpy.typing.NDArray[numpy.float64]:
        """
        Pixel (pi1.X / pi3.X, pi2.X / pi3.X) of a conformal point, no distortion (eq 103-104).
        """
    def projection_jacobian(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        d(u,v)/dx (2,3) of the distortion-free camera (eq 107).
        """
    def ray(self, u: typing.SupportsFloat | typing.SupportsIndex, v: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (origin, direction) of the back-projected ray.
        """
    def ray_line(self, u: typing.SupportsFloat | typing.SupportsIndex, v: typing.SupportsFloat | typing.SupportsIndex) -> cgakin._core.Multivector:
        """
        The ray as the OPNS CGA line up(c) ^ up(c + d) ^ einf (eq 153).
        """
    def undistort(self, uv: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Pixels of the ideal pinhole camera K, distortion removed.
        """
    @property
    def K(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,3) intrinsic matrix [fx s cx; 0 fy cy; 0 0 1] in pixels.
        """
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        K [R | t]
        """
    @property
    def R(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,3) rotation from world to camera axes: x_cam = R x + t.
        """
    @property
    def center(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) optical centre c = -R^T t in world coordinates.
        """
    @property
    def dist(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (0,), (4,), (5,) or (8,) distortion coefficients in OpenCV's order k1 k2 p1 p2 [k3 [k4 k5 k6]].
        """
    @property
    def image_size(self) -> tuple[int, int]:
        """
        (width, height) of the image in pixels.
        """
    @property
    def t(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) translation from world to camera, x_cam = R x + t, in world units.
        """
class TriangulationResult:
    """
    points (N,3), gap (N,) length of the common perpendicular, status (N,) 0 ok, 1 parallel rays (points NaN), 2 behind a camera.
    """
    @property
    def gap(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) length of the common perpendicular of the two rays, world units (0 when they meet).
        """
    @property
    def points(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,3) triangulated points in world coordinates ((3,) for one pixel pair); NaN where status is 1.
        """
    @property
    def status(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        (N,) uint8: 0 ok (cgakin.vision.OK), 1 parallel rays (PARALLEL), 2 behind a camera (BEHIND).
        """
class StereoRig:
    """
    Two cameras; x_r = R x_l + T (cv::stereoCalibrate's convention).
    """
    @staticmethod
    def calibrate(left_images: collections.abc.Sequence[numpy.ndarray], right_images: collections.abc.Sequence[numpy.ndarray], board: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (9, 6), square: typing.SupportsFloat | typing.SupportsIndex = 0.025, subpix_window: typing.SupportsInt | typing.SupportsIndex = 11) -> StereoCalibration:
        """
        findChessboardCorners + cornerSubPix + calibrateCamera (each) + stereoCalibrate(CALIB_FIX_INTRINSIC).
        """
    @staticmethod
    def from_opencv(M1: typing.Any, D1: typing.Any, M2: typing.Any, D2: typing.Any, R: typing.Any, T: typing.Any, image_size: typing.Any = (640, 480)) -> StereoRig:
        """
        From OpenCV's stereo parameters: intrinsics M1, M2 (3,3), distortions D1, D2, and R (3,3), T (3,) with x_r = R x_l + T. The world frame is the left camera's. Raises ValueError for bad shapes or values.
        """
    @staticmethod
    def load(path: str, extrinsics_path: str = '') -> StereoRig:
        """
        From OpenCV FileStorage YAML/XML with M1 D1 M2 D2 (and R T, or in extrinsics_path).
        """
    @staticmethod
    def load_ros(left: str, right: str) -> StereoRig:
        """
        From the two ROS camera_info YAML files of a rectified pair (K, D, R_rect, P): R = R_rect_right^T R_rect_left, T = R_rect_right^T (Tx/fx', 0, 0).
        """
    def __getstate__(self) -> tuple[Camera, Camera]:
        ...
    def __init__(self, left: Camera, right: Camera) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def save(self, path: str) -> None:
        """
        Write M1 D1 M2 D2 R T image_width image_height (and the baseline, for reading) to one OpenCV FileStorage file; the format follows the extension (.yml/.yaml or .xml). Readable by load.
        """
    def save_ros(self, left: str, right: str, alpha: typing.SupportsFloat | typing.SupportsIndex = 0.0, left_name: str = 'left', right_name: str = 'right') -> None:
        """
        As two ROS camera_info YAML files; R_rect and P from cv::stereoRectify (CALIB_ZERO_DISPARITY, alpha).
        """
    def triangulate(self, uv_left: typing.Any, uv_right: typing.Any) -> TriangulationResult:
        """
        Meet the back-projected rays (eq 153-154): the meeting point or the midpoint of the common perpendicular (section 8.1), with the gap length and a status per point.
        """
    def with_pose(self, R: typing.Any, t: typing.Any) -> StereoRig:
        """
        The rig with the left camera at pose (R, t); relative pose kept.
        """
    @property
    def R(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,3) rotation of the right camera relative to the left: x_r = R x_l + T.
        """
    @property
    def T(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) translation of the right camera relative to the left: x_r = R x_l + T (world units).
        """
    @property
    def baseline(self) -> float:
        """
        Distance between the two optical centres (|T|), world units.
        """
    @property
    def left(self) -> Camera:
        """
        The left Camera (with its world pose).
        """
    @property
    def right(self) -> Camera:
        """
        The right Camera (with its world pose).
        """
class StereoCalibration:
    """
    The result of StereoRig.calibrate: the rig, its reprojection errors, which pairs were used and the corners found in them.
    """
    @property
    def corners_left(self) -> list:
        """
        list of (N,2) chessboard corners (px) in the left image of each used pair, in the order of used
        """
    @property
    def corners_right(self) -> list:
        """
        list of (N,2) chessboard corners (px) in the right image of each used pair, in the order of used
        """
    @property
    def per_view_errors(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (K,2) RMS per used pair, left and right (px)
        """
    @property
    def rejected(self) -> list[int]:
        """
        indices of the pairs without
        """
    @property
    def rig(self) -> StereoRig:
        """
        The calibrated StereoRig; the world frame is the left camera's.
        """
    @property
    def rms(self) -> float:
        """
        stereoCalibrate RMS reprojection error (px)
        """
    @property
    def rms_left(self) -> float:
        """
        calibrateCamera RMS reprojection error of the left camera (px)
        """
    @property
    def rms_right(self) -> float:
        """
        calibrateCamera RMS reprojection error of the right camera (px)
        """
    @property
    def used(self) -> list[int]:
        """
        indices of the pairs with the board found in both images
        """
class Centroid:
    """
    One frame's result of CentroidTracker.update; falsy when there is no target (no background yet, or mass < min_mass).
    """
    def __bool__(self) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def found(self) -> bool:
        """
        False: no target (no background yet, or mass < min_mass).
        """
    @property
    def mass(self) -> float:
        """
        Sum of I_k over the pixels above threshold (grey levels x pixels), also when not found.
        """
    @property
    def pixels(self) -> int:
        """
        Number of pixels above threshold.
        """
    @property
    def u(self) -> float:
        """
        Column of the centroid (px, origin at the top-left pixel's centre); NaN if not found.
        """
    @property
    def v(self) -> float:
        """
        Row of the centroid (px, origin at the top-left pixel's centre); NaN if not found.
        """
class CentroidTracker:
    """
    Background-subtracted centroid tracker (eq 149-152, read as intended). background='mean': I_k = |I - mean of the last n frames| (eq 150); background='level': I_k = I - level for pixels brighter than level + threshold (a bright target segmented by intensity, no memory, for a moving camera). weighting='mask': the centroid of the pixels with I_k > threshold; 'difference': weighted by I_k (151-152 as printed). A frame has a target when sum(I_k) >= min_mass.
    """
    def __getstate__(self) -> tuple[int, float, float, int, int, float, int, int, int, int, bytes, bytes, int]:
        ...
    def __init__(self, n: typing.SupportsInt | typing.SupportsIndex = 10, threshold: typing.SupportsFloat | typing.SupportsIndex = 20.0, min_mass: typing.SupportsFloat | typing.SupportsIndex = 2000.0, weighting: str = 'mask', background: str = 'mean', level: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def reset(self) -> None:
        """
        Forget the background (the camera moved; section 9.5 resets N to 0): the next frame is background only. No-op for background='level'.
        """
    def update(self, frame: numpy.ndarray) -> Centroid:
        """
        uint8 (H,W) grey or (H,W,3) BGR, C-contiguous; no copy.
        """
    @property
    def background(self) -> typing.Any:
        """
        The current background I_b as a float64 (H,W) array (a copy), or None while no frame is in it (before the first frame, after reset()); for 'level' the constant level once a frame has set the size.
        """
    @property
    def background_model(self) -> str:
        """
        'mean' (the mean of the last n frames, eq 150) or 'level' (a constant grey level); the constructor's background argument.
        """
    @property
    def frames_in_background(self) -> int:
        """
        Frames in the current background mean (0..n); 0 after reset() and always for 'level'.
        """
    @property
    def level(self) -> float:
        """
        Grey level of the 'level' background (0..255).
        """
    @property
    def min_mass(self) -> float:
        """
        Mass (grey levels x pixels) below which a frame has no target.
        """
    @property
    def n(self) -> int:
        """
        Frames in the running-mean background (1..255).
        """
    @property
    def threshold(self) -> float:
        """
        Grey levels by which a pixel must differ from the background to count.
        """
    @property
    def weighting(self) -> str:
        """
        'mask' (each counted pixel weighs 1) or 'difference' (weighted by I_k, eq 151-152).
        """
class StereoTrack:
    """
    One stereo frame's result of StereoCentroidTracker.update: both centroids and their triangulated point.
    """
    @property
    def found(self) -> bool:
        """
        Both centroids found and their rays meet in front of both cameras.
        """
    @property
    def gap(self) -> float:
        """
        Length of the common perpendicular of the two rays (world units); NaN unless both centroids were found.
        """
    @property
    def left(self) -> Centroid:
        """
        The left image's Centroid.
        """
    @property
    def point(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) triangulated point in world coordinates; NaN unless both centroids were found and the rays are not parallel.
        """
    @property
    def right(self) -> Centroid:
        """
        The right image's Centroid.
        """
    @property
    def status(self) -> int:
        """
        Triangulation status: 0 ok, 1 parallel rays or no centroid pair, 2 behind a camera.
        """
class StereoCentroidTracker:
    """
    A CentroidTracker per camera of a StereoRig; the two centroids are back-projected and met (section 9.5, eq 153-154).
    """
    def __init__(self, rig: StereoRig, n: typing.SupportsInt | typing.SupportsIndex = 10, threshold: typing.SupportsFloat | typing.SupportsIndex = 20.0, min_mass: typing.SupportsFloat | typing.SupportsIndex = 2000.0, weighting: str = 'mask', background: str = 'mean', level: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        """
        Two CentroidTrackers with the same options and the rig's triangulation (eq 153-154).
        """
    def reset(self) -> None:
        """
        Forget both backgrounds (see CentroidTracker.reset).
        """
    def update(self, left: numpy.ndarray, right: numpy.ndarray) -> StereoTrack:
        """
        Process one stereo frame (uint8 (H,W) grey or (H,W,3) BGR each, C-contiguous); returns a StereoTrack. Raises ValueError for another dtype, shape, or a size that changed without reset().
        """
class Scene:
    """
    Objects for StereoRenderer: a textured background plane, boxes, balls, discs, markers.
    """
    def __init__(self) -> None:
        ...
    def add_ball(self, center: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, color: typing.Any = (60, 200, 60)) -> None:
        """
        Add a ball (sphere) of one colour: center (3,), radius in world units; color a grey level or (B, G, R). Its centre is ground-truth kind 2.
        """
    def add_box(self, center: typing.Any, half_size: typing.Any, rotation: typing.Any = None, color: typing.Any = (40, 140, 220)) -> None:
        """
        Add a flat-shaded box: center (3,) and half_size (3,) in world units, rotation (3,3) its axes as columns (None: world axes), color a grey level or (B, G, R). Its corners are ground-truth kind 1.
        """
    def add_disc(self, center: typing.Any, normal: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, color: typing.Any = (200, 80, 80)) -> None:
        """
        Add a flat disc: center (3,), normal (3,), radius in world units; color a grey level or (B, G, R). Its centre is ground-truth kind 3.
        """
    def add_marker(self, position: typing.Any, radius_px: typing.SupportsFloat | typing.SupportsIndex = 4.0, color: typing.Any = (255, 255, 255)) -> None:
        """
        Add a point target at position (3,), world coordinates, drawn as a filled image circle of radius_px pixels; color a grey level or (B, G, R). It is ground-truth kind 0.
        """
    def clear_markers(self) -> None:
        """
        Remove every marker (boxes, balls, discs stay).
        """
    def set_background(self, enabled: bool = True, origin: typing.Any = (-1.5, -1.2, 3.0), axis_u: typing.Any = (3.0, 0.0, 0.0), axis_v: typing.Any = (0.0, 2.4, 0.0), contrast: typing.SupportsFloat | typing.SupportsIndex = 50.0, base: typing.SupportsFloat | typing.SupportsIndex = 110.0, seed: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        """
        The background: a random-texture rectangle with corner origin and sides axis_u (width) and axis_v (height), world coordinates; contrast and base are grey levels (amplitude and mean; base is also the empty background); seed fixes the texture. enabled=False draws only the base grey.
        """
class StereoRenderer:
    """
    Renders a Scene from a StereoRig; returns (left, right, truth).
    """
    def __init__(self, rig: StereoRig) -> None:
        ...
    def render(self, scene: Scene, color: bool = False, blur_sigma: typing.SupportsFloat | typing.SupportsIndex = 0.0, noise_sigma: typing.SupportsFloat | typing.SupportsIndex = 0.0, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple[numpy.ndarray, numpy.ndarray, dict]:
        """
        truth: points (M,3), uv_left/uv_right (M,2), visible_left/right (M,), kind (M,) 0 marker 1 box corner 2 ball centre 3 disc centre.
        """
    @property
    def rig(self) -> StereoRig:
        """
        The StereoRig the images are rendered from.
        """
class HandEyeResult:
    """
    The result of hand_eye: X, Y, the verdict, residuals and conditioning.
    """
    def __repr__(self) -> str:
        ...
    @property
    def X(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4,4) the hand-eye pose: tool_T_camera (eye in hand) or base_T_camera (eye to hand); identity unless ok.
        """
    @property
    def X_linear(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4,4) X of the linear (SVD) motor solution, before refinement.
        """
    @property
    def Y(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4,4) the other end of the chain: base_T_board (eye in hand) or tool_T_board (eye to hand).
        """
    @property
    def axis_spread(self) -> float:
        """
        The largest angle (rad) between a motion's rotation axis and that of the largest turn.
        """
    @property
    def condition(self) -> float:
        """
        sigma_1 / sigma_6 of the stacked linear system: large for a nearly degenerate motion set.
        """
    @property
    def iterations(self) -> int:
        """
        Levenberg-Marquardt iterations of the last refinement.
        """
    @property
    def message(self) -> str:
        """
        The verdict in words: which motion to add when not ok.
        """
    @property
    def motions(self) -> int:
        """
        Motion pairs (i < j) in the linear solution.
        """
    @property
    def ok(self) -> bool:
        """
        status == 'ok'.
        """
    @property
    def reprojection_rms(self) -> typing.Any:
        """
        RMS distance of the reprojected board corners (px), or None without corners.
        """
    @property
    def rotation_rms(self) -> float:
        """
        RMS rotation residual of the chain (rad).
        """
    @property
    def status(self) -> str:
        """
        'ok', 'too_few_poses', 'no_rotation' or 'parallel_axes'.
        """
    @property
    def translation_rms(self) -> float:
        """
        RMS translation residual of the chain, in the input's length unit.
        """
class TargetPose:
    """
    The pose of a target from its image points: pose (4,4) object -> camera (x_cam = R x_obj + t; the left camera's for a rig), the reprojection errors and a status.
    """
    def __bool__(self) -> bool:
        """
        True when status is 'ok'.
        """
    def __repr__(self) -> str:
        ...
    @property
    def max_gap(self) -> float:
        """
        Stereo: the largest gap between a point's two rays (length unit); NaN for one camera.
        """
    @property
    def max_px(self) -> float:
        """
        Largest reprojection error of a point (px).
        """
    @property
    def ok(self) -> bool:
        """
        status == 'ok'.
        """
    @property
    def pose(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4,4) object -> camera homogeneous matrix [R t; 0 1] (left camera for a rig).
        """
    @property
    def rms_px(self) -> float:
        """
        RMS reprojection error (px; over both images for a rig).
        """
    @property
    def status(self) -> str:
        """
        'ok', 'behind' (a point behind a camera at the pose found) or 'failed' (no pose).
        """
def _opencv_hand_eye(robot_poses: typing.Any, camera_poses: typing.Any, method: str, setup: str = 'eye_in_hand') -> numpy.typing.NDArray[numpy.float64]:
    """
    X by cv::calibrateHandEye (tsai, park, horaud, andreff, daniilidis).
    """
def board_poses(corners: typing.Any, board_points: typing.Any, camera: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    (N,4,4) camera_T_board per view from (M,2) corner pixels of (M,3) board points, by cv::solvePnP with the camera's K and distortion.
    """
def detect_corners(image: numpy.ndarray, max_corners: typing.SupportsInt | typing.SupportsIndex = 100, quality: typing.SupportsFloat | typing.SupportsIndex = 0.01, min_distance: typing.SupportsFloat | typing.SupportsIndex = 10.0, block_size: typing.SupportsInt | typing.SupportsIndex = 3, subpix_window: typing.SupportsInt | typing.SupportsIndex = 5) -> numpy.typing.NDArray[numpy.float64]:
    """
    goodFeaturesToTrack + cornerSubPix, (N,2).
    """
def find_chessboard(image: numpy.ndarray, board: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (9, 6), subpix_window: typing.SupportsInt | typing.SupportsIndex = 11) -> typing.Any:
    """
    Inner chessboard corners (N,2), or None if the board is not found.
    """
def hand_eye(robot_poses: typing.Any, camera_poses: typing.Any = None, setup: str = 'eye_in_hand', *, refine: bool = True, min_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, min_axis_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_iterations: typing.SupportsInt | typing.SupportsIndex = 50, corners: typing.Any = None, board_points: typing.Any = None, camera: typing.Any = None) -> HandEyeResult:
    """
    Hand-eye calibration by motors from (N,4,4) robot poses base_T_tool and camera poses camera_T_board; with corners, board_points and a Camera also refined by the reprojection error (camera_poses may then be None: solvePnP gives them).  A degenerate motion set gives a status and a message, never a wrong X.
    """
def load_camera(path: str) -> Camera:
    """
    A camera from an OpenCV calibration file (camera_matrix, distortion_coefficients) or ROS camera_info YAML.
    """
def read_image(path: str, grey: bool = True) -> numpy.ndarray:
    """
    cv::imread as a uint8 numpy array (H,W) or (H,W,3) BGR.
    """
def read_video(path: str, grey: bool = True, max_frames: typing.SupportsInt | typing.SupportsIndex = -1) -> list:
    """
    Frames of a video (cv::VideoCapture) as a list; ValueError if the file cannot be opened or decodes to no frame.
    """
def robot_world_hand_eye(robot_poses: typing.Any, camera_poses: typing.Any, *, refine: bool = True) -> HandEyeResult:
    """
    AX = ZB (cv::calibrateRobotWorldHandEye's problem): X = tool_T_camera and Y = base_T_world from robot poses base_T_tool and camera poses camera_T_world, refined together.
    """
def save_camera(camera: Camera, path: str, ros: bool = False) -> None:
    """
    Write a camera's intrinsics, distortion and image size to path: an OpenCV FileStorage file (camera_matrix, distortion_coefficients), or ROS camera_info YAML with ros=True. Readable by load_camera.
    """
def target_pose(camera: typing.Any, object_points: typing.Any, pixels: typing.Any) -> TargetPose:
    """
    The pose of (N,3) object points (N >= 4, not collinear) seen at (N,2) pixels by a Camera (its K and distortion; its own pose is not used): cv::solvePnP's SQPnP, then Levenberg-Marquardt on the reprojection error.  Returns a TargetPose (object -> camera).
    """
def target_pose_stereo(rig: typing.Any, object_points: typing.Any, left_pixels: typing.Any, right_pixels: typing.Any) -> TargetPose:
    """
    The pose of (N,3) object points (N >= 3, not collinear) in the left camera of a StereoRig from their (N,2) pixels in both images: triangulation by lines (the midpoints of the rays' common perpendiculars), then the rigid (Kabsch) fit of the object points.  Returns a TargetPose (object -> left camera).
    """
