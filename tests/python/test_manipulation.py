"""cgakin.manipulation: grasping by circles (155-172) and the tasks of section 8.

Truths: the circumcentre of three points and the circumsphere of four by numpy linear
solves; plane normals and the intersection line of two planes by cross products and a
solve; rotations by Rodrigues' formula; forward kinematics of every waypoint's joints.
Metres and millimetres (the arm's lengths scaled by 1000).
"""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from cgakin import Arm5, down, einf, up
from cgakin import manipulation as mp

SCALES = [1.0, 1000.0]
E2 = np.array([0.0, 1.0, 0.0])


def tol_len(s):
    """Rounding of the conformal form grows with the squared coordinates (the einf parts
    carry 1/2 x^2): lengths to about eps s^3 (as in the C++ tests)."""
    return 1e-10 * s + 3e-14 * s**3


def tol_dir(s):
    return 1e-10 + 1e-15 * s**2


def arm_at(s):
    return Arm5(0.125 * s, 0.10 * s, 0.20 * s, 0.15 * s, 0.08 * s)


def rodrigues(k, th):
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def circumcentre(a, b, c):
    n = np.cross(b - a, c - a)
    A = np.array([b - a, c - a, n])
    rhs = np.array([(b @ b - a @ a) / 2, (c @ c - a @ a) / 2, n @ a])
    return np.linalg.solve(A, rhs)


def unit(v):
    return v / np.linalg.norm(v)


# ---------------------------------------------------------------- circles (155-161)
@pytest.mark.parametrize("s", SCALES)
def test_grasping_circle_is_circumcircle_halfway_up(s, rng):
    for _ in range(100):
        x1, x2, x3 = rng.uniform(-s, s, (3, 3))
        n = np.cross(x2 - x1, x3 - x1)
        if np.linalg.norm(n) < 1e-2 * s * s:
            continue
        n = unit(n)
        h = rng.choice([-1, 1]) * rng.uniform(0.05, 1.0) * s
        x4 = x1 + rng.uniform(-s, s, 3)
        x4 = x4 - ((x4 - x1) @ n) * n + h * n
        g = mp.grasping_circle(x1, x2, x3, x4)
        cc = circumcentre(x1, x2, x3)
        tol = tol_len(s)
        np.testing.assert_allclose(g.base.center, cc, atol=tol)
        assert g.base.radius == pytest.approx(np.linalg.norm(x1 - cc), abs=tol)
        np.testing.assert_allclose(g.target.center, cc + h / 2 * n, atol=tol)   # halfway up to x4
        assert g.target.normal @ (x4 - cc) < 0                                 # axis towards the base
        assert abs(g.target.normal @ n) == pytest.approx(1.0, abs=1e-9)
        assert g.height == pytest.approx(abs(h), abs=tol)


def test_eq157_as_printed_moves_away_from_x4():
    X = np.array([[0.3, 0, 0], [0, 0, 0.3], [-0.2, 0, -0.1], [0.1, 0.2, 0.05]])
    g = mp.grasping_circle(X)
    h = (g.pi_b | up(X[3])).scalar()
    printed = 1 + 0.25 * h * (g.pi_b * einf)
    moved = mp.circle_frame(printed * g.z_b * ~printed)
    cc = circumcentre(*X[:3])
    assert moved.center[1] == pytest.approx(cc[1] - 0.1, abs=1e-12)    # away from x4 (y = 0.2)
    assert g.target.center[1] == pytest.approx(cc[1] + 0.1, abs=1e-12)


@pytest.mark.parametrize("s", SCALES)
def test_gripper_circle_through_tracked_points(s, rng):
    for _ in range(100):
        p = rng.uniform(-s, s, 3)
        a, b = p + rng.uniform(-0.1 * s, 0.1 * s, (2, 3))
        n = np.cross(a - p, b - p)
        if np.linalg.norm(n) < 1e-4 * s * s:
            continue
        rho = rng.uniform(0.01, 0.1) * s
        g = mp.gripper_circle(p, a, b, rho)
        np.testing.assert_allclose(g.frame.center, p, atol=tol_len(s))
        assert g.frame.radius == pytest.approx(rho, abs=tol_len(s))
        np.testing.assert_allclose(g.frame.normal, unit(n), atol=tol_dir(s) * 100)
        assert (g.S_h ^ g.pi_h_opns).norm() < 1e-12 * s**4     # (160) as printed: zero


@given(st.floats(-2, 2), st.floats(-2, 2), st.floats(-2, 2), st.floats(0.01, 1.0))
def test_circle_frame_reads_oriented_circle(x, y, z, r):
    c, n = np.array([x, y, z]), unit(np.array([x - 0.3, 1.0, z + 0.2]))
    f = mp.circle_frame(mp.oriented_circle(c, n, r))
    np.testing.assert_allclose(f.center, c, atol=1e-11)
    np.testing.assert_allclose(f.normal, n, atol=1e-11)
    assert f.radius == pytest.approx(r, abs=1e-11)
    assert mp.circle_frame(-1.0 * mp.oriented_circle(c, n, r)).normal @ n == pytest.approx(-1.0)


# ---------------------------------------------------------------- error motor (162-169)
@pytest.mark.parametrize("s", SCALES)
def test_error_motor_against_rodrigues(s, rng):
    for _ in range(100):
        ch, ct = rng.uniform(-s, s, (2, 3))
        nh, nt = unit(rng.normal(size=3)), unit(rng.normal(size=3))
        zh, zt = mp.oriented_circle(ch, nh, 0.05 * s), mp.oriented_circle(ct, nt, 0.07 * s)
        e = mp.error_motor(zh, zt)
        assert e.axes == "general"
        assert e.angle == pytest.approx(np.arccos(np.clip(nh @ nt, -1, 1)), abs=1e-7 + tol_dir(s))
        assert e.distance == pytest.approx(np.linalg.norm(ct - ch), abs=tol_len(s))
        R = rodrigues(e.rotation_direction, e.angle)
        np.testing.assert_allclose(R @ nh, nt, atol=tol_dir(s))     # +theta about l_r: n_h -> n_t
        x = rng.uniform(-s, s, 3)
        np.testing.assert_allclose(down(e.motor >> up(x)), R @ (x - ch) + ct, atol=tol_len(s))
        k = mp.error_motor_construction(zh, zt)
        assert k.d == pytest.approx(np.linalg.norm(ct - ch), rel=1e-9)   # (164) d = |l_T*|
        assert k.cos_theta == pytest.approx(nh @ nt, abs=1e-9)             # (169)


def test_error_motor_degenerate_axes():
    ch, ct, n = np.array([0.1, 0.2, 0.3]), np.array([0.3, -0.1, 0.2]), np.array([0, -1.0, 0])
    e = mp.error_motor(mp.oriented_circle(ch, n, 0.03), mp.oriented_circle(ct, n, 0.05))
    assert e.axes == "parallel" and e.angle == 0.0
    np.testing.assert_allclose(down(e.motor >> up([0.5, 0.5, 0.5])), [0.5, 0.5, 0.5] + ct - ch, atol=1e-14)
    assert mp.error_motor_construction(mp.oriented_circle(ch, n, 0.03), mp.oriented_circle(ct, n, 0.05)).pi_th_opns.norm() < 1e-15
    e = mp.error_motor(mp.oriented_circle(ch, n, 0.03), mp.oriented_circle(ct, -n, 0.05))
    assert e.axes == "antiparallel" and e.angle == pytest.approx(np.pi)
    np.testing.assert_allclose(rodrigues(e.rotation_direction, e.angle) @ n, -n, atol=1e-12)
    e = mp.error_motor(mp.oriented_circle(ch, n, 0.03), mp.oriented_circle(ch, n, 0.03))
    assert e.centers_coincide and e.axes == "parallel"
    with pytest.raises(ValueError, match="circle"):
        mp.error_motor(mp.oriented_circle(ch, n, 0.03), up(ch))


# ---------------------------------------------------------------- grasp loop (170-172)
def box_target(s, c):
    c, r = np.asarray(c) * s, 0.03 * s
    return mp.grasping_circle(c + [r, 0, 0], c + [0, 0, r], c + [-r, 0, 0], c + np.array([0.01, 0.06, 0.0]) * s)


@pytest.mark.parametrize("s", SCALES)
def test_grasp_loop_converges_from_random_starts(s, rng):
    # N = 20 starts, fixed seed; bound 60 steps (39 without shortened steps, see
    # GraspController); never diverges; joint jumps above max_joint_step are flagged.
    arm = arm_at(s)
    ctl = mp.GraspController(arm)
    L = arm.d1 + arm.d2 + arm.d3
    for _ in range(20):
        g = box_target(s, [rng.uniform(0.18, 0.28), rng.uniform(-0.08, 0.02), rng.uniform(-0.1, 0.1)])
        q0 = np.array([rng.uniform(-1, 1), rng.uniform(-0.2, 0.8), rng.uniform(0.3, 1.8), rng.uniform(-1, 1), rng.uniform(-1, 1)])
        run = ctl.run(g.z_t, q0, 0.03 * s)
        assert run.status == "converged"
        assert len(run.steps) - 1 <= 60
        qs = np.array([q0] + [st_.q for st_ in run.steps])
        jumps = np.abs(np.diff(qs, axis=0)).max(axis=1)
        assert all(st_.reconfiguration for st_, j in zip(run.steps, jumps) if j > 0.5)
        assert np.all(np.diff(run.distances) <= 1e-12 * s) and np.all(np.diff(run.angles) <= 1e-12)
        T = arm.fk(run.q)     # independent of the controller: the tool reaches the circle
        assert np.linalg.norm(T[:3, 3] - g.target.center) <= 1.0001e-6 * L
        assert np.linalg.norm(T[:3, 2] - g.target.normal) <= 1.0001e-6


def test_grasp_step_increments_and_gains():
    arm = Arm5()
    ctl = mp.GraspController(arm, rotation_gain=0.3, max_rotation_step=0.1)
    q0 = np.array([0.3, 0.2, 0.9, 0.1, 0.6])
    z_h, f = ctl.gripper_circle_at(q0, 0.03)
    np.testing.assert_allclose(f.center, arm.fk(q0)[:3, 3], atol=1e-12)
    np.testing.assert_allclose(f.normal, arm.fk(q0)[:3, 2], atol=1e-12)
    g = box_target(1.0, [0.24, -0.05, 0.05])
    st_ = ctl.step(z_h, g.z_t, q0)
    assert st_.status == "moving"
    assert st_.delta_theta == pytest.approx(min(0.3 * st_.error.angle, 0.1) / 2**st_.halvings)
    np.testing.assert_allclose(st_.next.normal, rodrigues(st_.error.rotation_direction, st_.delta_theta) @ st_.error.axis_h, atol=1e-12)
    np.testing.assert_allclose(arm.fk(st_.q)[:3, 3], st_.next.center, atol=1e-9)
    with pytest.raises(ValueError, match="gains"):
        mp.GraspController(arm, rotation_gain=2.0)
    with pytest.raises(ValueError, match="unknown gain"):
        mp.GraspController(arm, gain=0.5)
    with pytest.raises(ValueError, match=r"\(5,\)"):
        ctl.step(z_h, g.z_t, np.zeros(4))


# ---------------------------------------------------------------- tasks (section 8)
@pytest.mark.parametrize("s", SCALES)
def test_weld_path_on_true_line_and_fk_hits(s, rng):
    arm = arm_at(s)
    q0 = [0.0, 0.3, 1.0, 0.0, 0.8]
    for _ in range(10):
        na = unit(np.array([0.3 * rng.uniform(-1, 1), 1.0, 0.3 * rng.uniform(-1, 1)]))
        nb = unit(np.array([1.0, 0.3 * rng.uniform(-1, 1), 0.3 * rng.uniform(-1, 1)]))
        x0 = np.array([0.25, rng.uniform(-0.02, 0.02), 0.0]) * s

        def on_plane(n):
            e = unit(np.cross(n, [0.3, 0.1, 1.0]))
            f = np.cross(n, e)
            return np.array([x0 + 0.1 * s * e, x0 - 0.07 * s * e + 0.05 * s * f, x0 + 0.03 * s * e - 0.12 * s * f])

        A, B = on_plane(na), on_plane(nb)
        ua, ub = unit(np.cross(A[1] - A[0], A[2] - A[0])), unit(np.cross(B[1] - B[0], B[2] - B[0]))
        u = unit(np.cross(ua, ub))
        x_true = np.linalg.solve(np.array([ua, ub, u]), [ua @ A[0], ub @ B[0], 0.0])
        gamma = 0.03 * s
        w = mp.weld_path(arm, A, B, gamma, x0 - [0, 0, 0.12 * s], x0 + [0, 0, 0.12 * s], q0, steps=12)
        assert w.status in ("ok", "partly_unreachable")
        assert len(w.path) == 13
        off = w.path.p_t - gamma * E2 - x_true          # p_t lies on l' = l + gamma e2
        assert np.abs(np.cross(off, u)).max() < 1e-12 * s + 1e-17 * s**3
        np.testing.assert_allclose(w.path.p_2, w.path.p_t + arm.d3 * E2, atol=1e-12 * s)
        ok = w.path.reachable
        assert ok.sum() >= 10
        for q, p, p2 in zip(w.path.q[ok], w.path.p_t[ok], w.path.p_2[ok]):
            T = arm.fk(q)
            assert np.linalg.norm(T[:3, 3] - p) < 1e-9 * s
            assert np.linalg.norm(T[:3, 2] - unit(p - p2)) < 1e-9
        assert np.all(np.isnan(w.path.q[~ok]))


def test_weld_degenerate_and_unreachable():
    arm = Arm5()
    q0 = [0.0, 0.3, 1.0, 0.0, 0.8]
    table = [[0, 0, 0], [1, 0, 0], [0, 0, 1]]
    wall = [[0.25, 0, 0], [0.25, 1, 0], [0.25, 0, 1]]
    assert mp.weld_path(arm, table, [[0, 0.1, 0], [1, 0.1, 0], [0, 0.1, 1]], 0.03, [0, 0, 0], [0, 0, 1], q0).status == "parallel_planes"
    assert mp.weld_path(arm, table, [[0, 0, 0], [1, 0, 0], [2, 0, 0]], 0.03, [0, 0, 0], [0, 0, 1], q0).status == "collinear_points"
    w = mp.weld_path(arm, table, wall, 0.03, [0.25, 0, -0.6], [0.25, 0, 0.6], q0, steps=24)
    assert w.status == "partly_unreachable"
    first, last = w.path.unreachable_stretches[0], w.path.unreachable_stretches[-1]
    assert first[0] == 0 and last[1] == 24
    covered = np.zeros(25, bool)
    for a, b in w.path.unreachable_stretches:
        covered[a:b + 1] = True
    np.testing.assert_array_equal(covered, ~w.path.reachable)
    with pytest.raises(ValueError, match=r"\(3,3\)"):
        mp.weld_path(arm, table[:2], wall, 0.03, [0, 0, 0], [0, 0, 1], q0)


@pytest.mark.parametrize("s", SCALES)
def test_sphere_path_keeps_the_set_distance(s, rng):
    arm = arm_at(s)
    c0, rho0 = np.array([0.22, 0.03, 0.0]) * s, 0.05 * s
    X = c0 + rho0 * np.array([unit(v) for v in rng.normal(size=(4, 3))])
    A = 2 * (X[1:] - X[0])
    c = np.linalg.solve(A, (X[1:] ** 2).sum(1) - X[0] @ X[0])   # circumsphere by a linear solve
    rho = np.linalg.norm(X[0] - c)
    gamma = 0.02 * s
    angles = np.array([[2 * np.pi * k / 12, 0.6] for k in range(13)] + [[0.0, 0.0]])
    t = mp.sphere_path(arm, X, gamma, angles, [0.0, 0.3, 1.0, 0.0, 0.8])
    assert t.status in ("ok", "partly_unreachable")
    np.testing.assert_allclose(t.center, c, atol=1e-9 * s)
    np.testing.assert_allclose(np.linalg.norm(t.path.p_t - c, axis=1) - rho, gamma, atol=1e-9 * s)
    np.testing.assert_allclose(np.linalg.norm(t.path.p_2 - c, axis=1) - rho, gamma + arm.d3, atol=1e-9 * s)
    ok = t.path.reachable
    assert ok.sum() >= 8
    for q, p in zip(t.path.q[ok], t.path.p_t[ok]):
        assert np.linalg.norm(arm.fk(q)[:3, 3] - p) < 1e-9 * s


def test_sphere_degenerate_and_shapes():
    arm = Arm5()
    t = mp.sphere_path(arm, [[0, 0, 0], [1, 0, 0], [0, 0, 1], [1, 0, 1]], 0.02, [[0, 0]], np.zeros(5))
    assert t.status == "coplanar_points" and len(t.path) == 0
    with pytest.raises(ValueError, match=r"\(N,2\)"):
        mp.sphere_path(arm, np.eye(4)[:, :3], 0.02, [0, 0], np.zeros(5))
    with pytest.raises(ValueError, match=r"\(4,3\)"):
        mp.sphere_path(arm, np.eye(3), 0.02, [[0, 0]], np.zeros(5))
    with pytest.raises(ValueError, match="NaN"):
        mp.sphere_path(arm, [[np.nan, 0, 0], [1, 0, 0], [0, 0, 1], [1, 1, 1]], 0.02, [[0, 0]], np.zeros(5))


@pytest.mark.parametrize("s", SCALES)
def test_touch_point(s):
    arm = arm_at(s)
    q0 = np.array([0.1, 0.2, 0.5, 0.0, 0.3])
    p = np.array([0.25, 0.1, 0.05]) * s
    t = mp.touch_point(arm, p, q0, steps=10)
    assert t.reach == arm.reachability(p)[0]
    assert t.chosen >= 0
    for q in t.solutions:
        assert np.linalg.norm(arm.fk(q)[:3, 3] - p) < 1e-9 * s          # every branch reaches p_t
    d = np.linalg.norm(t.solutions - q0, axis=1)
    assert d[t.chosen] == d[t.within_limits].min()                      # the nearest within limits
    np.testing.assert_allclose(t.path.q[0], q0)
    np.testing.assert_allclose(t.path.q[-1], t.q_goal)
    np.testing.assert_allclose(t.path.p_t[-1], p, atol=1e-9 * s)
    far = mp.touch_point(arm, np.array([0.8, 0.2, 0.0]) * s, q0)
    assert far.reach == "unreachable" and far.chosen == -1 and len(far.path) == 0
    with pytest.raises(ValueError, match=r"\(3,\)"):
        mp.touch_point(arm, [0.1, 0.2], q0)


def test_touch_a_triangulated_point():
    # Two cameras looking down -z at the arm's workspace; a point projected into both and
    # triangulated back (in a rig frame shifted from the arm's) is the target to touch.
    from cgakin import vision

    K = np.array([[500.0, 0, 320], [0, 500.0, 240], [0, 0, 1]])
    R = np.diag([1.0, -1.0, -1.0])                   # camera x = x, y = -y, z = -z of the world

    def cam(c):
        return vision.Camera(K, None, R, -R @ np.asarray(c, float))

    rig = vision.StereoRig(cam([0.2, 0.15, 0.7]), cam([0.28, 0.15, 0.7]))
    p_arm = np.array([[0.25, 0.1, 0.05], [0.2, 0.05, -0.05]])
    shift = np.eye(4)
    shift[:3, 3] = [0.01, -0.02, 0.03]                 # rig frame -> arm frame
    p_rig = p_arm - shift[:3, 3]
    uvl, uvr = rig.left.project(p_rig), rig.right.project(p_rig)
    X, gap, status = mp.triangulate_targets(rig, uvl, uvr, rig_to_arm=shift)
    np.testing.assert_array_equal(status, 0)
    np.testing.assert_allclose(X, p_arm, atol=1e-9)
    arm = Arm5()
    t = mp.touch_point(arm, X[0], np.zeros(5))
    assert t.chosen >= 0
    assert np.linalg.norm(arm.fk(t.q_goal)[:3, 3] - p_arm[0]) < 1e-8
    with pytest.raises(ValueError, match=r"\(4,4\)"):
        mp.triangulate_targets(rig, uvl, uvr, rig_to_arm=np.eye(3))
