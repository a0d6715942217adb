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
__all__: list[str] = ['FixationLoopCore', 'IbvsControllerCore', 'PanTiltControllerCore', 'StereoHeadCore', 'camera_lines', 'damped_solve', 'image_velocity', 'point_interaction_matrix', 'visual_jacobian_chain', 'visual_jacobian_lines', 'wedge_pinv2', 'wedge_pinv2_apply', 'wedge_solve3']
class StereoHeadCore:
    """
    Compiled core of cgakin.control.StereoHead (use that class).
    """
    def __init__(self, pan_tilt: cgakin._core.PanTiltCore, baseline: typing.SupportsFloat | typing.SupportsIndex, camera: cgakin._core.vision.Camera) -> None:
        ...
    def fixation_jacobian(self, q: typing.Any) -> tuple[numpy.typing.NDArray[numpy.float64], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    def fixation_point(self, q: typing.Any, depth: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def head_frame(self, q: typing.Any) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], numpy.typing.NDArray[numpy.float64]]:
        ...
    def rig(self, q: typing.Any) -> cgakin._core.vision.StereoRig:
        ...
    def visual_jacobian(self, q: typing.Any, point: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 2]"]:
        ...
    @property
    def baseline(self) -> float:
        ...
    @property
    def camera(self) -> cgakin._core.vision.Camera:
        ...
    @property
    def chain(self) -> cgakin._core.Chain:
        ...
    @property
    def fixation_chain(self) -> cgakin._core.Chain:
        ...
    @property
    def home_center(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def size(self) -> float:
        ...
class PanTiltControllerCore:
    """
    Compiled core of cgakin.control.PanTiltController.
    """
    def __init__(self, head: StereoHeadCore, gain: typing.SupportsFloat | typing.SupportsIndex, max_rate: typing.Any, damping: typing.SupportsFloat | typing.SupportsIndex, singular_threshold: typing.SupportsFloat | typing.SupportsIndex, min_depth: typing.SupportsFloat | typing.SupportsIndex, max_depth: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def step(self, q: typing.Any, target: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> tuple:
        ...
    @property
    def head(self) -> StereoHeadCore:
        ...
    @property
    def options(self) -> dict:
        ...
class IbvsControllerCore:
    """
    Compiled core of cgakin.control.IbvsController.
    """
    def __init__(self, head: StereoHeadCore, gain: typing.SupportsFloat | typing.SupportsIndex, max_rate: typing.Any, damping: typing.SupportsFloat | typing.SupportsIndex, singular_threshold: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def desired_features(self, depth: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        ...
    def feature_jacobian(self, q: typing.Any, camera: typing.SupportsInt | typing.SupportsIndex, uv: typing.Any, depth: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def step(self, q: typing.Any, uv_left: typing.Any, uv_right: typing.Any, uv_desired_left: typing.Any, uv_desired_right: typing.Any, depth: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], str, int, float, float, bool, bool]:
        ...
    @property
    def head(self) -> StereoHeadCore:
        ...
    @property
    def options(self) -> dict:
        ...
class FixationLoopCore:
    """
    Compiled core of cgakin.control.FixationLoop.
    """
    def __init__(self, controller: PanTiltControllerCore, n: typing.SupportsInt | typing.SupportsIndex, threshold: typing.SupportsFloat | typing.SupportsIndex, min_mass: typing.SupportsFloat | typing.SupportsIndex, reset_on_motion: bool) -> None:
        ...
    def iterate(self, left: numpy.ndarray, right: numpy.ndarray, q: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> tuple[tuple, dict]:
        ...
    def reset(self) -> None:
        ...
def camera_lines(camera: cgakin._core.vision.Camera) -> tuple[cgakin._core.Multivector, cgakin._core.Multivector]:
    """
    (L_x, L_y) = (pi1 ^ pi3, pi2 ^ pi3) (eqs 109-110).
    """
def damped_solve(J: typing.Any, V: typing.Any, damping: typing.SupportsFloat | typing.SupportsIndex, singular_threshold: typing.SupportsFloat | typing.SupportsIndex) -> tuple:
    """
    (U, h, lambda) of the controller's damped solve.
    """
def image_velocity(camera: cgakin._core.vision.Camera, X: cgakin._core.Multivector, Xdot: cgakin._core.Multivector) -> numpy.typing.NDArray[numpy.float64]:
    ...
def point_interaction_matrix(x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex, Z: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    ...
def visual_jacobian_chain(camera: typing.Any, chain: cgakin._core.Chain, q: typing.Any, point: typing.Any, case: str) -> numpy.typing.NDArray[numpy.float64]:
    ...
def visual_jacobian_lines(camera: typing.Any, lines: collections.abc.Sequence[cgakin._core.Multivector], point: typing.Any, case: str, reference: bool = False) -> numpy.typing.NDArray[numpy.float64]:
    ...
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
