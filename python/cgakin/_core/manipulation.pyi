"""
Manipulation by geometry (section 8) and grasping by circles (section 10).
"""
from __future__ import annotations
import cgakin._core
import cgakin._core.vision
import numpy
import numpy.typing
import typing
__all__: list[str] = ['GraspControllerCore', 'GraspLoopCore', 'circle_frame', 'error_motor', 'error_motor_construction', 'grasp_corner_indices', 'grasp_measure', 'grasping_circle', 'gripper_circle', 'marker_centroids', 'oriented_circle', 'sphere_path', 'touch_point', 'weld_path']
class GraspControllerCore:
    """
    Compiled core of cgakin.manipulation.GraspController.
    """
    def __init__(self, arm: cgakin._core.Arm5Core, gains: dict = {}) -> None:
        ...
    def gripper_circle_at(self, q: typing.Any, rho: typing.SupportsFloat | typing.SupportsIndex) -> tuple[cgakin._core.Multivector, dict]:
        """
        (z_h, frame dict): the IPNS gripper circle of radius rho about the tool point at q (5,), axis the tool direction, and its centre / axis / radius.
        """
    def run(self, z_t: cgakin._core.Multivector, q0: typing.Any, rho: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex = 60) -> tuple[str, list, numpy.typing.NDArray[numpy.float64]]:
        """
        The closed loop in pure geometry from q0 (5,) to the target circle z_t, GIL released: (status 'converged' / 'unreachable' / 'moving' (step bound hit), list of step dicts, final q (5,)).
        """
    def step(self, z_h: cgakin._core.Multivector, z_t: cgakin._core.Multivector, q_current: typing.Any) -> dict:
        """
        One step of eqs 170-172 and the IK from the IPNS gripper circle z_h towards the target circle z_t at q_current (5,): a dict (status, error, delta_theta, delta_d, halvings, z_h_next, next, pose, q, branch, joint_step, reconfiguration, distance_after, angle_after).
        """
    @property
    def gains(self) -> dict:
        """
        dict of the gains, caps and tolerances (the constructor's keys, defaults filled in).
        """
    @property
    def max_translation_step(self) -> float:
        """
        Cap on the translation per step: max_translation_step_rel (d1 + d2 + d3), length.
        """
    @property
    def tol_angle(self) -> float:
        """
        Angle tolerance of convergence (rad).
        """
    @property
    def tol_distance(self) -> float:
        """
        Absolute distance tolerance of convergence: tol_distance_rel (d1 + d2 + d3), length.
        """
class GraspLoopCore:
    """
    Compiled core of cgakin.sim.GraspLoop (one iteration on images).
    """
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, controller: GraspControllerCore, head_from_arm: typing.Any, box_half: typing.SupportsFloat | typing.SupportsIndex, box_prior: typing.Any, markers_in_tool: typing.Any, rho: typing.SupportsFloat | typing.SupportsIndex = 0.03, dt: typing.SupportsFloat | typing.SupportsIndex = 0.1, gate_px: typing.SupportsFloat | typing.SupportsIndex = 6.0, clear_px: typing.SupportsFloat | typing.SupportsIndex = 15.0, hold_object: bool = True, window_px: typing.SupportsFloat | typing.SupportsIndex = 5.0, marker_level: typing.SupportsFloat | typing.SupportsIndex = 200.0, max_corners: typing.SupportsInt | typing.SupportsIndex = 300, roi_px: typing.SupportsFloat | typing.SupportsIndex = 20.0, min_corner_strength: typing.SupportsFloat | typing.SupportsIndex = 20.0, max_ray_gap_px: typing.SupportsFloat | typing.SupportsIndex = 1.0, model_px: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def reset(self) -> None:
        """
        Forget the chosen corners and the held object.
        """
    def step(self, rig: cgakin._core.vision.StereoRig, left: numpy.ndarray, right: numpy.ndarray, q: typing.Any) -> dict:
        """
        One iteration on the frames taken by rig at the arm's joints q (5,): a dict (GIL released).
        """
    @property
    def corner_index(self) -> typing.Any:
        """
        x1..x4 as indices into box_corners (None before the first step).
        """
    @property
    def held_count(self) -> int:
        """
        How many clean object measurements the held object's mean has.
        """
    @property
    def held_x(self) -> typing.Any:
        """
        The held object: the mean (4,3) of the clean corner measurements x1..x4 (arm frame), None before the first.
        """
    @property
    def options(self) -> dict:
        """
        The loop's options (rho, dt, gates, detector settings) as a dict.
        """
def circle_frame(z: cgakin._core.Multivector, form: str = 'ipns') -> dict:
    """
    Centre, unit axis and radius of a real circle (closed form).
    """
def error_motor(z_h: cgakin._core.Multivector, z_t: cgakin._core.Multivector, form: str = 'ipns') -> dict:
    """
    Eqs 162-169 in closed form.
    """
def error_motor_construction(z_h: cgakin._core.Multivector, z_t: cgakin._core.Multivector) -> dict:
    """
    The paper's blades of eqs 162-169 (IPNS circles in).
    """
def grasp_corner_indices(T_box: typing.Any, half: typing.SupportsFloat | typing.SupportsIndex, eye: typing.Any) -> numpy.typing.NDArray[numpy.int64]:
    """
    Indices (4,) into box_corners of x1, x2, x3 (base; x1 nearest eye) and x4 (top above x2).
    """
def grasp_measure(left: numpy.ndarray, right: numpy.ndarray, rig: cgakin._core.vision.StereoRig, arm_from_head: typing.Any, corners_prior: typing.Any, markers_predicted: typing.Any, markers_in_tool: typing.Any, gate_px: typing.SupportsFloat | typing.SupportsIndex = 6.0, window_px: typing.SupportsFloat | typing.SupportsIndex = 5.0, marker_level: typing.SupportsFloat | typing.SupportsIndex = 200.0, max_corners: typing.SupportsInt | typing.SupportsIndex = 300, roi_px: typing.SupportsFloat | typing.SupportsIndex = 20.0, min_corner_strength: typing.SupportsFloat | typing.SupportsIndex = 20.0, max_ray_gap_px: typing.SupportsFloat | typing.SupportsIndex = 1.0, model_px: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> dict:
    """
    Corners and markers of one stereo pair, triangulated into the arm's frame, the corners checked against the box model of corners_prior (a dict; 'corners' and 'reason' give the verdict).
    """
def grasping_circle(points: typing.Any) -> dict:
    """
    Eqs 155-158 ((157) corrected) from the rows x1, x2, x3 (base) and x4 (top) of a (4,3) array.
    """
def gripper_circle(p_h: typing.Any, a: typing.Any, b: typing.Any, rho: typing.SupportsFloat | typing.SupportsIndex) -> dict:
    """
    Eqs 159-161 ((160) read as the OPNS plane).
    """
def marker_centroids(image: numpy.ndarray, predicted: typing.Any, window_px: typing.SupportsFloat | typing.SupportsIndex, level: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.bool]]:
    """
    Intensity-weighted centroids of the pixels above level about each predicted pixel: (uv (k,2), found (k,)).
    """
def oriented_circle(center: typing.Any, normal: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex) -> cgakin._core.Multivector:
    """
    IPNS circle s ^ pi of unit weight whose axis is +normal.
    """
def sphere_path(arm: cgakin._core.Arm5Core, points: typing.Any, gamma: typing.SupportsFloat | typing.SupportsIndex, angles: typing.Any, q_current: typing.Any) -> dict:
    """
    Following a sphere through four points (4,3) at distance gamma (section 8.3) at (azimuth, polar) angles (N,2) rad: dict of status, S_opns, S, center, radius, D_gamma, D_d, S_1, S_2 and path.
    """
def touch_point(arm: cgakin._core.Arm5Core, p_t: typing.Any, q_current: typing.Any, steps: typing.SupportsInt | typing.SupportsIndex = 20) -> dict:
    """
    Touching a point (section 8.1): dict of reach, reason, branches, chosen (-1: none), q_goal, S_t, S_e and path (a joint path of steps equal increments from q_current). ValueError for bad input or steps < 1.
    """
def weld_path(arm: cgakin._core.Arm5Core, plane_a: typing.Any, plane_b: typing.Any, gamma: typing.SupportsFloat | typing.SupportsIndex, from_: typing.Any, to: typing.Any, steps: typing.SupportsInt | typing.SupportsIndex, q_current: typing.Any) -> dict:
    """
    Following the line of two planes (section 8.2), each given by three points (3,3): dict of status, the planes, l, l1, l2, T1, T2, T_L, point, direction and path. ValueError for bad input.
    """
