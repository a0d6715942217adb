"""cgakin.geometry: the paper's entities, incidence and rigid transformations.

Paper sections 2.2-4 and Table I.  Two forms of every entity (docs/design.md section 2):

* IPNS, the paper's plain symbols (``sphere``, ``plane``, ``line``, ``circle``,
  ``point_pair``): x lies on X iff ``(x | X) == 0``.  Meets are outer products:
  ``meet(sphere, plane)`` is the circle of eq (75).
* OPNS, the starred symbols (``sphere_through`` (21), ``plane_through`` (22),
  ``circle_through`` (26), ``line_through`` (27), ``point_pair_through``):
  x lies on X* iff ``(x ^ X*) == 0``.

``to_opns(X) = X.dual() = X I^-1`` and ``to_ipns(X*) = X*.undual()``; with this
sign ``to_opns(line(p, u)) == line_through(p, p + u)``.  Table I's point pair
s ^ L is grade 3 (not 2).  Every versor acts by ``V >> X`` (``cgakin.apply``).
"""
from __future__ import annotations

import numpy as np

from ._core import (  # noqa: F401
    _closest_points,
    _decompose,
    _meet,
    _meet3,
    _motor_screw,
    motor_product,
    circle,
    circle_r2,
    circle_through,
    dilator,
    directed_distance,
    join,
    line,
    line_through,
    matrix_to_motor,
    motor,
    motor_to_matrix,
    motor_to_rt,
    rt_to_motor,
    plane,
    plane_at,
    plane_through,
    point,
    point_distance,
    point_line_distance,
    point_pair,
    point_pair_through,
    point_plane_distance,
    point_sphere_distance,
    reflection,
    rotor,
    screw,
    sphere,
    sphere_of,
    sphere_r2,
    sphere_through,
    support_point,
    to_ipns,
    to_opns,
    translator,
)

__all__ = [
    "Decomposition", "Meet", "LineClosestPoints", "Screw",
    "point", "sphere", "sphere_r2", "plane", "plane_at", "line", "circle", "circle_r2", "point_pair",
    "sphere_through", "plane_through", "circle_through", "line_through", "point_pair_through",
    "to_opns", "to_ipns", "decompose", "classify", "meet", "join", "sphere_of",
    "point_distance", "point_plane_distance", "point_line_distance", "point_sphere_distance",
    "support_point", "directed_distance", "closest_points",
    "reflection", "translator", "rotor", "motor", "screw", "dilator", "motor_product",
    "motor_to_matrix", "matrix_to_motor", "motor_to_rt", "rt_to_motor", "motor_screw",
]

# which Euclidean parameters each kind has
_FIELDS = {
    "sphere": ("center", "radius", "radius2"),
    "imaginary_sphere": ("center", "radius", "radius2"),
    "point": ("center", "location"),
    "plane": ("normal", "distance", "location"),
    "line": ("direction", "moment", "location"),
    "circle": ("center", "radius", "radius2", "normal", "distance"),
    "imaginary_circle": ("center", "radius", "radius2", "normal", "distance"),
    "point_pair": ("center", "radius", "radius2", "direction", "points"),
    "imaginary_point_pair": ("center", "radius", "radius2", "direction"),
    "tangent": ("center", "location", "normal", "direction", "points"),
    "flat_point": ("location", "center"),
    "free": ("direction",),
    "infinity": (),
    "zero": (),
    "unknown": (),
}


class Decomposition:
    """Euclidean parameters of an entity (see ``decompose``).

    ``kind`` is one of 'sphere', 'imaginary_sphere', 'point', 'plane', 'line',
    'circle', 'imaginary_circle', 'point_pair', 'imaginary_point_pair',
    'tangent', 'flat_point', 'free', 'infinity', 'zero', 'unknown'; ``family``
    is 'round', 'flat', 'tangent', 'free' or 'none'.  Only the attributes of the
    kind are set (vectors are (3,) numpy arrays, ``points`` is (2,3)):
    spheres and rounds have ``center``, ``radius`` (sqrt|r^2|) and ``radius2``
    (signed); planes ``normal`` (unit) and ``distance`` (n . x = distance);
    lines ``direction`` (unit), ``moment`` (p x direction) and ``location``
    (closest point to the origin); circles also their carrier plane's
    ``normal`` and ``distance``; point pairs ``points`` and their carrier
    line's ``direction``; points, flat points and tangents ``location``.
    """

    def __init__(self, fields: dict):
        self.kind = fields["kind"]
        self.family = fields["family"]
        self.weight = fields["weight"]
        for name in _FIELDS.get(self.kind, ()):
            setattr(self, name, fields[name])
        self._names = _FIELDS.get(self.kind, ())

    @property
    def is_real(self) -> bool:
        """False for the imaginary kinds (negative radius squared) and for 'zero' and 'unknown'."""
        return self.kind not in ("imaginary_sphere", "imaginary_circle", "imaginary_point_pair", "zero", "unknown")

    def __repr__(self) -> str:
        parts = [f"kind={self.kind!r}"]
        for n in self._names:
            v = getattr(self, n)
            parts.append(f"{n}={np.array2string(v, precision=6) if isinstance(v, np.ndarray) else f'{v:.6g}'}")
        return "Decomposition(" + ", ".join(parts) + ")"


def decompose(X, form: str = "ipns") -> Decomposition:
    """Kind and Euclidean parameters of an entity (Table I; eqs 15-17, 28, 31-32, 162).

    ``form`` says which null space X is given in: 'ipns' (default, the paper's
    plain symbols, e.g. the result of ``meet``) or 'opns' (the starred symbols,
    e.g. ``circle_through``).  Grade-1 and grade-4 blades are unambiguous.
    """
    return Decomposition(_decompose(X, form))


def classify(X, form: str = "ipns") -> str:
    """The kind of an entity, e.g. 'circle' or 'imaginary_circle'."""
    return _decompose(X, form)["kind"]


class Meet:
    """Result of ``meet``: ``blade`` (IPNS Multivector), ``kind`` (as in
    ``decompose``), ``verdict`` ('real', 'tangent', 'empty', 'parallel',
    'coincident') and, for two lines, their ``distance``."""

    def __init__(self, t):
        self.blade, self.verdict, self.kind, self.distance = t

    def decompose(self) -> Decomposition:
        """The :class:`Decomposition` of the meet's IPNS ``blade``."""
        return decompose(self.blade)

    def __repr__(self) -> str:
        return f"Meet(verdict={self.verdict!r}, kind={self.kind!r})"


def meet(A, B, C=None) -> Meet:
    """Meet of IPNS entities, the outer product where that is the meet (eq 25):
    sphere^sphere and sphere^plane = circle (24, 75, 80), circle^plane = point
    pair (82, with the plane in IPNS form: ``to_ipns(pi_star)``), line^sphere =
    point pair (34, 76), ``meet(S1, S2, pi)`` = point pair (85, 116),
    plane^plane = line, line^plane = flat point; two lines meet through their
    common perpendicular.  The verdict tells a real intersection from a
    tangent, empty (imaginary), parallel or coincident one.
    """
    return Meet(_meet(A, B) if C is None else _meet3(A, B, C))


class LineClosestPoints:
    """``p1`` on the first line, ``p2`` on the second, ``distance``, ``parallel``."""

    def __init__(self, t):
        self.p1, self.p2, self.distance, self.parallel = t

    def __repr__(self) -> str:
        return f"LineClosestPoints(distance={self.distance:.6g}, parallel={self.parallel})"


def closest_points(L1, L2) -> LineClosestPoints:
    """Closest points of two IPNS lines (the common perpendicular).  Parallel
    lines are reported with ``parallel=True`` and finite points."""
    return LineClosestPoints(_closest_points(L1, L2))


class Screw:
    """Screw of a motor: ``axis`` (IPNS line), ``point`` (nearest the origin),
    ``direction`` (unit), ``angle`` in [0, pi], ``translation`` along the
    direction and ``pitch`` = translation / angle (inf for a pure translation)."""

    def __init__(self, t):
        self.axis, self.point, self.direction, self.angle, self.translation, self.pitch = t

    def __repr__(self) -> str:
        return (f"Screw(point={self.point}, direction={self.direction}, angle={self.angle:.6g}, "
                f"translation={self.translation:.6g}, pitch={self.pitch:.6g})")


def motor_screw(M) -> Screw:
    """Screw axis, angle and pitch of a unit motor (Chasles), from the motor's
    log: ``screw(s.axis, s.angle, s.translation)`` is the same motion."""
    return Screw(_motor_screw(M))
