"""Geometry layer from Python, against analytic geometry and scipy's rotations."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.spatial.transform import Rotation

import cgakin
from cgakin import geometry as g

coord = st.floats(-3, 3, allow_nan=False, allow_infinity=False)
vec = st.tuples(coord, coord, coord).map(np.array)
unit = vec.filter(lambda v: np.linalg.norm(v) > 0.1).map(lambda v: v / np.linalg.norm(v))
radius = st.floats(0.05, 3)


def proportional(a, b):
    """The factor l with a = l b (asserts it exists)."""
    a, b = a.to_array(), b.to_array()
    k = np.argmax(np.abs(b))
    lam = a[k] / b[k]
    np.testing.assert_allclose(a, lam * b, atol=1e-8 * np.max(np.abs(a)))
    return lam


@given(vec, radius)
def test_sphere_roundtrip(c, r):
    d = g.decompose(g.sphere(c, r))
    assert d.kind == "sphere" and d.family == "round"
    np.testing.assert_allclose(d.center, c, atol=1e-12)
    assert d.radius == pytest.approx(r, abs=1e-12)
    d = g.decompose(g.sphere_r2(c, -r * r))
    assert d.kind == "imaginary_sphere" and d.radius2 == pytest.approx(-r * r, abs=1e-11)
    assert g.decompose(g.point(c)).kind == "point"


@given(vec, unit, radius)
def test_circle_line_plane_pair_roundtrip(c, n, r):
    z = g.decompose(g.circle(c, n, r))
    assert z.kind == "circle"
    np.testing.assert_allclose(z.center, c, atol=1e-10)
    np.testing.assert_allclose(z.normal, n, atol=1e-10)
    assert z.radius == pytest.approx(r, abs=1e-10)
    L = g.decompose(g.line(c, 2 * n))
    assert L.kind == "line"
    np.testing.assert_allclose(L.direction, n, atol=1e-12)
    np.testing.assert_allclose(L.moment, np.cross(c, n), atol=1e-12)
    p = g.decompose(g.plane(3 * n, r))
    assert p.kind == "plane"
    np.testing.assert_allclose(p.normal, n, atol=1e-12)
    assert p.distance == pytest.approx(r)
    b = c + r * n
    for P in (g.decompose(g.point_pair(c, b)), g.decompose(g.point_pair_through(c, b), form="opns")):
        assert P.kind == "point_pair"
        np.testing.assert_allclose(P.points, [c, b], atol=1e-10)


def test_circumsphere_by_linear_solve(rng):
    for _ in range(50):
        a, b, c, d = rng.uniform(-2, 2, (4, 3))
        A = np.array([b - a, c - a, d - a])
        if abs(np.linalg.det(A)) < 1e-2:
            continue
        rhs = 0.5 * np.array([b @ b - a @ a, c @ c - a @ a, d @ d - a @ a])
        center = np.linalg.solve(A, rhs)
        s = g.decompose(g.sphere_through(a, b, c, d))  # grade 4: the starred form, eq (21)
        assert s.kind == "sphere"
        np.testing.assert_allclose(s.center, center, atol=1e-9)
        assert s.radius == pytest.approx(np.linalg.norm(a - center), abs=1e-9)


def test_circle_of_sphere_and_plane_by_hand(rng):
    for _ in range(30):
        c = rng.uniform(-2, 2, 3)
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        r = rng.uniform(0.5, 2)
        h = rng.uniform(-0.9, 0.9) * r
        m = g.meet(g.sphere(c, r), g.plane(n, n @ c + h))  # eq (75)
        assert (m.verdict, m.kind) == ("real", "circle")
        z = m.decompose()
        np.testing.assert_allclose(z.center, c + h * n, atol=1e-10)
        assert z.radius == pytest.approx(np.sqrt(r * r - h * h), abs=1e-10)
        assert abs(z.normal @ n) == pytest.approx(1.0)
        s = g.decompose(g.sphere_of(m.blade))  # eq (32)
        np.testing.assert_allclose(s.center, c + h * n, atol=1e-10)
        far = g.meet(g.sphere(c, r), g.plane(n, n @ c + 2 * r))
        assert (far.verdict, far.kind) == ("empty", "imaginary_circle")
        assert far.decompose().radius2 == pytest.approx(-3 * r * r)
        assert g.meet(g.sphere(c, r), g.plane(n, n @ c - r)).verdict == "tangent"


def test_line_through_sphere_by_quadratic(rng):
    for _ in range(30):
        c = rng.uniform(-2, 2, 3)
        p = c + rng.uniform(-0.5, 0.5, 3)
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        r = rng.uniform(1, 2)
        B, C = u @ (p - c), (p - c) @ (p - c) - r * r
        ts = np.sort(np.roots([1, 2 * B, C]).real)
        m = g.meet(g.line(p, u), g.sphere(c, r))  # eq (76)
        assert m.kind == "point_pair"
        pts = m.decompose().points
        ts_found = np.sort((pts - p) @ u)
        np.testing.assert_allclose(ts_found, ts, atol=1e-10)
        np.testing.assert_allclose(np.linalg.norm(pts - c, axis=1), r, atol=1e-10)
        w = np.cross(u, [1, 0, 0]) if abs(u[0]) < 0.9 else np.cross(u, [0, 1, 0])
        w /= np.linalg.norm(w)
        miss = g.meet(g.line(c + 1.5 * r * w, u), g.sphere(c, r))
        assert (miss.verdict, miss.kind) == ("empty", "imaginary_point_pair")


def test_line_of_two_planes_by_cross_product(rng):
    for _ in range(30):
        n1, n2 = rng.normal(size=(2, 3))
        d1, d2 = rng.uniform(-2, 2, 2)
        m = g.meet(g.plane(n1, d1), g.plane(n2, d2))
        assert m.kind == "line"
        L = m.decompose()
        u = np.cross(n1, n2)
        assert abs(L.direction @ u / np.linalg.norm(u)) == pytest.approx(1.0)
        x = L.location
        assert x @ n1 / np.linalg.norm(n1) == pytest.approx(d1)
        assert x @ n2 / np.linalg.norm(n2) == pytest.approx(d2)
    assert g.meet(g.plane([0, 0, 1], 0), g.plane([0, 0, 2], 1)).verdict == "parallel"
    assert g.meet(g.plane([0, 0, 1], 1), g.plane([0, 0, 1], 1)).verdict == "coincident"


def test_two_spheres_and_a_plane(rng):
    # eqs (85), (116): S1 ^ S2 ^ pi
    c1, c2 = np.array([0.0, 0, 0]), np.array([1.5, 0, 0])
    pp = g.meet(g.sphere(c1, 1.0), g.sphere(c2, 1.0), g.plane([0, 0, 1], 0.0))
    assert pp.kind == "point_pair"
    y = np.sqrt(1 - 0.75**2)
    got = sorted(map(tuple, np.round(pp.decompose().points, 12)))
    np.testing.assert_allclose(got, [(0.75, -y, 0), (0.75, y, 0)], atol=1e-12)


def test_degenerate_constructions_raise():
    a, b, c, d = np.eye(3)[0], np.eye(3)[1], np.zeros(3), np.array([1.0, 1, 0])
    with pytest.raises(ValueError, match="coplanar"):
        g.sphere_through(a, b, c, d)
    with pytest.raises(ValueError, match="collinear"):
        g.circle_through(a, 2 * a, 3 * a)
    with pytest.raises(ValueError, match="collinear"):
        g.plane_through(a, 2 * a, 3 * a)
    with pytest.raises(ValueError, match="coincide"):
        g.line_through(a, a)
    with pytest.raises(ValueError, match=r"\(3,\)"):
        g.sphere([1, 2], 1.0)
    with pytest.raises(ValueError, match="NaN"):
        g.point([np.nan, 0, 0])
    with pytest.raises(ValueError):
        g.decompose(g.sphere(a, 1), form="bogus")


def test_lines_closest_points(rng):
    for _ in range(30):
        p1, u1, p2, u2 = rng.normal(size=(4, 3))
        c = g.closest_points(g.line(p1, u1), g.line(p2, u2))
        assert not c.parallel
        # the segment is perpendicular to both lines and its length is the classic formula
        assert (c.p1 - c.p2) @ u1 == pytest.approx(0, abs=1e-10)
        assert (c.p1 - c.p2) @ u2 == pytest.approx(0, abs=1e-10)
        n = np.cross(u1, u2)
        assert c.distance == pytest.approx(abs((p2 - p1) @ n) / np.linalg.norm(n))
    par = g.closest_points(g.line([0, 0, 0], [1, 0, 0]), g.line([0, 2, 0], [-1, 0, 0]))
    assert par.parallel and par.distance == pytest.approx(2) and np.all(np.isfinite(par.p1))


def test_distances(rng):
    x, c = rng.normal(size=(2, 3))
    assert g.point_distance(cgakin.up(x), 2.0 * cgakin.up(c)) == pytest.approx(np.linalg.norm(x - c))
    assert g.point_sphere_distance(x, g.sphere(c, 0.5)) == pytest.approx(np.linalg.norm(x - c) - 0.5)
    assert g.point_plane_distance(x, g.plane([0, 0, 2], 1)) == pytest.approx(x[2] - 1)
    np.testing.assert_allclose(g.directed_distance(g.line(c, [0, 0, 1]), x), [x[0] - c[0], x[1] - c[1], 0], atol=1e-12)


def test_motor_matrix_against_scipy(rng):
    for _ in range(30):
        p, u = rng.normal(size=(2, 3))
        u /= np.linalg.norm(u)
        th, d = rng.uniform(-6, 6), rng.uniform(-1, 1)
        T = g.motor_to_matrix(g.screw(g.line(p, u), th, d))
        R = Rotation.from_rotvec(th * u).as_matrix()
        np.testing.assert_allclose(T[:3, :3], R, atol=1e-12)
        np.testing.assert_allclose(T[:3, 3], p - R @ p + d * u, atol=1e-12)
        np.testing.assert_allclose(g.motor_to_matrix(g.matrix_to_motor(T)), T, atol=1e-12)
        s = g.motor_screw(g.matrix_to_motor(T))
        np.testing.assert_allclose(g.motor_to_matrix(g.screw(s.axis, s.angle, s.translation)), T, atol=1e-10)
    # batches
    Ts = np.stack([g.motor_to_matrix(g.motor(rng.normal(size=3), rng.normal(size=3), a)) for a in (0.1, 1, 2)])
    Ms = g.matrix_to_motor(Ts)
    assert Ms.shape == (3, 32)
    np.testing.assert_allclose(g.motor_to_matrix(Ms), Ts, atol=1e-12)
    with pytest.raises(ValueError, match=r"\(4,4\)"):
        g.matrix_to_motor(np.eye(3))
    with pytest.raises(ValueError, match="rotation"):
        g.matrix_to_motor(np.diag([1.0, 1, -1, 1]))


def test_transform_entity_equals_entity_of_transformed_points(rng):
    pts = rng.uniform(-2, 2, (4, 3))
    Rm = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    t = rng.normal(size=3)
    H = np.eye(4)
    H[:3, :3], H[:3, 3] = Rm, t
    n = np.array([2.0, -1, 2]) / 3
    versors = [
        (g.matrix_to_motor(H), lambda x: Rm @ x + t, 1),
        (g.translator(t), lambda x: x + t, 1),
        (g.rotor([0, 1, 0], 0.8), lambda x: Rotation.from_rotvec([0, 0.8, 0]).as_matrix() @ x, 1),
        (g.dilator([0.5, 0, 1], 1.7), lambda x: np.array([0.5, 0, 1]) + 1.7 * (x - [0.5, 0, 1]), 1),
        (g.reflection(g.plane(n, 0.3)), lambda x: x - 2 * (n @ x - 0.3) * n, -1),
    ]
    builders = [
        (lambda P: cgakin.up(P[0]), 1),
        (lambda P: g.point_pair_through(P[0], P[1]), 2),
        (lambda P: g.line_through(P[0], P[1]), 2),
        (lambda P: g.circle_through(*P[:3]), 3),
        (lambda P: g.plane_through(*P[:3]), 3),
        (lambda P: g.sphere_through(*P), 4),
    ]
    for V, f, orient in versors:
        fpts = np.array([f(x) for x in pts])
        for build, _ in builders:
            X, Y = build(pts), build(fpts)
            assert proportional(V >> X, Y) > 0
            assert orient * proportional(V >> g.to_ipns(X), g.to_ipns(Y)) > 0


def test_motor_rt_round_trip_against_rodrigues(rng):
    from scipy.spatial.transform import Rotation

    for _ in range(100):
        rv = rng.uniform(-3, 3, 3)
        t = rng.uniform(-2, 2, 3)
        R = Rotation.from_rotvec(rv).as_matrix()
        M = g.rt_to_motor(R, t)
        R2, t2 = g.motor_to_rt(M)
        assert np.allclose(R2, R, atol=1e-12) and np.allclose(t2, t, atol=1e-12)
        x = rng.uniform(-1, 1, 3)
        assert np.allclose(cgakin.down(M >> cgakin.up(x)), R @ x + t, atol=1e-12)
    with pytest.raises(ValueError, match=r"\(3,3\)"):
        g.rt_to_motor(np.eye(4), np.zeros(3))
    with pytest.raises(ValueError):
        g.rt_to_motor(2 * np.eye(3), np.zeros(3))
