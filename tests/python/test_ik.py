"""cgakin.ik from Python: round trips through fk, batch forms, verdicts, bad input.

Truths: forward kinematics of every returned branch; the optical axis through the
target; an independent numpy implementation of the documented joint conventions.
"""
import numpy as np
import pytest

import cgakin
from cgakin.ik import REACH_VERDICTS, Arm5, PanTilt


def rot(v, k, th):
    """Rodrigues: v about the unit axis k by th."""
    return v * np.cos(th) + np.cross(k, v) * np.sin(th) + k * (k @ v) * (1 - np.cos(th))


def reference_fk(arm, q):
    u = np.array([np.cos(q[0]), 0, -np.sin(q[0])])
    w0 = np.array([-np.sin(q[0]), 0, -np.cos(q[0])])
    e2 = np.array([0.0, 1, 0])
    p0 = arm.r0 * u + arm.h * e2
    p1 = p0 + arm.d1 * (np.cos(q[1]) * e2 + np.sin(q[1]) * u)
    f = np.cos(q[1] + q[2]) * e2 + np.sin(q[1] + q[2]) * u
    p2 = p1 + arm.d2 * f
    w = rot(w0, f, q[3])
    t = np.cos(q[4]) * f + np.sin(q[4]) * np.cross(w, f)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = np.cross(w, t), w, t, p2 + arm.d3 * t
    return T


def random_q(arm, rng, n):
    lo, hi = arm.limits
    return rng.uniform(lo, hi, size=(n, 5))


def wrapped(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def test_fk_follows_the_documented_conventions(rng):
    arm = Arm5()
    for q in rng.uniform(-np.pi, np.pi, size=(200, 5)):
        np.testing.assert_allclose(arm.fk(q), reference_fk(arm, q), atol=1e-13)
    np.testing.assert_allclose(arm.fk(np.zeros(5))[:3, :3], [[1, 0, 0], [0, 0, 1], [0, -1, 0]], atol=1e-15)


def test_pose_round_trip_single(rng):
    arm = Arm5()
    for q in random_q(arm, rng, 300):
        T = arm.fk(q)
        r = arm.ik(T)
        assert r.reach in REACH_VERDICTS and r.reach != "unreachable"
        assert r.solutions.shape == (len(r.labels), 5) and r.within_limits.shape == (len(r.labels),)
        d = np.abs(wrapped(r.solutions - q)).max(axis=1)
        assert d.min() < 1e-7
        for s in r.solutions:
            F = arm.fk(s)
            np.testing.assert_allclose(F[:3, 3], T[:3, 3], atol=1e-9)
            np.testing.assert_allclose(F[:3, 2], T[:3, 2], atol=1e-9)
            assert abs(abs(F[:3, 0] @ T[:3, 0]) - 1) < 1e-9  # same gripper plane


def test_batch_round_trip_10k(rng):
    arm = Arm5()
    q = random_q(arm, rng, 10000)
    T = arm.fk(q)
    b = arm.ik_batch(T)
    sol, valid, inside, reach = b.solutions, b.valid, b.within_limits, b.reach_code
    assert sol.shape == (10000, 8, 5) and valid.shape == (10000, 8) and reach.shape == (10000,)
    assert valid.any(axis=1).all()
    d = np.where(valid, np.abs(wrapped(sol - q[:, None, :])).max(axis=2), np.inf)
    assert (d.min(axis=1) < 1e-7).all()
    F = arm.fk(sol[valid])
    idx = np.nonzero(valid)[0]
    np.testing.assert_allclose(F[:, :3, 3], T[idx, :3, 3], atol=1e-9)
    np.testing.assert_allclose(F[:, :3, 2], T[idx, :3, 2], atol=1e-9)
    assert np.all(np.isnan(sol[~valid]))
    assert not (inside & ~valid).any()
    # one shape of result: the verdict strings of the single call, and fixed slots (slot k is
    # the branch labels[k] for every pose)
    assert len(b) == 10000 and b.labels[0] == "front/up/near/+" and len(set(b.labels)) == 8
    for i in range(0, 10000, 97):
        one = arm.ik(T[i])
        assert (b.reach[i], b.reason[i]) == (one.reach, one.reason)
        assert b.valid[i].sum() + b.extra[i] == len(one)
        for lab, s in zip(one.labels, one.solutions):
            k = b.labels.index(lab)
            np.testing.assert_allclose(b.solutions[i, k], s, atol=0)


def test_direction_targets_return_both_wrist_points(rng):
    arm = Arm5()
    p, l = np.array([0.02, 0.35, 0.01]), np.array([0.3, -1.0, 0.2])
    r = arm.ik(p, direction=l)
    assert len(r) == 16 and len(set(r.labels)) == 16
    u = l / np.linalg.norm(l)
    for s, lab in zip(r.solutions, r.labels):
        F = arm.fk(s)
        np.testing.assert_allclose(F[:3, 3], p, atol=1e-9)
        np.testing.assert_allclose(F[:3, 2], -u if "/far/" in lab else u, atol=1e-9)
    # with a gripper plane containing l_t: only branches with that plane
    n = np.cross(u, [0, 0, 1.0])
    rp = arm.ik(p, direction=l, plane=n)
    for s in rp.solutions:
        assert abs(arm.fk(s)[:3, 1] @ n) < 1e-7  # the wrist axis lies in pi_t


def test_position_targets_and_entities():
    arm = Arm5()
    x = np.array([0.3, 0.25, 0.1])
    r = arm.ik(x, return_entities=True)
    assert r.reach in ("circle", "sphere") and len(r) > 0
    for s in r.solutions:
        np.testing.assert_allclose(arm.fk(s)[:3, 3], x, atol=1e-9)
    E = r.entities
    assert isinstance(E["P_n2"], cgakin.Multivector) and E["P_n2"].grades(1e-12) == [3]
    pts = arm.joint_points(r.solutions[0])
    P2 = cgakin.up(pts[2])
    assert abs((P2 * E["S_t"]).scalar()) < 1e-12  # p2 lies on S_t (74)
    assert abs((cgakin.up(pts[0]) * E["pi_1"]).scalar()) < 1e-12  # p0 on pi_1 (81)


def test_verdicts():
    arm = Arm5()
    assert arm.ik(np.array([2.0, 0, 0])).reach == "unreachable"
    ro = arm.d1 + arm.d2 + arm.d3
    tangent = np.array([arm.r0 + ro, arm.h, 0])
    r = arm.ik(tangent)
    assert r.reach == "tangent" and len(r) > 0
    np.testing.assert_allclose(arm.fk(r.solutions[0])[:3, 3], tangent, atol=1e-9)
    assert arm.ik(tangent + [1e-3, 0, 0]).reach == "unreachable"
    axis = arm.ik(np.array([0, 0.35, 0]))
    assert axis.reach == "singular_base_axis" and np.isfinite(axis.solutions).all()
    assert "axis" in axis.reason


def test_bad_input():
    with pytest.raises(ValueError, match="d1"):
        Arm5(d1=-0.1)
    arm = Arm5()
    with pytest.raises(ValueError, match="NaN"):
        arm.ik(np.array([np.nan, 0, 0]))
    with pytest.raises(ValueError, match="shape"):
        arm.ik(np.zeros(2))
    with pytest.raises(ValueError, match="zero"):
        arm.ik(np.array([0.2, 0.3, 0]), direction=[1, 0, 0], plane=[0, 0, 0])
    with pytest.raises(ValueError):
        arm.ik(np.array([0.2, 0.3, 0]), direction=[0, 0, 0])
    with pytest.raises(ValueError, match=r"\(N,4,4\)"):
        arm.ik_batch(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="NaN"):
        PanTilt().ik([0, np.nan, 1])
    with pytest.raises(ValueError):
        PanTilt(d2=-1)


def test_pan_tilt_fixates_random_targets(rng):
    head = PanTilt()
    X = rng.uniform(-3, 3, size=(5000, 3))
    b = head.ik_batch(X)
    sol, valid, inside = b.solutions, b.valid, b.within_limits
    assert b.labels == ["front", "back"] and b.reach.shape == (5000,)
    far = np.linalg.norm(X - [0, head.h, 0], axis=1) > head.d2
    assert (valid.all(axis=1) == far).all()
    T = head.fk(sol[valid])
    Xv = np.repeat(X, 2, axis=0)[valid.ravel()]
    d = Xv - T[:, :3, 3]
    depth = np.einsum("ij,ij->i", d, T[:, :3, 2])
    off = d - depth[:, None] * T[:, :3, 2]
    assert np.linalg.norm(off, axis=1).max() < 1e-9 and (depth > 0).all()
    for i in range(0, 5000, 251):
        one = head.ik(X[i])
        assert b.reach[i] == one.reach and b.reason[i] == one.reason
        np.testing.assert_allclose(b.solutions[i][b.valid[i]], one.solutions, atol=0)
    r = head.ik(X[0], return_entities=True)
    assert r.solutions.shape == (2, 2) and r.labels == ["front", "back"]
    assert r.entities["P_p2"].grades(1e-12) == [3]


def test_position_and_gripper_plane_the_5dof_case(rng):
    """(96)-(101): p_t and the gripper plane only; every answer has that plane."""
    arm = Arm5()
    recovered = 0
    Q = random_q(arm, rng, 2000)
    for q in Q:
        T = arm.fk(q)
        r = arm.ik(T[:3, 3], plane=T[:3, 0])
        for s in r.solutions:
            F = arm.fk(s)
            np.testing.assert_allclose(F[:3, 3], T[:3, 3], atol=1e-9)
            assert abs(abs(F[:3, 0] @ T[:3, 0]) - 1) < 1e-9
        recovered += bool(len(r)) and np.abs(wrapped(r.solutions - q)).max(axis=1).min() < 1e-6
        assert all("#" in lab for lab in r.labels)
    # the C++ test measures 0 misses in 100 000 poses
    assert recovered == len(Q)


def test_arm_and_head_as_kinematic_chains(rng):
    """Arm5.chain() / PanTilt.chain() are the same forward model as a cgakin.Chain:
    equal poses, and the chain's line Jacobian (eq 71-73) equals finite differences
    of the arm's own fk."""
    from cgakin.ik import Arm5, PanTilt

    for model, dof in ((Arm5(), 5), (PanTilt(), 2)):
        chain = model.chain()
        assert chain.dof == dof
        lo, hi = np.asarray(model._core.lower), np.asarray(model._core.upper)
        for _ in range(200):
            q = rng.uniform(np.maximum(lo, -3), np.minimum(hi, 3))
            assert np.allclose(chain.fk(q), model.fk(q), atol=1e-12)
        q = rng.uniform(np.maximum(lo, -3), np.minimum(hi, 3))
        J = chain.jacobian(q)
        h = 1e-6
        for j in range(dof):
            dq = np.zeros(dof)
            dq[j] = h
            dT = (model.fk(q + dq) - model.fk(q - dq)) / (2 * h)
            assert np.allclose(J[:3, j], dT[:3, 3], atol=1e-8)


def test_base_axis_family_returns_one_representative():
    """p_t on l_y with a vertical plane normal / tool direction: theta_1 is free."""
    arm = Arm5()
    rng = np.random.default_rng(3)
    for y in (0.3, 0.4):
        p = np.array([0.0, y, 0.0])
        for kind in ("plane", "direction"):
            r = arm.ik(p, **{kind: np.array([0.0, 1.0, 0.0])})
            assert r.reach == "singular_base_axis" and "theta_1 is free" in r.reason
            assert 0 < len(r) < 32 and np.all(r.solutions[:, 0] == 0.0)
            assert len(set(r.labels)) == len(r)
            for q, lab in zip(r.solutions, r.labels):
                for dth in (0.0, *rng.uniform(-np.pi, np.pi, 3)):
                    T = arm.fk(q + [dth, 0, 0, 0, 0])
                    np.testing.assert_allclose(T[:3, 3], p, atol=1e-9)
                    if kind == "plane":
                        assert np.hypot(T[0, 0], T[2, 0]) < 1e-9
                    else:
                        sign = -1.0 if "/far" in lab else 1.0
                        np.testing.assert_allclose(T[:3, 2], [0, sign, 0], atol=1e-9)
        for d in (1e-6, 1e-4, 1e-3):  # near the axis: the normal, finite answer
            r = arm.ik(np.array([d, y, 0.0]), plane=np.array([0.0, 1.0, 0.0]))
            assert r.reach != "singular_base_axis" and 0 < len(r) < 32
