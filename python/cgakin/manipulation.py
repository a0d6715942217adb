"""cgakin.manipulation: manipulation by geometry (paper section 8) and grasping by
circles (section 10), on the paper's 5-DOF arm :class:`cgakin.ik.Arm5`.

Tasks (section 8), each returning its construction (planes, lines, spheres as
:class:`cgakin.Multivector`), the Cartesian path, the joint path and the
reachability of every waypoint (unreachable waypoints keep their place, with NaN
joints, and their stretches are listed):

* :func:`touch_point` (8.1): verdict, every IK branch, the nearest branch within the
  limits and a joint path interpolated to it.
* :func:`weld_path` (8.2): two planes from three points each, their line l, the guide
  lines l' (gamma above l) and l'' (d3 further), the tool stepping along l.
* :func:`sphere_path` (8.3): the sphere of four points, the guide spheres dilated about
  its centre, the tool following it at distance gamma, pointing at the centre.

Grasping (section 10): :func:`grasping_circle` (155-158), :func:`gripper_circle`
(159-161), :func:`error_motor` (162-169) and :class:`GraspController` (170-172).
Circles are IPNS bivectors (the paper's plain symbols) of unit weight, oriented:
the grasping circle's axis points from the top corner x4 towards the base, the
gripper circle's axis is the tool direction.  The corrections to the printed
equations are listed in ``docs/paper-errata.md`` and at the C++ code.
Points are (3,) arrays, point sets (k,3), joints (5,); wrong shapes raise ValueError.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._arrays import count, real_array
from ._core import manipulation as _m

__all__ = [
    "CircleFrame", "GraspingCircle", "GripperCircle", "ErrorMotor", "ErrorMotorConstruction",
    "GraspStep", "GraspRun", "GraspController", "TaskPath", "TouchTask", "WeldTask", "SphereTask",
    "circle_frame", "oriented_circle", "grasping_circle", "gripper_circle", "error_motor",
    "error_motor_construction", "touch_point", "weld_path", "sphere_path", "triangulate_targets",
]


def _touch_arms_kind(arm) -> bool:
    from ._workspace_arms import is_pose_arm

    return is_pose_arm(arm)


def _core_arm(arm):
    return getattr(arm, "_core", arm)


def _points(x, k, what):
    a = real_array(x, "x")
    if a.shape != (k, 3):
        raise ValueError(f"{what}: expected shape ({k},3), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what} contains NaN or infinity")
    return a


@dataclass
class CircleFrame:
    """Centre (3,), unit axis ``normal`` (3,) and radius of a circle."""

    center: np.ndarray
    normal: np.ndarray
    radius: float


def _frame(d) -> CircleFrame:
    return CircleFrame(d["center"], d["normal"], d["radius"])


def circle_frame(z, form: str = "ipns") -> CircleFrame:
    """Centre, axis and radius of a real circle (closed form; the sign of z is the axis)."""
    return _frame(_m.circle_frame(z, form))


def oriented_circle(center, normal, radius):
    """The IPNS circle s ^ pi of unit weight with centre, axis +normal and radius."""
    return _m.oriented_circle(center, normal, float(radius))


@dataclass
class GraspingCircle:
    """Section 10.1: ``z_b_opns`` (155), ``pi_b`` (156, unit normal), ``translator`` (157,
    corrected: by +h/2 along the normal, towards x4), ``z_b`` the base circle, ``z_t`` (158)
    the grasping circle, their frames ``base`` and ``target``, and ``height`` of x4."""

    z_b_opns: object
    pi_b: object
    translator: object
    z_b: object
    z_t: object
    base: CircleFrame
    target: CircleFrame
    height: float


def grasping_circle(x1, x2=None, x3=None, x4=None) -> GraspingCircle:
    """The grasping circle from the base corners x1, x2, x3 and the top corner x4
    (eqs 155-158), given as four (3,) points or one (4,3) array."""
    X = _points(x1 if x2 is None else [x1, x2, x3, x4], 4, "points")
    d = _m.grasping_circle(X)
    return GraspingCircle(d["z_b_opns"], d["pi_b"], d["translator"], d["z_b"], d["z_t"],
                          _frame(d["base"]), _frame(d["target"]), d["height"])


@dataclass
class GripperCircle:
    """Section 10.2: ``S_h`` (159), ``pi_h_opns`` (160 as printed: the starred plane),
    ``pi_h`` its plain form, ``z_h`` = S_h ^ pi_h (161) and its ``frame``."""

    S_h: object
    pi_h_opns: object
    pi_h: object
    z_h: object
    frame: CircleFrame


def gripper_circle(p_h, a, b, rho) -> GripperCircle:
    """The gripper circle of centre p_h and radius rho in the plane of p_h, a, b; its axis
    is (a - p_h) x (b - p_h) (eqs 159-161)."""
    d = _m.gripper_circle(p_h, a, b, float(rho))
    return GripperCircle(d["S_h"], d["pi_h_opns"], d["pi_h"], d["z_h"], _frame(d["frame"]))


@dataclass
class ErrorMotor:
    """Eqs 162-169: ``center_h``, ``center_t``, ``translation_direction`` (unit, along l_T),
    ``distance`` d, ``axis_h``, ``axis_t`` (unit), ``rotation_direction`` (l_r through
    center_h, along n_h x n_t), ``angle`` theta in [0, pi], the ``rotation`` motor and the
    full ``motor`` (translation after rotation) taking z_h onto z_t.  ``axes`` is
    ``"general"``, ``"parallel"`` (167 vanishes, no rotation) or ``"antiparallel"`` (167
    vanishes, an axis normal to n_h is chosen); ``centers_coincide`` if d is 0."""

    axes: str
    centers_coincide: bool
    center_h: np.ndarray
    center_t: np.ndarray
    translation_direction: np.ndarray
    distance: float
    axis_h: np.ndarray
    axis_t: np.ndarray
    rotation_direction: np.ndarray
    angle: float
    rotation: object
    motor: object


def error_motor(z_h, z_t, form: str = "ipns") -> ErrorMotor:
    """The error motor from the gripper circle z_h to the grasping circle z_t (162-169)."""
    return ErrorMotor(**_m.error_motor(z_h, z_t, form))


@dataclass
class ErrorMotorConstruction:
    """The paper's blades of 162-169: ``s_h``, ``s_t`` (162-163), ``l_T_opns`` (164) and
    ``d`` = |l_T*|, ``l_h_opns``, ``l_t_opns`` (165-166), ``pi_th_opns`` (167),
    ``l_r_opns`` (168), ``cos_theta`` (169)."""

    s_h: object
    s_t: object
    l_T_opns: object
    d: float
    l_h_opns: object
    l_t_opns: object
    pi_th_opns: object
    l_r_opns: object
    cos_theta: float


def error_motor_construction(z_h, z_t) -> ErrorMotorConstruction:
    """Eqs 162-169 as printed (generic algebra), for plots and checks."""
    return ErrorMotorConstruction(**_m.error_motor_construction(z_h, z_t))


@dataclass
class GraspStep:
    """One control step: ``status`` ("moving", "converged", "unreachable"), the ``error``
    before it, the increments ``delta_theta`` (170) and ``delta_d`` (171), ``halvings``,
    the new gripper circle ``z_h_next`` (172) and its frame ``next``, the reached ``pose``
    (4,4) and joints ``q`` (5,) of the nearest branch (``branch`` label), the largest joint
    motion ``joint_step``, ``reconfiguration`` (a jump above ``max_joint_step`` that halving
    the step did not remove: another branch was forced), and the errors
    ``distance_after``, ``angle_after`` of z_h_next against z_t."""

    status: str
    error: ErrorMotor
    delta_theta: float
    delta_d: float
    halvings: int
    z_h_next: object
    next: CircleFrame
    pose: np.ndarray
    q: np.ndarray
    branch: str
    joint_step: float
    reconfiguration: bool
    distance_after: float
    angle_after: float


def _step(d) -> GraspStep:
    d = dict(d)
    d["error"] = ErrorMotor(**d["error"])
    d["next"] = _frame(d["next"])
    return GraspStep(**d)


@dataclass
class GraspRun:
    """A geometric closed loop: final ``status``, every ``steps`` entry, final joints ``q``.
    ``distances`` and ``angles`` (k,) are the errors before each step."""

    status: str
    steps: list
    q: np.ndarray

    @property
    def distances(self) -> np.ndarray:
        """(k,) |c_t - c_h| before each step (length)."""
        return np.array([s.error.distance for s in self.steps])

    @property
    def angles(self) -> np.ndarray:
        """(k,) angle between the circles' axes before each step (rad)."""
        return np.array([s.error.angle for s in self.steps])


class GraspController:
    """Grasp control on an :class:`cgakin.ik.Arm5` (eqs 170-172).

    Each step moves the gripper circle by Delta theta = min(rotation_gain theta,
    max_rotation_step) about l_r and Delta d = min(translation_gain d,
    max_translation_step_rel (d1+d2+d3)) along l_T, and solves the arm for the new circle
    (tool point = its centre, tool direction = its axis), taking the branch within the
    limits nearest to the current joints; unreachable steps, and steps that would move a joint
    by more than ``max_joint_step`` (0.5 rad), are halved up to ``max_halvings`` times.  Defaults: gains 0.5 (the error halves each step, monotonically),
    caps 0.25 rad and 0.1 (d1+d2+d3), convergence at 1e-6 (d1+d2+d3) and 1e-6 rad; from any
    start within 2 (d1+d2+d3) and pi it needs at most 39 steps when no step is shortened
    (shortened steps add to it; the tests bound the loop by 60 steps).  Keyword arguments override
    the gains (``rotation_gain``, ``translation_gain``, ``max_rotation_step``,
    ``max_translation_step_rel``, ``tol_distance_rel``, ``tol_angle``, ``max_halvings``,
    ``max_joint_step``).
    """

    def __init__(self, arm, **gains):
        self.arm = arm
        self._core = _m.GraspControllerCore(_core_arm(arm), gains)

    gains = property(lambda self: self._core.gains, doc="dict of the gains, caps and tolerances, defaults filled in")

    def __reduce__(self):
        # the arm and the resolved gains rebuild the same controller (it holds no other state)
        return (_grasp_controller, (self.arm, dict(self._core.gains)))

    tol_distance = property(lambda self: self._core.tol_distance,
                            doc="absolute distance tolerance of convergence, tol_distance_rel (d1+d2+d3)")
    tol_angle = property(lambda self: self._core.tol_angle, doc="angle tolerance of convergence (rad)")

    def step(self, z_h, z_t, q_current) -> GraspStep:
        """One step of 162-172 and the IK from the circles z_h (gripper) and z_t (target)."""
        return _step(self._core.step(z_h, z_t, real_array(q_current, "q_current")))

    def gripper_circle_at(self, q, rho):
        """(z_h, frame) of the gripper circle of radius rho at the tool point of fk(q), axis
        the tool direction (from the markers p_t, p_t + rho x, p_t + rho y of the frame)."""
        z, f = self._core.gripper_circle_at(real_array(q, "q"), float(rho))
        return z, _frame(f)

    def run(self, z_t, q0, rho, max_steps: int = 60) -> GraspRun:
        """The loop in pure geometry (fk -> gripper circle -> step -> IK) until converged,
        unreachable, or max_steps; GIL released."""
        status, steps, q = self._core.run(z_t, real_array(q0, "q0"), float(rho), count(max_steps, "max_steps"))
        return GraspRun(status, [_step(s) for s in steps], q)


def triangulate_targets(rig, uv_left, uv_right, rig_to_arm=None):
    """Points seen in both images -> targets in the arm's frame (section 8.1).

    ``uv_left``, ``uv_right`` (N,2) pixels of the same points; the back-projected rays
    are met by :meth:`cgakin.vision.StereoRig.triangulate` (the midpoint of their common
    perpendicular), then mapped by ``rig_to_arm`` (4,4), the pose of the rig's world frame
    in the arm's frame (default: the same frame).  Returns ``(points (N,3), gap (N,),
    status (N,))``; status 0 ok, 1 parallel rays (points NaN), 2 behind a camera.
    """
    res = rig.triangulate(real_array(uv_left, "uv_left"), real_array(uv_right, "uv_right"))
    X = np.asarray(res.points, float)
    if rig_to_arm is not None:
        T = real_array(rig_to_arm, "rig_to_arm")
        if T.shape != (4, 4):
            raise ValueError(f"rig_to_arm: expected shape (4,4), got {T.shape}")
        if not np.all(np.isfinite(T)) or not np.allclose(T[3], [0, 0, 0, 1]):
            raise ValueError("rig_to_arm: expected a finite homogeneous pose with last row (0, 0, 0, 1)")
        R = T[:3, :3]
        defect = np.abs(R.T @ R - np.eye(3)).max()
        if defect > 1e-6 or np.linalg.det(R) <= 0:
            raise ValueError(f"rig_to_arm: expected a rigid pose (|R^T R - 1| <= 1e-6, det R > 0), got "
                             f"|R^T R - 1| = {defect:.3g}, det R = {np.linalg.det(R):.3g}")
        X = X @ T[:3, :3].T + T[:3, 3]
    return X, np.asarray(res.gap), np.asarray(res.status)


@dataclass
class TaskPath:
    """Waypoints: tool points ``p_t`` (N,3), wrist points ``p_2`` (N,3) (the tool line runs
    p_2 -> p_t), joints ``q`` (N,5) (NaN where unreachable), ``reachable`` (N,),
    ``joint_step`` (N,) the largest joint motion from the previous reachable waypoint (a large
    one is a reconfiguration), the Arm5 verdict ``reach`` and ``branch`` label of each,
    ``unreachable_stretches`` [(first, last)]."""

    p_t: np.ndarray
    p_2: np.ndarray
    q: np.ndarray
    reachable: np.ndarray
    joint_step: np.ndarray
    reach: list
    branch: list
    unreachable_stretches: list

    def __len__(self) -> int:
        return len(self.reach)


@dataclass
class TouchTask:
    """Section 8.1: ``reach`` / ``reason`` of p_t, every branch (``solutions`` (k,5),
    ``labels``, ``within_limits``), the ``chosen`` index (-1: none) and ``q_goal``, the
    spheres ``S_t`` and ``S_e``, and the interpolated ``path``."""

    reach: str
    reason: str
    solutions: np.ndarray
    labels: list
    within_limits: np.ndarray
    chosen: int
    q_goal: np.ndarray
    S_t: object
    S_e: object
    path: TaskPath


def touch_point(arm, p_t, q_current, steps: int = 20, approach=None, rolls: int = 36,
                arm_angles: int = 12) -> TouchTask:
    """Touch the point p_t (e.g. triangulated) from q_current (section 8.1).

    ``arm``: an :class:`cgakin.ik.Arm5` (the paper's construction: the verdict of S_t and
    S_e, every branch, the interpolated path of tool points), or a 6R / 7R closed-form
    solver (:class:`cgakin.ik.UrArm`, :class:`~cgakin.ik.OpwArm`, :class:`~cgakin.ik.SrsArm`,
    a :class:`~cgakin.ik.ChainIk` of :func:`cgakin.ik.for_chain`): the tool's z axis along
    ``approach`` (default straight down, (0, 0, -1)) at p_t, ``rolls`` turns about it
    (and ``arm_angles`` arm angles of an SRS arm) solved in closed form; the branch within
    the limits nearest to q_current is chosen and the path interpolates the joints
    (``S_t``, ``S_e`` are None; ``path.p_2`` is a point of the last axis)."""
    if _touch_arms_kind(arm):
        from ._touch_arms import touch

        return touch(arm, p_t, q_current, steps, (0.0, 0.0, -1.0) if approach is None else approach, rolls,
                     arm_angles)
    if approach is not None:
        raise ValueError("approach: the 5-DOF arm's tool direction comes from the construction of section 8.1; "
                         "approach is for a 6R or 7R arm")
    d = _m.touch_point(_core_arm(arm), p_t, real_array(q_current, "q_current"), int(steps))
    b = d["branches"]
    return TouchTask(d["reach"], d["reason"], b["solutions"], list(b["labels"]), b["within_limits"],
                     d["chosen"], d["q_goal"], d["S_t"], d["S_e"], TaskPath(**d["path"]))


@dataclass
class WeldTask:
    """Section 8.2: ``status``, the planes ``pi_a_opns``, ``pi_b_opns``, ``pi_a``, ``pi_b``,
    the line ``l`` and the guide lines ``l1`` (l'), ``l2`` (l''), the translators ``T1``,
    ``T2``, ``T_L``, the line's ``point`` and unit ``direction``, and the ``path``."""

    status: str
    pi_a_opns: object
    pi_b_opns: object
    pi_a: object
    pi_b: object
    l: object  # noqa: E741
    l1: object
    l2: object
    T1: object
    T2: object
    T_L: object
    point: np.ndarray
    direction: np.ndarray
    path: TaskPath


def weld_path(arm, plane_a, plane_b, gamma, start, end, q_current, steps: int = 20) -> WeldTask:
    """Follow the line where two planes meet (section 8.2): ``plane_a``, ``plane_b`` (3,3)
    points each; the tool point runs gamma above the line (along e2, tool pointing down)
    from the foot of ``start`` to the foot of ``end`` in ``steps`` translator steps.
    Parallel / coincident planes, collinear points and a vertical line are statuses."""
    d = _m.weld_path(_core_arm(arm), _points(plane_a, 3, "plane_a"), _points(plane_b, 3, "plane_b"),
                     float(gamma), start, end, int(steps), real_array(q_current, "q_current"))
    d["path"] = TaskPath(**d["path"])
    return WeldTask(**d)


@dataclass
class SphereTask:
    """Section 8.3: ``status``, ``S_opns`` (21) and ``S``, ``center``, ``radius``, the dilators
    ``D_gamma``, ``D_d`` (119-120, about the centre) and spheres ``S_1``, ``S_2`` (121-122),
    and the ``path``."""

    status: str
    S_opns: object
    S: object
    center: np.ndarray
    radius: float
    D_gamma: object
    D_d: object
    S_1: object
    S_2: object
    path: TaskPath


def sphere_path(arm, points, gamma, angles, q_current) -> SphereTask:
    """Follow the sphere through four points (4,3) at distance gamma (section 8.3) over the
    (azimuth, polar) angles (N,2) (rad; polar 0 = the upper point, polar about the axis
    through the centre along e3, azimuth about the vertical through the centre; eqs 123-124).
    Coplanar points are the status ``"coplanar_points"``."""
    a = real_array(angles, "angles")
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"angles: expected shape (N,2) of (azimuth, polar), got {a.shape}")
    d = _m.sphere_path(_core_arm(arm), _points(points, 4, "points"), float(gamma), a,
                       real_array(q_current, "q_current"))
    d["path"] = TaskPath(**d["path"])
    return SphereTask(**d)


def _grasp_controller(arm, gains):
    return GraspController(arm, **gains)
