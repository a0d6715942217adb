"""
cgakin._core: the compiled core of cgakin (conformal geometric algebra G(4,1)).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
from . import vision
from . import control
from . import manipulation
__all__: list[str] = ['Arm5Core', 'Chain', 'E', 'FittedArm5Core', 'FittedPanTiltCore', 'I', 'IkResult', 'Multivector', 'OpwArmCore', 'PanTiltCore', 'SphericalWristArmCore', 'SrsArmCore', 'UrArmCore', 'allclose', 'apply', 'arm5_base_pose', 'blade_index', 'blade_name', 'chain_in_nominal_frame', 'circle', 'circle_r2', 'circle_through', 'control', 'dilator', 'directed_distance', 'down', 'e0', 'e1', 'e2', 'e3', 'einf', 'em', 'ep', 'exp', 'join', 'line', 'line_through', 'log_motor', 'manipulation', 'matrix_to_motor', 'motor', 'motor_product', 'motor_to_matrix', 'motor_to_rt', 'pan_tilt_base_pose', 'plane', 'plane_at', 'plane_through', 'point', 'point_distance', 'point_line_distance', 'point_pair', 'point_pair_through', 'point_plane_distance', 'point_sphere_distance', 'reach_reasons', 'reach_verdicts', 'reflection', 'rotor', 'rt_to_motor', 'scalar', 'screw', 'sphere', 'sphere_of', 'sphere_r2', 'sphere_through', 'support_point', 'to_ipns', 'to_opns', 'translator', 'up', 'vision']
class Multivector:
    """
    A multivector of the conformal geometric algebra G(4,1) (paper section 2).
    
    Coefficients are stored in bitmask order over the null basis
    (e1, e2, e3, e0, einf): coefficient k belongs to the outer product of the
    vectors whose bits are set in k, factors ascending (index 3 = e12, 8 = e0,
    16 = einf, 17 = e1 ^ einf, 24 = e0 ^ einf = -E).  Blade names: factors 1, 2, 3,
    o (e0), i (einf): '1', 'e1', 'e2', 'e3', 'eo', 'ei', 'e12', 'e1o', 'e1i', ...,
    'e123oi' ('e0' and 'einf' are accepted too).  Every coefficient is homogeneous
    in length, so entities far from the origin keep full relative precision.
    to_orthonormal() / from_orthonormal() give the coefficients over
    (e1, e2, e3, e+, e-) for oracles written in that basis.
    
    Operators
        a * b    geometric product
        a ^ b    outer product
        a | b    left contraction (the paper's inner product ".")
        a & b    regressive product (meet of outer-product-form blades)
        ~a       reverse
        V >> X   versor action: V X V^-1 (even V) or V X^ V^-1 (odd V)
        + - /    with multivectors and scalars (a / b = a * b.inv())
        ==       exact equality; use a.isclose(b) or cgakin.allclose for tolerance
    
    Python binds ^ | & looser than + - and ==: write parentheses, (a ^ b) + c.
    
    Multivector() is zero, Multivector(2.5) a scalar, Multivector({'e12': 3}) from
    blade names, Multivector(array of 32) from coefficients.
    """
    __array_ufunc__ = None
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def blade(name: str) -> Multivector:
        """
        The unit blade of the given name, e.g. Multivector.blade('e12').
        """
    @staticmethod
    def from_array(coefficients: typing.Any) -> Multivector:
        """
        From 32 coefficients in bitmask order over the null basis (docs/design.md section 2).
        """
    @staticmethod
    def from_orthonormal(coefficients: typing.Any) -> Multivector:
        """
        From 32 coefficients in bitmask order over the orthonormal basis (e1, e2, e3, e+, e-), e.g. from kingdon's Algebra(4, 1).
        """
    @typing.overload
    def __add__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __add__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __and__(self, arg0: Multivector) -> Multivector:
        ...
    def __copy__(self) -> Multivector:
        ...
    def __deepcopy__(self, memo: typing.Any) -> Multivector:
        ...
    @typing.overload
    def __eq__(self, arg0: Multivector) -> bool:
        ...
    @typing.overload
    def __eq__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    def __getitem__(self, arg0: typing.Any) -> float:
        ...
    def __getstate__(self) -> tuple[numpy.typing.NDArray[numpy.float64], str]:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, value: typing.Any) -> None:
        ...
    def __invert__(self) -> Multivector:
        ...
    def __len__(self) -> int:
        ...
    @typing.overload
    def __mul__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __mul__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    @typing.overload
    def __ne__(self, arg0: Multivector) -> bool:
        ...
    @typing.overload
    def __ne__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    def __neg__(self) -> Multivector:
        ...
    @typing.overload
    def __or__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __or__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __pos__(self) -> Multivector:
        ...
    def __radd__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __repr__(self) -> str:
        ...
    def __rmul__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __ror__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __rshift__(self, arg0: Multivector) -> Multivector:
        ...
    def __rsub__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __rtruediv__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __rxor__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def __str__(self) -> str:
        ...
    @typing.overload
    def __sub__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __sub__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    @typing.overload
    def __truediv__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __truediv__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    @typing.overload
    def __xor__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __xor__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def conjugate(self) -> Multivector:
        """
        Clifford conjugate.
        """
    def dual(self) -> Multivector:
        """
        X* = X I^-1 (eq 18-19).
        """
    def exp(self) -> Multivector:
        """
        exp of a bivector, in closed form.
        """
    def grade(self, k: typing.SupportsInt | typing.SupportsIndex) -> Multivector:
        """
        Grade projection <X>_k.
        """
    def grades(self, tol: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> list[int]:
        """
        Sorted list of the grades present (coefficients above tol).
        """
    def inv(self) -> Multivector:
        """
        Inverse; ValueError if X is not invertible (e.g. a null vector).
        """
    def involute(self) -> Multivector:
        """
        Grade involution.
        """
    def isclose(self, other: Multivector, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, atol: typing.SupportsFloat | typing.SupportsIndex = 1e-12) -> bool:
        """
        True if |a_k - b_k| <= atol + rtol * max(max|a_k|, max|b_k|) for all 32 coefficients.
        """
    def lc(self, arg0: Multivector) -> Multivector:
        """
        Left contraction.
        """
    def log(self) -> Multivector:
        """
        log of a unit rigid motor.
        """
    def norm(self) -> float:
        """
        Magnitude sqrt(|<X ~X>_0|), a float (zero for a null vector).
        """
    def norm2(self) -> float:
        """
        <X ~X>_0 (signed)
        """
    def rc(self, arg0: Multivector) -> Multivector:
        """
        Right contraction.
        """
    def regressive(self, arg0: Multivector) -> Multivector:
        """
        Regressive product undual(dual(a) ^ dual(b)).
        """
    def reverse(self) -> Multivector:
        """
        Reverse ~X: a blade of grade g is multiplied by (-1)^(g(g-1)/2). Same as ~X.
        """
    def scalar(self) -> float:
        """
        <X>_0
        """
    def sp(self, arg0: Multivector) -> float:
        """
        Scalar product <a b>_0.
        """
    def to_array(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The 32 coefficients in bitmask order (null basis), a new (32,) array.
        """
    def to_orthonormal(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The 32 coefficients in bitmask order over the orthonormal basis (e1, e2, e3, e+, e-), a new (32,) array.
        """
    def undual(self) -> Multivector:
        """
        X I, the inverse of dual().
        """
class IkResult:
    """
    Result of Chain.ik: q, residual, converged, iterations, attempts.
    """
    def __repr__(self) -> str:
        ...
    @property
    def attempts(self) -> int:
        """
        1 + number of random restarts used.
        """
    @property
    def converged(self) -> bool:
        """
        True if both errors are within the tolerances of Chain.ik.
        """
    @property
    def iterations(self) -> int:
        """
        Damped least-squares steps over all attempts.
        """
    @property
    def orientation_error(self) -> float:
        """
        Rotation angle between target and reached orientation (rad).
        """
    @property
    def position_error(self) -> float:
        """
        |p_target - p(q)| in metres.
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint vector (dof,) (the best found if not converged).
        """
    @property
    def residual(self) -> float:
        """
        sqrt(position_error^2 + orientation_error^2).
        """
class Chain:
    """
    A serial kinematic chain given by its joint axis lines (paper section 4.4-5).
    
    Product of exponentials in the base frame: M(q) = exp(-q1/2 L1) ... exp(-qn/2 Ln) M_home
    (eq 57-58), L_j the IPNS axis line of joint j at q = 0 (a line at infinity d^einf for a
    prismatic joint, eq 127).  The Jacobian comes from the moved lines L'_j (eq 71): a point
    x' carried by the tip moves with x' . L'_j (eq 72-73).
    
    Shapes: q (dof,) or (N,dof); poses (4,4) / (N,4,4); Jacobians (6,dof) / (N,6,dof) with
    rows [linear; angular] in world axes at the tip (Pinocchio's LOCAL_WORLD_ALIGNED).
    Construct with Chain.from_urdf, Chain.from_dh or Chain.from_lines.
    """
    @staticmethod
    def from_dh(table: typing.Any, convention: str = 'standard', joint_types: typing.Any = None, lower: typing.Any = None, upper: typing.Any = None) -> Chain:
        """
        From a Denavit-Hartenberg table of shape (n,4), columns [a, alpha, d, theta].
        convention="standard": A_i = Rz(theta_i+q_i) Tz(d_i) Tx(a_i) Rx(alpha_i);
        convention="modified" (Craig): A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i+q_i) Tz(d_i), a row
        holding (a_{i-1}, alpha_{i-1}, d_i, theta_i).  joint_types: e.g. "RRP" or
        ["revolute", ..., "prismatic"] (a prismatic joint adds q_i to d_i).
        """
    @staticmethod
    def from_lines(lines: list, joint_types: typing.Any = None, tip: typing.Any = None, names: typing.Any = None, lower: typing.Any = None, upper: typing.Any = None) -> Chain:
        """
        From the joint axes at q = 0 in the base frame: each a Multivector line bivector
        (span of e12, e13, e23, e_i^einf; Table I) or 6 numbers (point, direction) -- for a
        prismatic joint only the direction counts.  tip: the (4,4) home pose of the tip frame.
        """
    @staticmethod
    def from_urdf(path: str, tip: str = '', base: str = '') -> Chain:
        """
        Load the chain from base to tip of a URDF file (revolute, continuous, prismatic, fixed).
        tip defaults to the last link of the longest chain, base to the root link.  A mimic joint
        (<mimic joint multiplier offset>) follows its master, q = multiplier * q_master + offset:
        dof counts only the independent variables (joint_names), n_axes every moving joint.
        ValueError for a missing or malformed file, a loop, no path from base to tip, or an
        unsupported joint (floating, planar) on the path.
        """
    @staticmethod
    def from_urdf_string(xml: str, tip: str = '', base: str = '') -> Chain:
        """
        As from_urdf, from the XML text.
        """
    def __getstate__(self) -> tuple:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def fk(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], out: typing.Any = None) -> typing.Any:
        """
        Tip pose (4,4) for q (dof,), or (N,4,4) for q (N,dof) (eq 58).  out: optional (4,4) float64 array filled in place.
        """
    def fk_batch(self, Q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], out: typing.Any = None) -> typing.Any:
        """
        Tip poses (N,4,4) of Q (N,dof); releases the GIL.
        out: optional (N,4,4) float64 array filled in place.
        """
    def ik(self, target: typing.Any, q0: typing.Any = None, position_only: bool = False, max_iterations: typing.SupportsInt | typing.SupportsIndex = 50, max_attempts: typing.SupportsInt | typing.SupportsIndex = 30, tol_position: typing.SupportsFloat | typing.SupportsIndex = 1e-06, tol_orientation: typing.SupportsFloat | typing.SupportsIndex = 1e-06, damping: typing.SupportsFloat | typing.SupportsIndex = 0.001, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> IkResult:
        """
        Numerical IK (damped least squares on the line Jacobian, joint limits, random restarts).
        target: pose (4,4); with position_only=True also a point (3,).  Returns an IkResult with
        q, residual, converged, iterations.
        """
    def jacobian(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], out: typing.Any = None) -> typing.Any:
        """
        Frame Jacobian (6,dof) [linear; angular] at the tip, world axes (eq 71-73); (N,6,dof) for a batch.
        out: optional (6,dof) float64 array filled in place.
        """
    def jacobian_batch(self, Q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], out: typing.Any = None) -> typing.Any:
        """
        Frame Jacobians (N,6,dof) of Q (N,dof); releases the GIL.
        out: optional (N,6,dof) float64 array filled in place.
        """
    def joint_poses(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        World pose (dof,4,4) of every joint frame at q (joint motion included).
        """
    def lines(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list[Multivector]:
        """
        The moved axis lines L'_j (eq 71) at q, as Multivectors.
        """
    def point_jacobian(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x_tip: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Point Jacobian (3,dof) of the point x_tip (tip-frame coordinates): columns x' . L'_j (eq 72-73).
        """
    def tip_motor(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Multivector:
        """
        Tip motor M(q) as a Multivector (eq 58).
        """
    def transform(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], X: Multivector) -> Multivector:
        """
        Image M(q) X ~M(q) of any entity (point, line, plane, sphere, circle) under the chain (eq 58).
        """
    @property
    def base(self) -> str:
        """
        Name of the base link (the URDF root, or 'base').
        """
    @property
    def dof(self) -> int:
        """
        Number of independent joint variables (the length of q).
        """
    @property
    def home_lines(self) -> list[Multivector]:
        """
        Axis lines L_j of the n_axes moving joints at q = 0 (Multivector bivectors).
        """
    @property
    def home_pose(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Tip pose (4,4) at q = 0 in the base frame (the home tip frame).
        """
    @property
    def joint_names(self) -> list[str]:
        """
        Names of the dof variables of q.
        """
    @property
    def joint_types(self) -> list[str]:
        """
        'revolute' or 'prismatic' for each dof variable of q.
        """
    @property
    def lower(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Lower joint limits (dof,) (-inf if unbounded).
        """
    @property
    def mimic(self) -> list:
        """
        Per moving joint (name, variable index, multiplier, offset): q_axis = multiplier * q[index] + offset.
        """
    @property
    def n_axes(self) -> int:
        """
        Number of moving joints, mimic joints included.
        """
    @property
    def tip(self) -> str:
        """
        Name of the tip link (the URDF tip, or 'tip').
        """
    @property
    def upper(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Upper joint limits (dof,) (+inf if unbounded).
        """
class Arm5Core:
    """
    Compiled core of cgakin.ik.Arm5 (use that class).
    """
    def __getstate__(self) -> tuple[float, float, float, float, float, typing.Annotated[list[float], "FixedSize(5)"], typing.Annotated[list[float], "FixedSize(5)"]]:
        ...
    def __init__(self, d0: typing.SupportsFloat | typing.SupportsIndex, h: typing.SupportsFloat | typing.SupportsIndex, d1: typing.SupportsFloat | typing.SupportsIndex, d2: typing.SupportsFloat | typing.SupportsIndex, d3: typing.SupportsFloat | typing.SupportsIndex, lower: typing.Any = None, upper: typing.Any = None) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def capability(self, positions: typing.Any, frames: typing.Any, prune: bool = True) -> tuple:
        """
        Capability-map kernel, GIL released: (reached (M,), verdict (M,), IK verdict counts (6,)) of the tool
        frames (D,3,3) at the positions (M,3) (see cgakin.workspace).
        """
    def chain(self) -> Chain:
        """
        The arm as a kinematics Chain (same fk, line Jacobian of eqs 71-73).
        """
    def entities(self, position: typing.Any, direction: typing.Any, branch: typing.SupportsInt | typing.SupportsIndex) -> dict:
        """
        The paper's entities (eqs 74-90) of one branch (label bits) of the tool line target, as a dict of Multivectors (names as in the paper, starred = OPNS). ValueError if the branch does not exist.
        """
    def fk(self, q: typing.Any) -> typing.Any:
        """
        Gripper pose(s): q (5,) -> (4,4), or (N,5) -> (N,4,4).
        """
    def ik_batch(self, poses: typing.Any, match_plane: bool = True, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07) -> dict:
        """
        IK of N poses (N,4,4) in the 8 fixed slots of a pose target, GIL released: a dict of arrays.
        """
    def ik_direction(self, position: typing.Any, direction: typing.Any, both_points: bool = True) -> tuple:
        """
        Every branch for the tool line through position (3,) along direction (3,) (eqs 74-95); both_points: both points of P_n2 (near/far), else only near. Returns (verdict, reason, q (k,5), labels, within_limits).
        """
    def ik_direction_plane(self, position: typing.Any, direction: typing.Any, plane: typing.Any, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07) -> tuple:
        """
        A tool line with a gripper plane (normal (3,), or [n, d] (4,) of which only n is used).
        """
    def ik_plane(self, position: typing.Any, plane: typing.Any, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07) -> tuple:
        """
        Position and gripper plane (normal (3,), or [n, d] (4,) of which only n is used), eqs 96-101.
        """
    def ik_pose(self, pose: typing.Any, match_plane: bool = True, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07) -> tuple:
        """
        Every branch for a (4,4) gripper pose (see Arm5.ik): (verdict, reason, q (k,5) rad, labels, within_limits (k,)). ValueError for another shape or non-finite values.
        """
    def ik_position(self, position: typing.Any) -> tuple:
        """
        Touching a point (section 8.1): every branch for the default wrist point, the highest reachable p2 (see Arm5.ik). Returns (verdict, reason, q (k,5), labels, within_limits).
        """
    def joint_lines(self) -> list[Multivector]:
        """
        The five joint axis lines at the home pose (IPNS line bivectors, eq 57).
        """
    def joint_points(self, q: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Rows p0, p1, p2, p_t at q.
        """
    def reachability(self, position: typing.Any) -> tuple[str, str]:
        """
        (verdict, reason) of section 8.1 for position (3,) alone, joint limits ignored.
        """
    def reachability_batch(self, positions: typing.Any) -> tuple[numpy.typing.NDArray[numpy.int32], numpy.typing.NDArray[numpy.int32]]:
        """
        Section 8.1 verdicts of N positions (N,3), GIL released: (reach codes, reason codes).
        """
    @property
    def d0(self) -> float:
        """
        Distance origin -> shoulder p0 (eq 78), length units.
        """
    @property
    def d1(self) -> float:
        """
        Upper arm length p0 -> p1.
        """
    @property
    def d2(self) -> float:
        """
        Forearm length p1 -> p2.
        """
    @property
    def d3(self) -> float:
        """
        Wrist-to-tool length p2 -> p_t.
        """
    @property
    def h(self) -> float:
        """
        Height of the plane pi_0: y = h of the shoulder p0 (eq 79).
        """
    @property
    def lower(self) -> typing.Annotated[list[float], "FixedSize(5)"]:
        """
        Lower joint limits, 5 floats (rad).
        """
    @property
    def r0(self) -> float:
        """
        Horizontal radius sqrt(d0^2 - h^2) of the shoulder circle z_0 (eq 80).
        """
    @property
    def upper(self) -> typing.Annotated[list[float], "FixedSize(5)"]:
        """
        Upper joint limits, 5 floats (rad).
        """
class PanTiltCore:
    """
    Compiled core of cgakin.ik.PanTilt (use that class).
    """
    def __getstate__(self) -> tuple[float, float, typing.Annotated[list[float], "FixedSize(2)"], typing.Annotated[list[float], "FixedSize(2)"]]:
        ...
    def __init__(self, h: typing.SupportsFloat | typing.SupportsIndex, d2: typing.SupportsFloat | typing.SupportsIndex, lower: typing.Any = None, upper: typing.Any = None) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def chain(self) -> Chain:
        """
        The head as a kinematics Chain (same fk, line Jacobian of eqs 71-73).
        """
    def entities(self, target: typing.Any, branch: typing.SupportsInt | typing.SupportsIndex) -> dict:
        """
        The entities of eqs 114-117 for branch 0 (front) or 1 (back), a dict of Multivectors (starred = OPNS). ValueError where they are undefined.
        """
    def fk(self, q: typing.Any) -> typing.Any:
        """
        Camera pose(s): q (2,) -> (4,4), or (N,2) -> (N,4,4).
        """
    def ik(self, target: typing.Any) -> tuple:
        """
        Both (pan, tilt) branches fixating target (3,) (eqs 114-118): (verdict, reason, q (k,2) rad, labels front/back, within_limits (k,)).
        """
    def ik_batch(self, targets: typing.Any) -> dict:
        """
        IK of N targets (N,3) in the 2 fixed slots front, back, GIL released: a dict of arrays.
        """
    def joint_lines(self) -> list[Multivector]:
        """
        The pan and tilt axis lines at the home pose (IPNS line bivectors).
        """
    @property
    def d2(self) -> float:
        """
        Offset from the tilt centre p1 to the cameras' centre p2.
        """
    @property
    def h(self) -> float:
        """
        Height of the tilt centre p1 = (0, h, 0) on the pan axis l_y.
        """
    @property
    def lower(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        Lower limits (pan, tilt) in rad.
        """
    @property
    def upper(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        Upper limits (pan, tilt) in rad.
        """
class UrArmCore:
    """
    Compiled core of cgakin.ik.UrArm (use that class).
    """
    def __init__(self, d1: typing.SupportsFloat | typing.SupportsIndex, a2: typing.SupportsFloat | typing.SupportsIndex, a3: typing.SupportsFloat | typing.SupportsIndex, d4: typing.SupportsFloat | typing.SupportsIndex, d5: typing.SupportsFloat | typing.SupportsIndex, d6: typing.SupportsFloat | typing.SupportsIndex, lower: typing.Any = None, upper: typing.Any = None) -> None:
        ...
    def chain(self) -> Chain:
        """
        The arm as a kinematics Chain (the DH table; same fk).
        """
    def fk(self, q: typing.Any) -> typing.Any:
        """
        Flange pose(s): q (6,) -> (4,4), or (N,6) -> (N,4,4).
        """
    def ik(self, pose: typing.Any) -> tuple:
        """
        (reach, reason, solutions (k,6), labels, within_limits) of a (4,4) pose.
        """
    def ik_batch(self, poses: typing.Any, threads: typing.SupportsInt | typing.SupportsIndex = 1) -> dict:
        """
        IK of N poses (N,4,4) in the 8 fixed slots (slot = branch bits), GIL released: a dict of arrays.
        """
    @property
    def lower(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        Lower joint limits (rad).
        """
    @property
    def parameters(self) -> tuple[float, float, float, float, float, float]:
        """
        (d1, a2, a3, d4, d5, d6), the standard DH lengths.
        """
    @property
    def upper(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        Upper joint limits (rad).
        """
class OpwArmCore:
    """
    Compiled core of cgakin.ik.OpwArm (use that class).
    """
    def __init__(self, a1: typing.SupportsFloat | typing.SupportsIndex, a2: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c1: typing.SupportsFloat | typing.SupportsIndex, c2: typing.SupportsFloat | typing.SupportsIndex, c3: typing.SupportsFloat | typing.SupportsIndex, c4: typing.SupportsFloat | typing.SupportsIndex, lower: typing.Any = None, upper: typing.Any = None) -> None:
        ...
    def chain(self) -> Chain:
        """
        The arm as a kinematics Chain (its axis lines at home; same fk).
        """
    def fk(self, q: typing.Any) -> typing.Any:
        """
        Flange pose(s): q (6,) -> (4,4), or (N,6) -> (N,4,4).
        """
    def ik(self, pose: typing.Any) -> tuple:
        """
        (reach, reason, solutions (k,6), labels, within_limits) of a (4,4) pose.
        """
    def ik_batch(self, poses: typing.Any, threads: typing.SupportsInt | typing.SupportsIndex = 1) -> dict:
        """
        IK of N poses (N,4,4) in the 8 fixed slots (slot = branch bits), GIL released.
        """
    @property
    def lower(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        Lower joint limits (rad).
        """
    @property
    def parameters(self) -> tuple[float, float, float, float, float, float, float]:
        """
        (a1, a2, b, c1, c2, c3, c4), the OPW parameters.
        """
    @property
    def upper(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        Upper joint limits (rad).
        """
class SrsArmCore:
    """
    Compiled core of cgakin.ik.SrsArm (use that class).
    """
    def __init__(self, d_bs: typing.SupportsFloat | typing.SupportsIndex, d_se: typing.SupportsFloat | typing.SupportsIndex, d_ew: typing.SupportsFloat | typing.SupportsIndex, d_wf: typing.SupportsFloat | typing.SupportsIndex, lower: typing.Any = None, upper: typing.Any = None) -> None:
        ...
    def arm_angle(self, q: typing.Any) -> typing.Any:
        """
        Arm angle(s) (rad): q (7,) -> float, or (N,7) -> (N,).
        """
    def arm_angle_intervals(self, pose: typing.Any) -> dict:
        """
        {label: (k,2) intervals of psi} of a (4,4) pose.
        """
    def chain(self) -> Chain:
        """
        The arm as a kinematics Chain (its axis lines at home; same fk).
        """
    def elbow_circle(self, pose: typing.Any) -> dict:
        """
        The elbow circle of a (4,4) pose, a dict.
        """
    def elbow_circle_entity(self, pose: typing.Any) -> Multivector:
        """
        The elbow circle as the IPNS meet of the shoulder and wrist spheres (eq 25).
        """
    def fk(self, q: typing.Any) -> typing.Any:
        """
        Flange pose(s): q (7,) -> (4,4), or (N,7) -> (N,4,4).
        """
    def ik(self, pose: typing.Any, psi: typing.SupportsFloat | typing.SupportsIndex) -> tuple:
        """
        (reach, reason, solutions (k,7), labels, within_limits) at arm angle psi.
        """
    def ik_batch(self, poses: typing.Any, psi: typing.Any, threads: typing.SupportsInt | typing.SupportsIndex = 1) -> dict:
        """
        IK of N poses (N,4,4) at psi (a number or (N,)) in the 8 fixed slots (slot = branch bits), GIL released.
        """
    @property
    def lower(self) -> typing.Annotated[list[float], "FixedSize(7)"]:
        """
        Lower joint limits (rad).
        """
    @property
    def parameters(self) -> tuple[float, float, float, float]:
        """
        (d_bs, d_se, d_ew, d_wf), the four lengths.
        """
    @property
    def upper(self) -> typing.Annotated[list[float], "FixedSize(7)"]:
        """
        Upper joint limits (rad).
        """
class SphericalWristArmCore:
    """
    Compiled core of cgakin.ik.SphericalWristArm (use that class).
    """
    @staticmethod
    def why_not(chain: Chain, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-09) -> str:
        """
        Why the chain is not of this kind ('' if it is).
        """
    def __init__(self, chain: Chain, tol: typing.SupportsFloat | typing.SupportsIndex = 1e-09) -> None:
        ...
    def chain(self) -> Chain:
        """
        The chain.
        """
    def fk(self, q: typing.Any) -> typing.Any:
        """
        Tip pose(s): q (6,) -> (4,4), or (N,6) -> (N,4,4).
        """
    def ik(self, pose: typing.Any) -> tuple:
        """
        (reach, reason, solutions (k,6), labels, within_limits) of a (4,4) pose.
        """
    def ik_batch(self, poses: typing.Any, threads: typing.SupportsInt | typing.SupportsIndex = 1) -> dict:
        """
        IK of N poses (N,4,4) in the 8 fixed slots (slot = branch bits), GIL released.
        """
    @property
    def shoulder(self) -> str:
        """
        'point' (axes 1 and 2 meet) or 'planar_elbow' (axes 2 and 3 parallel).
        """
    @property
    def size(self) -> float:
        """
        The length scale of the tolerances.
        """
    @property
    def wrist_centre(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The wrist centre at home (3,).
        """
class FittedArm5Core:
    """
    Compiled core of cgakin.ik.FittedArm5 (use that class).
    """
    @staticmethod
    def from_urdf(path: str, tip: str = '', base: str = '', max_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_offset_rel: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> FittedArm5Core:
        """
        Fit the nominal model to the chain of a URDF file (ValueError if not of the family within the bounds).
        """
    @staticmethod
    def from_urdf_string(xml: str, tip: str = '', base: str = '', max_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_offset_rel: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> FittedArm5Core:
        """
        As from_urdf, from the URDF text.
        """
    def __getstate__(self) -> tuple[Chain, float, float]:
        ...
    def __init__(self, chain: Chain, max_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_offset_rel: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def fk(self, q: typing.Any) -> typing.Any:
        """
        The exact chain's tip pose(s): (5,) -> (4,4), (N,5) -> (N,4,4).
        """
    def ik_batch(self, poses: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> dict:
        """
        Polished IK of N poses (N,4,4) in the 8 pose slots, GIL released: a dict of arrays.
        """
    def ik_direction(self, position: typing.Any, direction: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> tuple:
        """
        Polished branches of an oriented tool line (position (3,), direction (3,)); the tuple of ik_pose.
        """
    def ik_direction_plane(self, position: typing.Any, direction: typing.Any, plane: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> tuple:
        """
        Polished branches of a tool line with a gripper plane (normal (3,) or [n, d] (4,)); the tuple of ik_pose.
        """
    def ik_plane(self, position: typing.Any, plane: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> tuple:
        """
        Polished branches of a position with a gripper plane (normal (3,) or [n, d] (4,)), eqs 96-101; the tuple of ik_pose.
        """
    def ik_plane_batch(self, positions: typing.Any, planes: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> dict:
        """
        Polished IK of N positions (N,3) with gripper planes (N,3) or (N,4), GIL released: every entry of ik_plane
        in order (at most 32 per target), a dict of arrays.
        """
    def ik_pose(self, pose: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> tuple:
        """
        Polished branches of a pose (4,4): (reach, reason, q, labels, within_limits, status, position residual,
        orientation residual, iterations).
        """
    def ik_position(self, position: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> tuple:
        """
        Polished branches of a position alone (least squares, minimum-norm steps); the tuple of ik_pose.
        """
    def ik_position_batch(self, positions: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> dict:
        """
        Polished IK of N positions (N,3) alone in the 8 slots of ik_batch, GIL released: a dict of arrays.
        """
    @property
    def chain(self) -> Chain:
        """
        The exact chain.
        """
    @property
    def max_angle(self) -> float:
        """
        The fit's angle bound (rad).
        """
    @property
    def max_offset_rel(self) -> float:
        """
        The fit's offset bound, relative to the model's size.
        """
    @property
    def nominal(self) -> Arm5Core:
        """
        The fitted nominal model (a copy).
        """
    @property
    def report(self) -> dict:
        """
        The fit's report: names, angle (rad), offset, max_angle, max_offset, size.
        """
class FittedPanTiltCore:
    """
    Compiled core of cgakin.ik.FittedPanTilt (use that class).
    """
    @staticmethod
    def from_urdf(path: str, tip: str = '', base: str = '', max_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_offset_rel: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> FittedPanTiltCore:
        """
        Fit the nominal model to the chain of a URDF file (ValueError if not of the family within the bounds).
        """
    @staticmethod
    def from_urdf_string(xml: str, tip: str = '', base: str = '', max_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_offset_rel: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> FittedPanTiltCore:
        """
        As from_urdf, from the URDF text.
        """
    def __getstate__(self) -> tuple[Chain, float, float]:
        ...
    def __init__(self, chain: Chain, max_angle: typing.SupportsFloat | typing.SupportsIndex = 0.05, max_offset_rel: typing.SupportsFloat | typing.SupportsIndex = 0.05) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def fk(self, q: typing.Any) -> typing.Any:
        """
        The exact chain's camera pose(s): (2,) -> (4,4), (N,2) -> (N,4,4).
        """
    def ik(self, target: typing.Any, max_iterations: typing.SupportsInt | typing.SupportsIndex = 10, tol_rel: typing.SupportsFloat | typing.SupportsIndex = 1e-12, tol_rad: typing.SupportsFloat | typing.SupportsIndex = 1e-12, damping: typing.SupportsFloat | typing.SupportsIndex = 1e-09, plane_tol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, extra_seeds: bool = True) -> tuple:
        """
        Both branches fixating target (3,), polished on the exact chain; the tuple of FittedArm5Core.ik_pose.
        """
    @property
    def chain(self) -> Chain:
        """
        The exact chain.
        """
    @property
    def max_angle(self) -> float:
        """
        The fit's angle bound (rad).
        """
    @property
    def max_offset_rel(self) -> float:
        """
        The fit's offset bound, relative to the model's size.
        """
    @property
    def nominal(self) -> PanTiltCore:
        """
        The fitted nominal model (a copy).
        """
    @property
    def report(self) -> dict:
        """
        The fit's report: names, angle (rad), offset, max_angle, max_offset, size.
        """
def _closest_points(arg0: Multivector, arg1: Multivector) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], float, bool]:
    ...
def _decompose(X: Multivector, form: str = 'ipns') -> dict:
    ...
def _entity_length_scale(X: Multivector) -> float:
    """
    Length scale of a blade (decompose.hpp): 0 if it has none.
    """
def _meet(arg0: Multivector, arg1: Multivector) -> tuple:
    ...
def _meet3(arg0: Multivector, arg1: Multivector, arg2: Multivector) -> tuple:
    ...
def _motor_screw(arg0: Multivector) -> tuple[Multivector, numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], float, float, float]:
    ...
def _scale_lengths(X: Multivector, s: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    The dilation x -> s x of a blade (outermorphism).
    """
def allclose(a: Multivector, b: Multivector, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, atol: typing.SupportsFloat | typing.SupportsIndex = 1e-12) -> bool:
    """
    True if |a_k - b_k| <= atol + rtol * max(max|a_k|, max|b_k|) for all 32 coefficients (a.isclose(b)).
    """
def apply(V: Multivector, X: Multivector) -> Multivector:
    """
    Versor action V >> X.
    """
def arm5_base_pose(chain: Chain) -> numpy.typing.NDArray[numpy.float64]:
    """
    The nominal Arm5 frame (4,4) derived from the chain's first two axes (base_pose='auto'): y along joint 1's axis, z = -joint 2's axis made orthogonal to y, the origin at the foot of their common perpendicular on joint 1's axis (fitted h ~ 0, d0 = r0).
    """
def blade_index(name: str) -> int:
    """
    Bitmask index (0..31) of a blade name, the inverse of blade_name. ValueError for an unknown name.
    """
def blade_name(index: typing.SupportsInt | typing.SupportsIndex) -> str:
    """
    Name of the blade with bitmask index 0..31: '1', 'e1', 'e12', 'eo', 'e1i', 'e123oi', ... (o = e0, i = einf). ValueError outside [0, 32).
    """
def chain_in_nominal_frame(chain: Chain, base_pose: typing.Any) -> Chain:
    """
    The chain re-expressed in the nominal frame: base_pose (4,4) rigid, the nominal frame's pose in the chain's base frame (x_chain = base_pose x_nominal).
    """
def circle(center: typing.Any, normal: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    IPNS circle z = s ^ pi (eqs 24, 75).
    """
def circle_r2(center: typing.Any, normal: typing.Any, radius2: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    IPNS circle of signed squared radius.
    """
def circle_through(a: typing.Any, b: typing.Any, c: typing.Any) -> Multivector:
    """
    z* = a ^ b ^ c (eq 26); ValueError if collinear.
    """
@typing.overload
def dilator(factor: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    D = exp(-1/2 ln(factor) E), scaling about the origin (eqs 119-120).
    """
@typing.overload
def dilator(center: typing.Any, factor: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    Dilator about a centre.
    """
def directed_distance(flat: Multivector, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    Vector from the IPNS flat to x, perpendicular to it (eq 47).
    """
def down(X: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    Euclidean point of a conformal point (weight-normalized).  A Multivector or (32,) gives (3,);
    (N,32) gives (N,3).
    """
def exp(B: Multivector) -> Multivector:
    """
    exp(B) of a bivector in closed form (rotations, translations, dilations and mixes).
    """
def join(A: Multivector, B: Multivector) -> Multivector:
    """
    Join of OPNS entities: A ^ B (ValueError if zero).
    """
def line(p: typing.Any, direction: typing.Any) -> Multivector:
    """
    IPNS line through p along direction (Table I); exp(-theta/2 L) turns right-handed.
    """
def line_through(a: typing.Any, b: typing.Any) -> Multivector:
    """
    L* = a ^ b ^ einf (eq 27); ValueError if a == b.
    """
def log_motor(M: Multivector) -> Multivector:
    """
    log of a unit rigid motor: exp(log_motor(M)) == M.
    """
def matrix_to_motor(T: typing.Any) -> typing.Any:
    """
    Motor of a homogeneous matrix (4,4) -> Multivector; (N,4,4) -> (N,32) coefficients.
    """
@typing.overload
def motor(line: Multivector, angle: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    M = exp(-angle/2 L) about an IPNS line (eqs 56-57).
    """
@typing.overload
def motor(p: typing.Any, direction: typing.Any, angle: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    Motor about the line through p along direction.
    """
def motor_product(motors: collections.abc.Sequence[Multivector]) -> Multivector:
    """
    M1 M2 ... Mn (eq 58).
    """
def motor_to_matrix(M: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    4x4 homogeneous matrix [R t; 0 1] of a unit motor; a (N,32) array of motors gives (N,4,4).
    """
def motor_to_rt(M: Multivector) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (R (3,3), t (3,)) of a unit motor: x' = R x + t.
    """
def pan_tilt_base_pose(chain: Chain) -> numpy.typing.NDArray[numpy.float64]:
    """
    The nominal PanTilt frame (4,4) derived from the chain's two axes (base_pose='auto'): y along the pan axis, x = the tilt axis made orthogonal to y, the origin at the tilt centre (fitted h ~ 0).
    """
def plane(normal: typing.Any, distance: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    IPNS plane n + d einf: the points with n . x = d (n normalized).
    """
def plane_at(p: typing.Any, normal: typing.Any) -> Multivector:
    """
    IPNS plane through p with the given normal.
    """
def plane_through(a: typing.Any, b: typing.Any, c: typing.Any) -> Multivector:
    """
    pi* = a ^ b ^ c ^ einf (eq 22); ValueError if collinear.
    """
def point(x: typing.Any) -> Multivector:
    """
    Conformal point x + 1/2 x^2 einf + e0 (eq 9).
    """
def point_distance(a: typing.Any, b: typing.Any) -> float:
    """
    |a - b| of two points (conformal points or (3,) arrays).
    """
def point_line_distance(x: typing.Any, line: Multivector) -> float:
    """
    Distance (>= 0) of the point x (3,) from the IPNS line; ValueError if line is not a line.
    """
def point_pair(a: typing.Any, b: typing.Any) -> Multivector:
    """
    IPNS point pair (a trivector, Table I).
    """
def point_pair_through(a: typing.Any, b: typing.Any) -> Multivector:
    """
    PP* = a ^ b (Table I); ValueError if a == b.
    """
def point_plane_distance(x: typing.Any, plane: Multivector) -> float:
    """
    Signed distance n . x - d of x from the IPNS plane.
    """
def point_sphere_distance(x: typing.Any, sphere: Multivector) -> float:
    """
    Signed distance |x - c| - r from the surface of a real IPNS sphere.
    """
def reach_reasons() -> list[str]:
    """
    The reason texts, indexed by the reason codes of the batch forms.
    """
def reach_verdicts() -> list[str]:
    """
    The verdict names, indexed by the reach codes of the batch forms.
    """
def reflection(plane: Multivector) -> Multivector:
    """
    Reflection versor of an IPNS plane (eqs 50-51); use V >> X.
    """
def rotor(axis: typing.Any, angle: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    R = exp(-angle/2 u I_E), right-handed about the axis through the origin (eq 55).
    """
def rt_to_motor(R: typing.Any, t: typing.Any) -> Multivector:
    """
    The unit motor of a rotation matrix R and a translation t.
    """
def screw(line: Multivector, angle: typing.SupportsFloat | typing.SupportsIndex, translation: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    Screw motion: rotation about the line and translation along it.
    """
def sphere(center: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    IPNS sphere s = c - 1/2 r^2 einf (eq 15).
    """
def sphere_of(X: Multivector, form: str = 'ipns') -> Multivector:
    """
    Sphere of a circle / point pair: s = z pi^-1 (32), z*/(z* ^ einf) (162).
    """
def sphere_r2(center: typing.Any, radius2: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
    """
    IPNS sphere of signed squared radius (r2 < 0: imaginary).
    """
def sphere_through(a: typing.Any, b: typing.Any, c: typing.Any, d: typing.Any) -> Multivector:
    """
    s* = a ^ b ^ c ^ d (eq 21); ValueError if coplanar.
    """
def support_point(flat: Multivector) -> numpy.typing.NDArray[numpy.float64]:
    """
    Point of an IPNS line or plane nearest the origin (eqs 45-46).
    """
def to_ipns(Xs: Multivector) -> Multivector:
    """
    Plain form X = X* I (undual).
    """
def to_opns(X: Multivector) -> Multivector:
    """
    Starred form X* = X I^-1 (dual).
    """
def translator(t: typing.Any) -> Multivector:
    """
    T = exp(-1/2 t einf) = 1 - 1/2 t einf, translating by +t (eq 53, sign corrected).
    """
def up(x: typing.Any) -> typing.Any:
    """
    Conformal point x + 1/2 x^2 einf + e0 (eq 9).  x of shape (3,) gives a Multivector;
    (N,3) gives the (N,32) array of their coefficients.
    """
E: Multivector
I: Multivector
e0: Multivector
e1: Multivector
e2: Multivector
e3: Multivector
einf: Multivector
em: Multivector
ep: Multivector
scalar: Multivector
