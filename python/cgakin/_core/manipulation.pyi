"""
Manipulation by geometry (section 8) and grasping by circles (section 10).
"""
from __future__ import annotations
import cgakin._core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['GraspControllerCore', 'circle_frame', 'error_motor', 'error_motor_construction', 'grasping_circle', 'gripper_circle', 'oriented_circle', 'sphere_path', 'touch_point', 'weld_path']
class GraspControllerCore:
    """
    Compiled core of cgakin.manipulation.GraspController.
    """
    def __init__(self, arm: cgakin._core.Arm5Core, gains: dict = {}) -> None:
        ...
    def gripper_circle_at(self, q: typing.Any, rho: typing.SupportsFloat | typing.SupportsIndex) -> tuple[cgakin._core.Multivector, dict]:
        ...
    def run(self, z_t: cgakin._core.Multivector, q0: typing.Any, rho: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex = 60) -> tuple[str, list, numpy.typing.NDArray[numpy.float64]]:
        ...
    def step(self, z_h: cgakin._core.Multivector, z_t: cgakin._core.Multivector, q_current: typing.Any) -> dict:
        ...
    @property
    def gains(self) -> dict:
        ...
    @property
    def max_translation_step(self) -> float:
        ...
    @property
    def tol_angle(self) -> float:
        ...
    @property
    def tol_distance(self) -> float:
        ...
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
def grasping_circle(points: typing.Any) -> dict:
    """
    Eqs 155-158 ((157) corrected) from the rows x1, x2, x3 (base) and x4 (top) of a (4,3) array.
    """
def gripper_circle(p_h: typing.Any, a: typing.Any, b: typing.Any, rho: typing.SupportsFloat | typing.SupportsIndex) -> dict:
    """
    Eqs 159-161 ((160) read as the OPNS plane).
    """
def oriented_circle(center: typing.Any, normal: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex) -> cgakin._core.Multivector:
    """
    IPNS circle s ^ pi of unit weight whose axis is +normal.
    """
def sphere_path(arm: cgakin._core.Arm5Core, points: typing.Any, gamma: typing.SupportsFloat | typing.SupportsIndex, angles: typing.Any, q_current: typing.Any) -> dict:
    ...
def touch_point(arm: cgakin._core.Arm5Core, p_t: typing.Any, q_current: typing.Any, steps: typing.SupportsInt | typing.SupportsIndex = 20) -> dict:
    ...
def weld_path(arm: cgakin._core.Arm5Core, plane_a: typing.Any, plane_b: typing.Any, gamma: typing.SupportsFloat | typing.SupportsIndex, from_: typing.Any, to: typing.Any, steps: typing.SupportsInt | typing.SupportsIndex, q_current: typing.Any) -> dict:
    ...
