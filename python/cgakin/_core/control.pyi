"""
Visual control: the visual Jacobian, the pan-tilt controller, IBVS.
"""
from __future__ import annotations
import cgakin._core
import cgakin._core.vision
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AcquisitionCore', 'ConstantVelocityKalman', 'FixationLoopCore', 'IbvsControllerCore', 'PanTiltControllerCore', 'ServoResult', 'SpiralSearchCore', 'StereoHeadCore', 'VisualServo', 'VisualServoOptions', 'camera_lines', 'damped_solve', 'image_velocity', 'motor_twist', 'point_feature_rates', 'point_interaction_matrix', 'twist_pose', 'visual_jacobian_chain', 'visual_jacobian_lines', 'wedge_pinv2', 'wedge_pinv2_apply', 'wedge_solve3']
class StereoHeadCore:
    """
    Compiled core of cgakin.control.StereoHead (use that class).
    """
    def __init__(self, pan_tilt: cgakin._core.PanTiltCore, baseline: typing.SupportsFloat | typing.SupportsIndex, camera: cgakin._core.vision.Camera) -> None:
        ...
    def fixation_jacobian(self, q: typing.Any) -> tuple[numpy.typing.NDArray[numpy.float64], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        """
        (x'_p (3,), J (3,3)) at q (3,) = (pan, tilt, depth): the columns j_i = x'_p . L'_i of eq 129 (134-136).
        """
    def fixation_point(self, q: typing.Any, depth: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        x'_p (3,): the point at depth on the optical axis at q (2,) = (pan, tilt) (eq 128).
        """
    def head_frame(self, q: typing.Any) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], numpy.typing.NDArray[numpy.float64]]:
        """
        (R_wc (3,3), origin (3,)) of the head camera frame at q (2,) or (3,): columns x right, y down, z the optical axis in world axes; origin the cameras' centre.
        """
    def rig(self, q: typing.Any) -> cgakin._core.vision.StereoRig:
        """
        The StereoRig of the two cameras at q (2,) = (pan, tilt) or (3,) (depth unused). ValueError for bad q.
        """
    def visual_jacobian(self, q: typing.Any, point: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 2]"]:
        """
        (4,2) eye-in-hand visual Jacobian (eq 113) of the fixed world point (3,): rows u_l, v_l, u_r, v_r (px), columns pan, tilt (per rad). ValueError for bad input or a point in a focal plane.
        """
    @property
    def baseline(self) -> float:
        """
        Distance between the two optical centres (length).
        """
    @property
    def camera(self) -> cgakin._core.vision.Camera:
        """
        The intrinsic Camera of both eyes (identity pose).
        """
    @property
    def chain(self) -> cgakin._core.Chain:
        """
        The (pan, tilt) Chain; its tip is the head camera frame (x right, y down, z optical axis).
        """
    @property
    def fixation_chain(self) -> cgakin._core.Chain:
        """
        The (pan, tilt, depth) Chain of section 9.1 (eq 125-128); its tip's origin is x'_p.
        """
    @property
    def home_center(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) the cameras' centre p2 at q = 0, world.
        """
    @property
    def size(self) -> float:
        """
        |h| + d2 of the PanTilt: the scale of the controllers' defaults.
        """
class PanTiltControllerCore:
    """
    Compiled core of cgakin.control.PanTiltController.
    """
    def __init__(self, head: StereoHeadCore, gain: typing.SupportsFloat | typing.SupportsIndex, max_rate: typing.Any, damping: typing.SupportsFloat | typing.SupportsIndex, singular_threshold: typing.SupportsFloat | typing.SupportsIndex, min_depth: typing.SupportsFloat | typing.SupportsIndex, max_depth: typing.SupportsFloat | typing.SupportsIndex, turn_angle: typing.SupportsFloat | typing.SupportsIndex = 2.0943951023931957) -> None:
        ...
    def step(self, q: typing.Any, target: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex, target_velocity: typing.Any = None) -> tuple:
        """
        One step at q (3,) (3-DOF law) or (2,) (2-DOF law) towards target (3,) or None, with the target's velocity (3,) fed forward (V = xdot_t - k e) or None: the tuple (rates, error, status, fixation, depth, singularity, damping, saturated, limited, dof, off_axis). ValueError for bad q, target, dt, target_velocity.
        """
    @property
    def head(self) -> StereoHeadCore:
        """
        The StereoHeadCore the controller steers.
        """
    @property
    def options(self) -> dict:
        """
        dict of gain, max_rate (3), damping, singular_threshold, min_depth, max_depth, turn_angle with the defaults resolved.
        """
class SpiralSearchCore:
    """
    Compiled core of cgakin.control.SpiralSearch.
    """
    @staticmethod
    def inscribed_half_angle(camera: cgakin._core.vision.Camera) -> float:
        """
        Half-angle (rad) of the cone inscribed in the camera's image.
        """
    def __init__(self, head: StereoHeadCore, speed: typing.SupportsFloat | typing.SupportsIndex, pitch: typing.SupportsFloat | typing.SupportsIndex, gain: typing.SupportsFloat | typing.SupportsIndex, max_rate: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(2)"]) -> None:
        ...
    def coverage_time(self, centre: typing.Any) -> float:
        """
        Seconds until the path from centre has passed within pitch/2 of every joint pair.
        """
    def rates(self, centre: typing.Any, t: typing.SupportsFloat | typing.SupportsIndex, q: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        The rates (2,) at q for the reference at t.
        """
    def reference(self, centre: typing.Any, t: typing.SupportsFloat | typing.SupportsIndex) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], float]:
        """
        (q (2,), qdot (2,), radius) of the reference at t.
        """
    @property
    def lower(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        Lower joint limits (pan, tilt).
        """
    @property
    def options(self) -> tuple:
        """
        (speed, pitch, gain, max_rate) with the defaults resolved.
        """
    @property
    def upper(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        Upper joint limits (pan, tilt).
        """
class AcquisitionCore:
    """
    Compiled core of cgakin.control.Acquisition.
    """
    def __init__(self, head: StereoHeadCore, acquire: bool, search: bool, coast: typing.SupportsInt | typing.SupportsIndex, handover_time: typing.SupportsFloat | typing.SupportsIndex, prior_distance: typing.SupportsFloat | typing.SupportsIndex, pattern: SpiralSearchCore) -> None:
        ...
    def command(self, rates: typing.Any, q: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        The rates to command (a new array).
        """
    def ray_target(self, rig: cgakin._core.vision.StereoRig, camera: typing.SupportsInt | typing.SupportsIndex, uv: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The point (3,) of the camera's ray through uv at the prior distance.
        """
    def reset(self) -> None:
        """
        Back to the state before the first frame.
        """
    def search_rates(self, q: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        The search's rates (2,) at q; the search clock advances by dt.
        """
    def set_distance(self, distance: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Record a triangulated target's distance from the cameras' centre (ignored unless finite, > 0).
        """
    def update(self, left: bool, right: bool, triangulated: bool, dropped: bool, q: typing.Any) -> str:
        """
        The phase of this frame (a string).
        """
    @property
    def options(self) -> tuple[bool, bool, int, float, float]:
        """
        (acquire, search, coast, handover_time, prior_distance) with the defaults resolved.
        """
    @property
    def phase(self) -> str:
        """
        The current phase (a string; holding before the first update).
        """
    @property
    def prior_distance(self) -> float:
        """
        Distance along a ray while acquiring: the last set_distance, or the option.
        """
    @property
    def search(self) -> SpiralSearchCore:
        """
        The SpiralSearchCore of the searching phase.
        """
    @property
    def search_centre(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        (pan, tilt) where the current search started.
        """
    @property
    def search_time(self) -> float:
        """
        Seconds since the search started.
        """
class IbvsControllerCore:
    """
    Compiled core of cgakin.control.IbvsController.
    """
    def __init__(self, head: StereoHeadCore, gain: typing.SupportsFloat | typing.SupportsIndex, max_rate: typing.Any, damping: typing.SupportsFloat | typing.SupportsIndex, singular_threshold: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def desired_features(self, depth: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (uv_left (2,), uv_right (2,)): the distortion-free pixels of the fixation point at depth, (cx +- fx b / (2 depth), cy). ValueError unless depth is finite and > 0.
        """
    def feature_jacobian(self, q: typing.Any, camera: typing.SupportsInt | typing.SupportsIndex, uv: typing.Any, depth: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        L J (2,2) of one camera (0 left, 1 right) at q (2,), pixel uv (2,) and depth Z: rows u, v (px), columns pan, tilt (per rad).
        """
    def step(self, q: typing.Any, uv_left: typing.Any, uv_right: typing.Any, uv_desired_left: typing.Any, uv_desired_right: typing.Any, depth: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], str, int, float, float, bool, bool]:
        """
        One IBVS step at q (2,); pixels (2,) or None: (rates (2,), error (4,) px, status, cameras, singularity, damping, saturated, limited). ValueError for non-finite input, depth <= 0 or dt <= 0.
        """
    @property
    def head(self) -> StereoHeadCore:
        """
        The StereoHeadCore the controller steers.
        """
    @property
    def options(self) -> dict:
        """
        dict of gain, max_rate (2), damping (px/rad), singular_threshold (px/rad) with the defaults resolved.
        """
class FixationLoopCore:
    """
    Compiled core of cgakin.control.FixationLoop.
    """
    def __init__(self, controller: PanTiltControllerCore, n: typing.SupportsInt | typing.SupportsIndex, threshold: typing.SupportsFloat | typing.SupportsIndex, min_mass: typing.SupportsFloat | typing.SupportsIndex, reset_on_motion: bool, background: str, level: typing.SupportsFloat | typing.SupportsIndex, acquisition: AcquisitionCore) -> None:
        ...
    def iterate(self, left: numpy.ndarray, right: numpy.ndarray, q: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> tuple[tuple, dict]:
        """
        Track both uint8 frames, triangulate at q (3,) = (pan, tilt, depth), take one controller step over dt: (step tuple as PanTiltControllerCore.step, track dict). GIL released. ValueError for bad frames, q, dt.
        """
    def reset(self) -> None:
        """
        Forget both trackers' background (the next frames rebuild it).
        """
class VisualServoOptions:
    """
    Gains and limits of VisualServo (see its C++ header).
    """
    def __getstate__(self) -> dict:
        ...
    def __init__(self, *, gain: typing.SupportsFloat | typing.SupportsIndex = 0.5, interaction: str = 'current', pinv_threshold: typing.SupportsFloat | typing.SupportsIndex = 1e-06, damping: typing.SupportsFloat | typing.SupportsIndex = 0.0, singular_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.001, max_rate: typing.Any = None, joint_limits: bool = True, limit_avoidance_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0, limit_avoidance_band: typing.SupportsFloat | typing.SupportsIndex = 0.1, min_points: typing.SupportsInt | typing.SupportsIndex = 3) -> None:
        """
        gain (1/s); interaction 'current' / 'desired' / 'mean'; pinv_threshold (ViSP's 1e-6); damping (lambda_max, 0: none) acting below singular_threshold (sigma_min / sigma_max); max_rate (dof,) or None; joint_limits; limit_avoidance_gain (1/s) and band (fraction of the range); min_points.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def to_dict(self) -> dict:
        """
        The options as a dict (the keyword arguments of the constructor).
        """
class ServoResult:
    """
    One VisualServo step: rates, error, twist, status and flags.
    """
    def __repr__(self) -> str:
        ...
    @property
    def condition(self) -> float:
        """
        sigma_min / sigma_max of J (NaN when features were lost).
        """
    @property
    def damping(self) -> float:
        """
        lambda used (0: the plain pseudo-inverse).
        """
    @property
    def error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        e = s - s* (2n,), NaN for points not visible; PBVS: the screw (6,).
        """
    @property
    def error_norm(self) -> float:
        """
        |e| over the visible rows (PBVS: |xi|).
        """
    @property
    def interaction(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        L used (2n, 6), zero rows for points not visible.
        """
    @property
    def jacobian(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Task Jacobian J = sign L W (2n, dof), or W (6, dof) for PBVS.
        """
    @property
    def limited(self) -> bool:
        """
        A joint limit clipped a rate.
        """
    @property
    def points(self) -> int:
        """
        Visible points used.
        """
    @property
    def rank(self) -> int:
        """
        Rank of J after the threshold.
        """
    @property
    def rates(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Joint rates (dof,), or the camera twist (6,) of a free camera.
        """
    @property
    def saturated(self) -> bool:
        """
        A rate bound scaled the rates.
        """
    @property
    def singular(self) -> bool:
        """
        sigma_min / sigma_max of J below singular_threshold.
        """
    @property
    def status(self) -> str:
        """
        'tracking', 'saturated', 'limited', 'singular' or 'lost_features'.
        """
    @property
    def twist(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        (v, w) of the camera (eye-to-hand: the body at the camera; PBVS eye-to-hand: the object) in its frame.
        """
class VisualServo:
    """
    Visual servoing of a free camera or a chain (ViSP's vpServo; see docs/servo.md).
    
    Build it with :meth:`free_camera`, :meth:`eye_in_hand` or :meth:`eye_to_hand`.  :meth:`ibvs` steers
    n image points (normalized coordinates) to desired ones, :meth:`pbvs` the target's pose to a desired
    pose (the error motor's screw).  The rates are joint rates (dof,) or, for a free camera, the camera
    twist (v, w) in the camera frame (move the camera by exp(rates dt), as vpSimulatorCamera).  Lost
    features, singular tasks, bounded and limited rates are reported in ServoResult.status.
    """
    @staticmethod
    def eye_in_hand(chain: typing.Any, camera_in_tip: typing.Any, options: typing.Any = None) -> VisualServo:
        """
        A camera on the chain's tip; camera_in_tip (4, 4): x_cam = R x_tip + t.
        """
    @staticmethod
    def eye_to_hand(chain: typing.Any, camera_in_world: typing.Any, options: typing.Any = None) -> VisualServo:
        """
        A fixed camera watching points of the tip; camera_in_world (4, 4): x_cam = R x_world + t.
        """
    @staticmethod
    def free_camera(options: typing.Any = None) -> VisualServo:
        """
        A free-flying camera: the rates are its twist (v, w).
        """
    def __getstate__(self) -> tuple[str, typing.Any, numpy.typing.NDArray[numpy.float64], dict]:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def camera_pose(self, q: typing.Any = None) -> numpy.typing.NDArray[numpy.float64]:
        """
        The camera's world -> camera pose (4, 4) at q (identity for a free camera).
        """
    def ibvs(self, q: typing.Any, points: typing.Any, depths: typing.Any, desired: typing.Any, desired_depths: typing.Any, *, dt: typing.SupportsFloat | typing.SupportsIndex, visible: typing.Any = None, error_rate: typing.Any = None) -> ServoResult:
        """
        One IBVS step: points, desired (n, 2) normalized image coordinates, depths, desired_depths (n,) > 0, dt > 0, visible (n,) bools, error_rate (2n,) the target's de/dt (feed-forward).  Returns ServoResult.
        """
    def pbvs(self, q: typing.Any, target_in_camera: typing.Any, desired_target_in_camera: typing.Any, *, dt: typing.SupportsFloat | typing.SupportsIndex, error_rate: typing.Any = None) -> ServoResult:
        """
        One PBVS step from the target's current and desired (4, 4) object -> camera poses; error_rate (6,) d xi/dt of the target's motion.  Returns ServoResult.
        """
    @property
    def chain(self) -> typing.Any:
        """
        The Chain (None for a free camera).
        """
    @property
    def dof(self) -> int:
        """
        Number of rates (the chain's dof, 6 for a free camera).
        """
    @property
    def mount(self) -> str:
        """
        'free_camera', 'eye_in_hand' or 'eye_to_hand'.
        """
    @property
    def options(self) -> VisualServoOptions:
        """
        The VisualServoOptions.
        """
class ConstantVelocityKalman:
    """
    Constant-velocity Kalman filter on ``dims`` independent coordinates (a 3-D target:
    3; n image points: 2n), for the feed-forward of a servo.
    
    Model per coordinate: state (x, v), x' = v, v' = w with w white noise of spectral
    density ``q`` (length^2/s^3: the continuous white-noise-acceleration model),
    discretized exactly over each step T: F = [[1, T], [0, 1]],
    Q = q [[T^3/3, T^2/2], [T^2/2, T]]; measurement z = x + n, n of standard deviation
    ``r`` (length).  ``q`` and ``r`` are scalars or arrays (dims,).  The steady-state
    gains depend on the tracking index lambda = sqrt(q T^3) / r only.
    
    Start: the first measurement sets the position.  With ``initial_velocity_std`` =
    inf (default) the velocity is unknown until a second measurement at a later time,
    then v = (z2 - z1) / D exactly (the two-point start, the limit of an infinite prior
    variance); a finite value starts the ordinary filter from v = 0 with that standard
    deviation (length/s).
    
    ``predict(dt)``, ``update(z)``, ``step(dt, z=None)`` (z None: a missing measurement,
    predict only), ``reset()``; ``position``, ``velocity`` (dims,), ``covariance``
    (dims, 2, 2); ``nis(z)`` (the normalized innovation squared of a measurement,
    chi-square with dims degrees of freedom under the model: a gate) and ``last_nis``.
    Bad parameters, shapes or non-finite values raise ValueError.  Picklable with its
    state.
    """
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, dims: typing.Any, q: typing.Any, r: typing.Any, initial_velocity_std: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        """
        dims (whole number >= 1), q (>= 0, length^2/s^3) and r (> 0, length): scalars or (dims,); initial_velocity_std (> 0, length/s; inf: the two-point start). ValueError for bad values.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def nis(self, z: typing.Any) -> float:
        """
        The normalized innovation squared sum_i (z_i - x_i)^2 / (P11_i + r_i^2) of z (dims,) against the prediction (NaN before the velocity is known): compare with a chi-square quantile of dims degrees of freedom to gate outliers.
        """
    def predict(self, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Time update over dt (s, finite, > 0). ValueError for a bad dt.
        """
    def reset(self) -> None:
        """
        Forget every measurement (back to stage 0).
        """
    def step(self, dt: typing.SupportsFloat | typing.SupportsIndex, z: typing.Any = None) -> None:
        """
        predict(dt), then update(z) unless z is None (a missing measurement: predict only).
        """
    def update(self, z: typing.Any) -> None:
        """
        Measurement update with z (dims,), finite. ValueError for a bad z.
        """
    @property
    def covariance(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (dims, 2, 2) the covariance of (position, velocity) per coordinate (inf where unknown).
        """
    @property
    def dims(self) -> int:
        """
        The number of coordinates filtered.
        """
    @property
    def has_velocity(self) -> bool:
        """
        True once the velocity is estimated (stage 2).
        """
    @property
    def initial_velocity_std(self) -> float:
        """
        The velocity's prior standard deviation (length/s; inf: the two-point start).
        """
    @property
    def innovation(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (dims,) z - the predicted position at the last update (NaN if none).
        """
    @property
    def last_nis(self) -> float:
        """
        The normalized innovation squared of the last update (NaN if it started the filter).
        """
    @property
    def position(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (dims,) the estimated position (NaN before any measurement).
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (dims,) the acceleration's spectral density per coordinate (length^2/s^3).
        """
    @property
    def r(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (dims,) the measurement's standard deviation per coordinate (length).
        """
    @property
    def stage(self) -> int:
        """
        0: no measurement yet; 1: a position, the velocity unknown; 2: both estimated.
        """
    @property
    def velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (dims,) the estimated velocity (length/s; 0 until it is estimated).
        """
def camera_lines(camera: cgakin._core.vision.Camera) -> tuple[cgakin._core.Multivector, cgakin._core.Multivector]:
    """
    (L_x, L_y) = (pi1 ^ pi3, pi2 ^ pi3) (eqs 109-110).
    """
def damped_solve(J: typing.Any, V: typing.Any, damping: typing.SupportsFloat | typing.SupportsIndex, singular_threshold: typing.SupportsFloat | typing.SupportsIndex) -> tuple:
    """
    (U, h, lambda) of the controller's damped solve.
    """
def image_velocity(camera: cgakin._core.vision.Camera, X: cgakin._core.Multivector, Xdot: cgakin._core.Multivector) -> numpy.typing.NDArray[numpy.float64]:
    """
    Image velocity (2,) in pixels per unit time of the conformal point X moving with the conformal velocity Xdot past the fixed, distortion-free camera (eqs 106-111, sign of 107). ValueError in the focal plane.
    """
def motor_twist(pose: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
    """
    The twist (v, w) (6,) whose exponential for unit time is the rigid pose (4, 4): the screw of its motor.
    """
def point_feature_rates(points: typing.Any, depths: typing.Any, velocities: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    de/dt (2n,) of n image points (n, 2) at depths (n,) whose 3-D points move with velocities (n, 3) in the camera frame past a still camera: the error_rate (feed-forward) of VisualServo.ibvs for a moving target.
    """
def point_interaction_matrix(x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex, Z: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    ViSP's vpFeaturePoint interaction matrix (2,6) at normalized coordinates (x, y) and depth Z: columns (v_x, v_y, v_z, w_x, w_y, w_z) of the camera twist in the camera frame. ValueError for non-finite input or Z = 0.
    """
def twist_pose(twist: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    The rigid pose (4, 4) of the twist (v, w) applied for unit time (the inverse of motor_twist).
    """
def visual_jacobian_chain(camera: typing.Any, chain: cgakin._core.Chain, q: typing.Any, point: typing.Any, case: str) -> numpy.typing.NDArray[numpy.float64]:
    """
    Kernel of cgakin.control.visual_jacobian with a chain at q (dof,): (2,dof) for a Camera, (4,dof) for a StereoRig; case 'eye_in_hand' or 'eye_to_hand'. ValueError for bad input or the focal plane.
    """
def visual_jacobian_lines(camera: typing.Any, lines: collections.abc.Sequence[cgakin._core.Multivector], point: typing.Any, case: str, reference: bool = False) -> numpy.typing.NDArray[numpy.float64]:
    """
    Kernel of cgakin.control.visual_jacobian with the moved joint lines L'_j (Multivectors): (2,n) or (4,n); reference=True evaluates eq 113 with the Multivector products instead of the fast kernel.
    """
def wedge_pinv2(J: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 3]"]:
    """
    J^+ (2,3) of J = (j1 j2) in wedges (eqs 145-147, (147) corrected).
    """
def wedge_pinv2_apply(J: typing.Any, V: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    U = (j1 ^ j2)^-1 . (V ^ j2, j1 ^ V) (eq 148).
    """
def wedge_solve3(J: typing.Any, V: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    U = J^-1 V by Cramer's rule in wedges (eq 137).
    """
