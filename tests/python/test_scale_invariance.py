"""Verdicts and tolerances independent of the unit.

The same configuration, built in units where its size is 1e-3, 1, 1e3 and 1e6,
must give the same verdict and kind, and Euclidean results equal after scaling
(relative tolerance REL, stated per quantity below).  The truths are
closed-form: the configurations are built so that the answer is known (a line
through the sphere's centre cuts it in two points at distance r, a plane at
distance h < r from the centre cuts a circle of radius sqrt(r^2 - h^2), ...).
"""
from __future__ import annotations

import numpy as np
import pytest

import cgakin as cg

SCALES = (1e-3, 1.0, 1e3, 1e6)


def rel(scale):
    """Relative agreement of lengths after scaling: 1e-8 at every scale.  The null-basis
    storage keeps every coefficient to relative rounding (docs/design.md section 2); with
    e+/e- storage the e0 weight of an entity of size l kept only ~eps l^2 (0.1 at 1e6)."""
    return 1e-8


REL = 1e-8
GEOMETRY_SCALES = SCALES


def _unit(v):
    return v / np.linalg.norm(v)


def test_issue_case_line_through_centre_of_sphere():
    c = np.array([-117.00448202, -145.41003099, 691.98529961])
    r = 716.9115993719802
    u = np.array([-0.75764351, 0.65218018, 0.02524538])
    m = cg.meet(cg.line(c, u), cg.sphere(c, r))
    assert (m.verdict, m.kind) == ("real", "point_pair")
    pts = m.decompose().points
    un = _unit(u)
    truth = sorted([c - r * un, c + r * un], key=lambda p: p @ un)
    got = sorted(pts, key=lambda p: p @ un)
    np.testing.assert_allclose(got, truth, rtol=0, atol=REL * r)


def _configs(rng, n):
    """Random unit-size configurations: centre c (|c| up to 2), radius r, unit u, offset h < r."""
    for _ in range(n):
        c = rng.uniform(-2, 2, 3)
        r = rng.uniform(0.05, 3.0)
        u = _unit(rng.normal(size=3))
        h = rng.uniform(0.0, 0.9) * r
        w = _unit(np.cross(u, rng.normal(size=3)))  # perpendicular to u
        yield c, r, u, h, w


@pytest.mark.parametrize("scale", GEOMETRY_SCALES)
def test_line_and_plane_cut_sphere_at_every_scale(scale):
    rng = np.random.default_rng(14)
    for c0, r0, u, h0, w in _configs(rng, 300):
        c, r, h = c0 * scale, r0 * scale, h0 * scale
        s = cg.sphere(c, r)
        # line at distance h from the centre: point pair at c + h w +- sqrt(r^2 - h^2) u
        m = cg.meet(cg.line(c + h * w, u), s)
        assert (m.verdict, m.kind) == ("real", "point_pair"), (scale, c, r, u, h)
        half = np.sqrt(r * r - h * h)
        got = sorted(m.decompose().points, key=lambda p: p @ u)
        np.testing.assert_allclose(got, [c + h * w - half * u, c + h * w + half * u], rtol=0, atol=rel(scale) * (np.linalg.norm(c) + r))
        # plane at distance h from the centre: circle of radius sqrt(r^2 - h^2) centred at c + h u
        m = cg.meet(s, cg.plane_at(c + h * u, u))
        assert (m.verdict, m.kind) == ("real", "circle"), (scale, c, r, u, h)
        d = m.decompose()
        np.testing.assert_allclose(d.center, c + h * u, rtol=0, atol=rel(scale) * (np.linalg.norm(c) + r))
        assert abs(d.radius - half) <= rel(scale) * (np.linalg.norm(c) + r)
        # the plane and line beyond the sphere: empty; the tangent plane: tangent
        assert cg.meet(s, cg.plane_at(c + 1.5 * r * u, u)).verdict == "empty"
        assert cg.meet(cg.line(c + 1.5 * r * w, u), s).verdict == "empty"
        assert cg.meet(s, cg.plane_at(c + r * u, u)).verdict == "tangent"


@pytest.mark.parametrize("scale", GEOMETRY_SCALES)
def test_decompose_rounds_from_points_at_every_scale(scale):
    """circle_through / point_pair_through / sphere_through of points ~ scale: the kind and
    the parameters scaled (the ik helper saw 'unknown' for coordinates ~1000)."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        a, b, c, d = (rng.uniform(-1, 1, (4, 3)) + rng.uniform(-3, 3, 3)) * scale
        pp = cg.decompose(cg.point_pair_through(a, b), "opns")
        assert pp.kind == "point_pair"
        np.testing.assert_allclose(pp.center, (a + b) / 2, rtol=0, atol=rel(scale) * scale * 10)
        assert abs(pp.radius - np.linalg.norm(a - b) / 2) <= rel(scale) * scale * 10
        z = cg.decompose(cg.circle_through(a, b, c), "opns")
        assert z.kind == "circle"
        for p in (a, b, c):
            assert abs(np.linalg.norm(p - z.center) - z.radius) <= 10 * rel(scale) * z.radius
            assert abs((p - z.center) @ z.normal) <= 10 * rel(scale) * z.radius
        s = cg.decompose(cg.sphere_through(a, b, c, d), "opns")
        assert s.kind == "sphere"
        for p in (a, b, c, d):
            assert abs(np.linalg.norm(p - s.center) - s.radius) <= 10 * rel(scale) * s.radius
        # the IPNS forms decompose the same way
        assert cg.classify(cg.to_ipns(cg.circle_through(a, b, c))) == "circle"


@pytest.mark.parametrize("scale", GEOMETRY_SCALES)
def test_flat_meets_at_every_scale(scale):
    rng = np.random.default_rng(3)
    for _ in range(200):
        p = rng.uniform(-3, 3, 3) * scale
        n1, n2 = _unit(rng.normal(size=3)), _unit(rng.normal(size=3))
        m = cg.meet(cg.plane_at(p, n1), cg.plane_at(p, n2))
        assert (m.verdict, m.kind) == ("real", "line")
        L = m.decompose()
        assert np.linalg.norm(np.cross(L.location - p, L.direction)) <= rel(scale) * (np.linalg.norm(p) + scale)
        # a plane and its parallel: parallel; a line in a plane: coincident; line through plane: flat point
        assert cg.meet(cg.plane_at(p, n1), cg.plane_at(p + scale * n1, n1)).verdict == "parallel"
        u = _unit(np.cross(n1, n2))
        assert cg.meet(cg.line(p, u), cg.plane_at(p, n1)).verdict == "coincident"
        fp = cg.meet(cg.line(p, n1 + 0.3 * u), cg.plane_at(p, n1))
        assert fp.kind == "flat_point"
        np.testing.assert_allclose(fp.decompose().location, p, rtol=0, atol=rel(scale) * (np.linalg.norm(p) + scale))
        # two lines through p meet there; shifted by scale along their normal they are skew
        m = cg.meet(cg.line(p, n1), cg.line(p, n2))
        assert m.kind == "flat_point"
        m = cg.meet(cg.line(p, n1), cg.line(p + scale * _unit(np.cross(n1, n2)), n2))
        assert m.verdict == "empty" and abs(m.distance - scale) <= rel(scale) * (np.linalg.norm(p) + scale)


@pytest.mark.parametrize("scale", SCALES)
def test_points_and_small_rounds_at_every_scale(scale):
    """A point is a point; a sphere of radius 0.1 of its distance from the origin is a sphere."""
    rng = np.random.default_rng(5)
    for _ in range(100):
        x = rng.uniform(-3, 3, 3) * scale
        assert cg.classify(cg.point(x)) == "point"
        r = 0.1 * np.linalg.norm(x)
        d = cg.decompose(cg.sphere(x, r))
        assert d.kind == "sphere" and abs(d.radius - r) <= 10 * rel(scale) * np.linalg.norm(x)
        assert cg.classify(cg.sphere_r2(x, -r * r)) == "imaginary_sphere"
        # the weight of a normalized entity does not depend on the unit
        assert abs(cg.decompose(cg.sphere(x, r)).weight - 1.0) < 1e-12


def test_scale_lengths_is_the_dilation():
    """scale_lengths(up(x), s) == up(s x) (exact formula of the outermorphism)."""
    from cgakin._core import _scale_lengths, _entity_length_scale
    rng = np.random.default_rng(1)
    for _ in range(50):
        x, s = rng.normal(size=3) * 10, rng.uniform(0.01, 100)
        np.testing.assert_allclose(_scale_lengths(cg.up(x), s).to_array(), cg.up(s * x).to_array(), rtol=1e-13, atol=1e-13)
        # the length scale of a sphere is of the order of its size
        c, r = rng.normal(size=3), rng.uniform(0.1, 2)
        for k in SCALES:
            ell = _entity_length_scale(cg.sphere(k * c, k * r))
            assert 0.3 * k * min(r, 1) < ell < 3 * k * (np.linalg.norm(c) + r)


# ---------------------------------------------------------------- ik, vision, kinematics

def _sorted_solutions(r):
    return sorted((lab, tuple(np.round(q, 6))) for lab, q in zip(r.labels, r.solutions))


def _same_branches(r1, r2, atol=1e-8):
    """Same verdict, same branch labels (the root numbers '#k' of the plane case are an
    enumeration order, so compared without them) and the same joint angles."""
    assert r1.reach == r2.reach and r1.reason == r2.reason
    base = lambda lab: lab.split("#")[0]  # noqa: E731
    assert sorted(map(base, r1.labels)) == sorted(map(base, r2.labels))
    for lab, q in zip(r2.labels, r2.solutions):
        d = [np.abs(np.angle(np.exp(1j * (np.asarray(q) - q1)))).max()
             for l1, q1 in zip(r1.labels, r1.solutions) if base(l1) == base(lab)]
        assert min(d) <= atol, (lab, q)


@pytest.mark.parametrize("scale", (1e-3, 1e3, 1e6))
def test_arm5_same_joint_angles_and_verdicts_in_any_unit(scale):
    """Arm5 with every length times `scale` (e.g. millimetres: 1e3) gives the joint angles
    of the metre arm (to 1e-8 rad) for poses, position + plane and positions, and the same
    reachability verdicts, including unreachable targets."""
    base = (0.125, 0.10, 0.20, 0.15, 0.08)
    a1, a2 = cg.Arm5(*base), cg.Arm5(*(scale * v for v in base))
    rng = np.random.default_rng(11)
    for _ in range(60):
        q = rng.uniform(-np.pi, np.pi, 5)
        T1 = a1.fk(q)
        T2 = a2.fk(q)
        np.testing.assert_allclose(T2[:3, 3], scale * T1[:3, 3], rtol=0, atol=1e-12 * scale)
        _same_branches(a1.ik(T1), a2.ik(T2))
        _same_branches(a1.ik(T1[:3, 3], plane=T1[:3, 0]), a2.ik(T2[:3, 3], plane=T2[:3, 0]))
        _same_branches(a1.ik(T1[:3, 3]), a2.ik(T2[:3, 3]))
        _same_branches(a1.ik(T1[:3, 3], direction=T1[:3, 2]), a2.ik(T2[:3, 3], direction=T2[:3, 2]))
    # reachability of points inside, outside and at the outer boundary
    for _ in range(200):
        p = rng.uniform(-0.7, 0.7, 3)
        assert a1.reachability(p) == a2.reachability(scale * p)
    home = a1.fk(np.zeros(5))[:3, 3]  # the arm straight up: the outer boundary (tangent verdict)
    assert a1.reachability(home) == a2.reachability(scale * home)
    far = home * 1.01
    assert a1.reachability(far) == a2.reachability(scale * far)
    _same_branches(a1.ik(a1.fk(np.zeros(5))), a2.ik(a2.fk(np.zeros(5))))


@pytest.mark.parametrize("scale", (1e-3, 1e3, 1e6))
def test_pan_tilt_same_angles_in_any_unit(scale):
    h1, h2 = cg.PanTilt(0.30, 0.05), cg.PanTilt(0.30 * scale, 0.05 * scale)
    rng = np.random.default_rng(12)
    for _ in range(100):
        p = rng.uniform(-1, 1, 3)
        _same_branches(h1.ik(p), h2.ik(scale * p))
    for p in (np.array([0.0, 0.30, 0.0]), np.array([0.01, 0.31, 0.0])):  # on the axis, inside S_1
        _same_branches(h1.ik(p), h2.ik(scale * p))


@pytest.mark.parametrize("scale", SCALES)
def test_triangulation_scales_and_keeps_the_parallel_verdict(scale):
    """A rig with baseline 0.1 * scale looking at points 1 * scale away: the triangulated
    points are scale times those at scale 1, the statuses equal; parallel rays (points at
    infinity: equal normalized coordinates) are parallel at every scale."""
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    rng = np.random.default_rng(13)
    X = rng.uniform(-0.3, 0.3, (50, 3)) + [0, 0, 1.0]

    def run(s):
        left = cg.vision.Camera(K)
        right = cg.vision.Camera(K, R=np.eye(3), t=np.array([-0.1 * s, 0, 0]))
        rig = cg.vision.StereoRig(left, right)
        uv_l, uv_r = left.project(s * X), right.project(s * X)
        res = rig.triangulate(uv_l, uv_r)
        par = rig.triangulate(uv_l[:5], uv_l[:5])  # same pixel in both: parallel rays
        return res, par
    r1, p1 = run(1.0)
    rs, ps = run(scale)
    np.testing.assert_allclose(rs.points, scale * r1.points, rtol=1e-9)
    np.testing.assert_array_equal(rs.status, r1.status)
    np.testing.assert_allclose(rs.points / scale, X, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(ps.status, p1.status)
    assert (ps.status == 1).all()


@pytest.mark.parametrize("scale", SCALES)
def test_numerical_ik_iterates_the_same_in_any_unit(scale):
    """The damped least squares works on positions in units of the chain's size: the same
    chain in any unit takes the same iterations and returns the same q (tol_position is
    in the chain's unit, so scaled with it)."""
    dh = np.array([[0.3, np.pi / 2, 0.2, 0], [0.4, 0, 0, 0], [0.3, 0, 0, 0], [0, np.pi / 2, 0.1, 0],
                   [0, -np.pi / 2, 0.1, 0], [0, 0, 0.05, 0]])

    def chain(s):
        t = dh.copy()
        t[:, 0] *= s
        t[:, 2] *= s
        return cg.Chain.from_dh(t)
    c1, cs = chain(1.0), chain(scale)
    rng = np.random.default_rng(21)
    for _ in range(10):
        q = rng.uniform(-2, 2, 6)
        T1, Ts = c1.fk(q), cs.fk(q)
        q0 = q + rng.uniform(-0.3, 0.3, 6)
        r1 = c1.ik(T1, q0=q0, tol_position=1e-9)
        rs = cs.ik(Ts, q0=q0, tol_position=1e-9 * scale)
        assert r1.converged and rs.converged
        assert r1.iterations == rs.iterations
        np.testing.assert_allclose(rs.q, r1.q, rtol=0, atol=1e-7)
        np.testing.assert_allclose(cs.fk(rs.q)[:3, 3], Ts[:3, 3], rtol=0, atol=1e-9 * scale)


@pytest.mark.parametrize("scale", SCALES)
def test_numerical_ik_with_a_prismatic_joint_in_any_unit(scale):
    """A chain with a prismatic joint (its variable a length): scaled by `scale`, with its
    limits and the prismatic q scaled too, takes the same iterations; the revolute angles
    are equal and the prismatic variable is scale times the metre one."""
    dh = np.array([[0.3, np.pi / 2, 0.2, 0], [0.0, np.pi / 2, 0.1, 0], [0.3, 0, 0, 0], [0, np.pi / 2, 0.1, 0],
                   [0, -np.pi / 2, 0.1, 0], [0, 0, 0.05, 0]])
    lo = np.array([-np.pi, -0.2, -np.pi, -np.pi, -np.pi, -np.pi])
    hi = np.array([np.pi, 0.4, np.pi, np.pi, np.pi, np.pi])
    unit = np.array([1.0, 1, 1, 1, 1, 1])

    def chain(s):
        t = dh.copy()
        t[:, 0] *= s
        t[:, 2] *= s
        k = unit.copy()
        k[1] = s
        return cg.Chain.from_dh(t, joint_types="RPRRRR", lower=lo * k, upper=hi * k), k
    (c1, _), (cs, k) = chain(1.0), chain(scale)
    rng = np.random.default_rng(22)
    for _ in range(10):
        q = rng.uniform(-1, 1, 6) * [2, 0.15, 2, 2, 2, 2]
        q0 = q + rng.uniform(-0.2, 0.2, 6) * [1, 0.1, 1, 1, 1, 1]
        r1 = c1.ik(c1.fk(q), q0=q0, tol_position=1e-9)
        rs = cs.ik(cs.fk(q * k), q0=q0 * k, tol_position=1e-9 * scale)
        assert r1.converged and rs.converged
        assert r1.iterations == rs.iterations
        np.testing.assert_allclose(rs.q / k, r1.q, rtol=0, atol=1e-7)
