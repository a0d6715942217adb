"""Target paths for the simulated scenes: small objects with ``position(t)``.

Each path is a world point as a function of the scene time t (s), in metres.
The scene takes one (``RendererSim(target=...)``, the MuJoCo backend the
same); ``velocity(t)`` is the exact derivative (for tests and for scoring).
"""
from __future__ import annotations

import abc
import math

import numpy as np

__all__ = ["TargetPath", "StaticPoint", "Circle", "FigureEight"]


def _vec3(x, name) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: expected a finite (3,) point, got {x!r}")
    return a


def _plane_axes(normal) -> tuple[np.ndarray, np.ndarray]:
    """Two unit axes (u, v) of the plane with this normal: u = y x n / |y x n|,
    v = n x u; for the normal +z, u = +x and v = +y (world y up)."""
    n = _vec3(normal, "normal")
    n = n / np.linalg.norm(n)
    up = np.array([0.0, 1.0, 0.0])
    if abs(n @ up) > 0.99:
        up = np.array([0.0, 0.0, 1.0])
    u = np.cross(up, n)
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


class TargetPath(abc.ABC):
    """A target's world position against time."""

    @abc.abstractmethod
    def position(self, t: float) -> np.ndarray:
        """World point (3,) at time t."""

    @abc.abstractmethod
    def velocity(self, t: float) -> np.ndarray:
        """d position / dt (3,) at time t."""

    def __call__(self, t: float) -> np.ndarray:
        return self.position(t)


class StaticPoint(TargetPath):
    """A target that stays at ``point``."""

    def __init__(self, point):
        self.point = _vec3(point, "point")

    def position(self, t):
        return self.point.copy()

    def velocity(self, t):
        return np.zeros(3)

    def __repr__(self):
        return f"StaticPoint({self.point.tolist()})"


class Circle(TargetPath):
    """A circle of ``radius`` about ``center`` in the plane with ``normal``
    (default +z: facing a head that looks along +z), one turn per ``period``
    seconds: center + radius (cos(w t) u + sin(w t) v), w = 2 pi / period, with
    the plane axes u, v (for the normal +z: u = +x, v = +y)."""

    def __init__(self, center, radius, period, normal=(0.0, 0.0, 1.0)):
        self.center = _vec3(center, "center")
        self.radius, self.period = float(radius), float(period)
        if not (self.radius > 0 and self.period > 0 and math.isfinite(self.radius * self.period)):
            raise ValueError(f"Circle: radius and period must be finite and > 0, got {radius}, {period}")
        self.normal = _vec3(normal, "normal")
        self._u, self._v = _plane_axes(self.normal)

    def position(self, t):
        w = 2 * math.pi / self.period
        return self.center + self.radius * (math.cos(w * t) * self._u + math.sin(w * t) * self._v)

    def velocity(self, t):
        w = 2 * math.pi / self.period
        return self.radius * w * (-math.sin(w * t) * self._u + math.cos(w * t) * self._v)

    def __repr__(self):
        return f"Circle(center={self.center.tolist()}, radius={self.radius}, period={self.period})"


class FigureEight(TargetPath):
    """A figure eight (a 1:2 Lissajous curve) about ``center``:
    center + a sin(w t) u + b sin(2 w t) v, w = 2 pi / period, with
    ``size`` = (a, b) the half-width and half-height, in the plane with
    ``normal`` (default +z; axes u, v as :class:`Circle`)."""

    def __init__(self, center, size, period, normal=(0.0, 0.0, 1.0)):
        self.center = _vec3(center, "center")
        a, b = np.asarray(size, dtype=float).reshape(2)
        self.size, self.period = (float(a), float(b)), float(period)
        if not (a > 0 and b > 0 and self.period > 0 and math.isfinite(a * b * self.period)):
            raise ValueError(f"FigureEight: size and period must be finite and > 0, got {size}, {period}")
        self.normal = _vec3(normal, "normal")
        self._u, self._v = _plane_axes(self.normal)

    def position(self, t):
        w = 2 * math.pi / self.period
        a, b = self.size
        return self.center + a * math.sin(w * t) * self._u + b * math.sin(2 * w * t) * self._v

    def velocity(self, t):
        w = 2 * math.pi / self.period
        a, b = self.size
        return a * w * math.cos(w * t) * self._u + 2 * b * w * math.cos(2 * w * t) * self._v

    def __repr__(self):
        return f"FigureEight(center={self.center.tolist()}, size={list(self.size)}, period={self.period})"
