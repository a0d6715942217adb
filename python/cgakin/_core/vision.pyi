"""
Stereo vision: cameras as planes, calibration, triangulation, tracking.
"""
from __future__ import annotations
import cgakin._core
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Camera', 'Centroid', 'CentroidTracker', 'Scene', 'StereoCalibration', 'StereoCentroidTracker', 'StereoRenderer', 'StereoRig', 'StereoTrack', 'TriangulationResult', 'detect_corners', 'find_chessboard', 'load_camera', 'read_image', 'read_video', 'save_camera']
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
        ...
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        K [R | t]
        """
    @property
    def R(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def center(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def dist(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def image_size(self) -> tuple[int, int]:
        ...
    @property
    def t(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class TriangulationResult:
    """
    points (N,3), gap (N,) length of the common perpendicular, status (N,) 0 ok, 1 parallel rays (points NaN), 2 behind a camera.
    """
    @property
    def gap(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def points(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def status(self) -> numpy.typing.NDArray[numpy.uint8]:
        ...
class StereoCalibration:
    @property
    def corners_left(self) -> list:
        ...
    @property
    def corners_right(self) -> list:
        ...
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
    def rig(self) -> ...:
        ...
    @property
    def rms(self) -> float:
        """
        stereoCalibrate RMS reprojection error (px)
        """
    @property
    def rms_left(self) -> float:
        ...
    @property
    def rms_right(self) -> float:
        ...
    @property
    def used(self) -> list[int]:
        """
        indices of the pairs with the board found in both images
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
        ...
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
        ...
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
        ...
    @property
    def T(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def baseline(self) -> float:
        ...
    @property
    def left(self) -> Camera:
        ...
    @property
    def right(self) -> Camera:
        ...
class Centroid:
    def __bool__(self) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def found(self) -> bool:
        ...
    @property
    def mass(self) -> float:
        ...
    @property
    def pixels(self) -> int:
        ...
    @property
    def u(self) -> float:
        ...
    @property
    def v(self) -> float:
        ...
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
        ...
    def update(self, frame: numpy.ndarray) -> Centroid:
        """
        uint8 (H,W) grey or (H,W,3) BGR, C-contiguous; no copy.
        """
    @property
    def background(self) -> typing.Any:
        ...
    @property
    def background_model(self) -> str:
        ...
    @property
    def frames_in_background(self) -> int:
        ...
    @property
    def level(self) -> float:
        ...
    @property
    def min_mass(self) -> float:
        ...
    @property
    def n(self) -> int:
        ...
    @property
    def threshold(self) -> float:
        ...
    @property
    def weighting(self) -> str:
        ...
class StereoTrack:
    @property
    def found(self) -> bool:
        ...
    @property
    def gap(self) -> float:
        ...
    @property
    def left(self) -> Centroid:
        ...
    @property
    def point(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def right(self) -> Centroid:
        ...
    @property
    def status(self) -> int:
        ...
class StereoCentroidTracker:
    def __init__(self, rig: StereoRig, n: typing.SupportsInt | typing.SupportsIndex = 10, threshold: typing.SupportsFloat | typing.SupportsIndex = 20.0, min_mass: typing.SupportsFloat | typing.SupportsIndex = 2000.0, weighting: str = 'mask', background: str = 'mean', level: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        """
        Two CentroidTrackers with the same options and the rig's triangulation (eq 153-154).
        """
    def reset(self) -> None:
        ...
    def update(self, left: numpy.ndarray, right: numpy.ndarray) -> StereoTrack:
        ...
class Scene:
    """
    Objects for StereoRenderer: a textured background plane, boxes, balls, discs, markers.
    """
    def __init__(self) -> None:
        ...
    def add_ball(self, center: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, color: typing.Any = (60, 200, 60)) -> None:
        ...
    def add_box(self, center: typing.Any, half_size: typing.Any, rotation: typing.Any = None, color: typing.Any = (40, 140, 220)) -> None:
        ...
    def add_disc(self, center: typing.Any, normal: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, color: typing.Any = (200, 80, 80)) -> None:
        ...
    def add_marker(self, position: typing.Any, radius_px: typing.SupportsFloat | typing.SupportsIndex = 4.0, color: typing.Any = (255, 255, 255)) -> None:
        ...
    def clear_markers(self) -> None:
        ...
    def set_background(self, enabled: bool = True, origin: typing.Any = (-1.5, -1.2, 3.0), axis_u: typing.Any = (3.0, 0.0, 0.0), axis_v: typing.Any = (0.0, 2.4, 0.0), contrast: typing.SupportsFloat | typing.SupportsIndex = 50.0, base: typing.SupportsFloat | typing.SupportsIndex = 110.0, seed: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        ...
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
        ...
def detect_corners(image: numpy.ndarray, max_corners: typing.SupportsInt | typing.SupportsIndex = 100, quality: typing.SupportsFloat | typing.SupportsIndex = 0.01, min_distance: typing.SupportsFloat | typing.SupportsIndex = 10.0, block_size: typing.SupportsInt | typing.SupportsIndex = 3, subpix_window: typing.SupportsInt | typing.SupportsIndex = 5) -> numpy.typing.NDArray[numpy.float64]:
    """
    goodFeaturesToTrack + cornerSubPix, (N,2).
    """
def find_chessboard(image: numpy.ndarray, board: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (9, 6), subpix_window: typing.SupportsInt | typing.SupportsIndex = 11) -> typing.Any:
    """
    Inner chessboard corners (N,2), or None if the board is not found.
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
    Frames of a video (cv::VideoCapture) as a list.
    """
def save_camera(camera: Camera, path: str, ros: bool = False) -> None:
    ...
