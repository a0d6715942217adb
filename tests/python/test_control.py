"""cgakin.control against independent truths: finite differences of projection after
forward kinematics, ViSP's point interaction matrix written as a formula, numpy's
linear algebra, an accurate ODE solver for the exact linearization (section 9), and
closed loops from several starts."""
import pickle

import numpy as np
import pytest
from hypothesis import assume, given, strategies as st
from hypothesis.extra.numpy import arrays
from scipy.integrate import solve_ivp

import cgakin
from cgakin import control as C
from cgakin.ik import PanTilt
from cgakin.kinematics import Chain
from cgakin.vision import Camera, StereoRenderer, Scene


def _head(scale=1.0, **kw):
    return C.StereoHead(PanTilt(0.30 * scale, 0.05 * scale), 0.12 * scale, **kw)


def _frame(pt, q):
    T = pt.fk(np.asarray(q, float)[:2])
    return T[:3, :3], T[:3, 3]


def _pixel(K, xc):
    return np.array([(K[0, 0] * xc[0] + K[0, 1] * xc[1]) / xc[2] + K[0, 2], K[1, 1] * xc[1] / xc[2] + K[1, 2]])


def _central(f, q, steps):
    q = np.asarray(q, float)
    cols = []
    for j, h in enumerate(steps):
        a, b = q.copy(), q.copy()
        a[j] += h
        b[j] -= h
        cols.append((f(a) - f(b)) / (2 * h))
    return np.stack(cols, axis=1)


def _look_at(centre, target, K):
    z = (target - centre) / np.linalg.norm(target - centre)
    x = np.cross(z, [0.3, 1.0, 0.2])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.stack([x, y, z])
    return Camera(K, R=R, t=-R @ centre)


K0 = np.array([[610.0, 0.7, 318.0], [0.0, 590.0, 242.0], [0.0, 0.0, 1.0]])


# ---------------------------------------------------------------- the head (9.1)

@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_head_rig_and_fixation_follow_the_pan_tilt(rng, scale):
    head = _head(scale)
    for _ in range(50):
        q = rng.uniform([-3, -1.5], [3, 1.5])
        R, o = _frame(head.pan_tilt, q)
        rig = head.rig(q)
        assert np.allclose(rig.left.center, o - 0.06 * scale * R[:, 0], atol=1e-12 * scale)
        assert np.allclose(rig.right.center, o + 0.06 * scale * R[:, 0], atol=1e-12 * scale)
        assert np.allclose(rig.T, [-0.12 * scale, 0, 0], atol=1e-12 * scale)
        d = rng.uniform(0.2, 3) * scale
        assert np.allclose(head.fixation_point(q, d), o + d * R[:, 2], atol=1e-12 * scale)
    # (128) in our frame: x_p = (d1 + d2) e2 + d3 e3, d1 = h
    assert np.allclose(head.fixation_point([0, 0], 0.8 * scale), [0, 0.35 * scale, 0.8 * scale], atol=1e-15 * scale)
    assert np.allclose(head.chain().fk([0.3, 0.2]), head.pan_tilt.fk([0.3, 0.2]), atol=1e-14 * scale)


def test_head_defaults():
    head = C.StereoHead()
    assert head.baseline == pytest.approx(0.12)
    assert head.camera.image_size == (640, 480)
    assert np.allclose(head.camera.K, [[600, 0, 319.5], [0, 600, 239.5], [0, 0, 1]])
    assert isinstance(head.pan_tilt, PanTilt)
    assert head.fixation_chain().dof == 3


def test_fixation_jacobian_matches_finite_differences(rng):
    head = _head()
    for _ in range(30):
        q = np.r_[rng.uniform([-3, -1.5], [3, 1.5]), rng.uniform(0.2, 3)]
        xp, J = head.fixation_jacobian(q)
        fd = _central(lambda p: head.fixation_point(p[:2], p[2]), q, [1e-6] * 3)
        assert np.abs(J - fd).max() < 1e-7 * np.abs(J).max()
        assert np.allclose(xp, head.fixation_point(q[:2], q[2]), atol=1e-15)


# ---------------------------------------------------------------- the visual Jacobian (7)

def test_camera_lines_are_wedges_of_the_planes():
    cam = _look_at(np.array([0.2, 0.1, -1.0]), np.zeros(3), K0)
    p1, p2, p3 = cam.planes()
    Lx, Ly = C.camera_lines(cam)
    assert cgakin.allclose(Lx, p1 ^ p3) and cgakin.allclose(Ly, p2 ^ p3)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_image_velocity_sign_of_108(rng, scale):
    for _ in range(30):
        look = rng.uniform(-0.2, 0.2, 3) * scale
        cam = _look_at(look + scale * np.array([0.3, 0.4, -1.5]), look, K0)
        x = look + rng.uniform(-0.1, 0.1, 3) * scale
        v = rng.uniform(-1, 1, 3) * scale
        X = cgakin.up(x)
        Xdot = cgakin.Multivector({"e1": v[0], "e2": v[1], "e3": v[2]}) + float(x @ v) * cgakin.einf
        h = 1e-5
        pix = lambda p: _pixel(cam.K, cam.R @ p + cam.t.ravel())
        fd = (pix(x + h * v) - pix(x - h * v)) / (2 * h)
        sd = C.image_velocity(cam, X, Xdot)
        assert np.linalg.norm(sd - fd) < 1e-7 * np.linalg.norm(fd)
        Lx, Ly = C.camera_lines(cam)
        m3 = (cam.planes()[2] | X).scalar()
        printed = np.array([((X | Lx) | Xdot).scalar(), ((X | Ly) | Xdot).scalar()]) / m3**2  # (108) as printed
        assert np.linalg.norm(printed + fd) < 1e-7 * np.linalg.norm(fd)


def test_head_visual_jacobian_matches_finite_differences(rng):
    head = _head()
    for _ in range(30):
        q = rng.uniform([-3, -1.4], [3, 1.4])
        x = head.fixation_point(q, rng.uniform(0.5, 2.0)) + rng.uniform(-0.2, 0.2, 3)
        J = head.visual_jacobian(q, x)
        assert J.shape == (4, 2)
        fd = _central(lambda p: np.r_[head.rig(p).left.project(x), head.rig(p).right.project(x)], q, [1e-6, 1e-6])
        assert np.abs(J - fd).max() < 1e-7 * np.abs(fd).max()


def _visp_L(x, y, Z):
    """ViSP's vpFeaturePoint interaction matrix (Chaumette & Hutchinson 2006)."""
    return np.array([[-1 / Z, 0, x / Z, x * y, -(1 + x * x), y],
                     [0, -1 / Z, y / Z, 1 + y * y, -x * y, -x]])


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_head_visual_jacobian_equals_interaction_matrix(rng, scale):
    cam = Camera(K0)
    head = _head(scale, camera=cam)
    h = 0.30 * scale
    for _ in range(50):
        q = rng.uniform([-3, -1.4], [3, 1.4])
        R, o = _frame(head.pan_tilt, q)
        x = o + R @ (np.array([rng.uniform(-.3, .3), rng.uniform(-.3, .3), rng.uniform(0.5, 2.0)]) * scale)
        J = head.visual_jacobian(q, x)
        a1, p1 = np.array([0.0, 1.0, 0.0]), np.zeros(3)
        a2, p2 = np.array([np.cos(q[0]), 0.0, -np.sin(q[0])]), np.array([0.0, h, 0.0])
        for k, sgn in enumerate([-0.5, 0.5]):
            c = o + sgn * 0.12 * scale * R[:, 0]
            xc = R.T @ (x - c)
            Vc = np.stack([np.r_[R.T @ np.cross(a1, c - p1), R.T @ a1], np.r_[R.T @ np.cross(a2, c - p2), R.T @ a2]], 1)
            ref = K0[:2, :2] @ _visp_L(xc[0] / xc[2], xc[1] / xc[2], xc[2]) @ Vc
            assert np.abs(J[2 * k:2 * k + 2] - ref).max() < 1e-12 * np.abs(ref).max()


def _arm():
    return Chain.from_dh([[0.0, np.pi / 2, 0.3, 0.0], [0.4, 0.0, 0.0, 0.0], [0.3, 0.0, 0.0, 0.0]])


def test_visual_jacobian_eye_to_hand(rng):
    arm = _arm()
    x_tip = np.array([0.05, 0.02, 0.1])
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, 3)
        T = arm.fk(q)
        xw = T[:3, :3] @ x_tip + T[:3, 3]
        cam = _look_at(xw + np.array([0.4, 0.5, -1.5]), xw, K0)
        J = C.visual_jacobian(cam, arm, q, x_tip, case="eye_to_hand")

        def pix(p):
            Tp = arm.fk(p)
            return _pixel(cam.K, cam.R @ (Tp[:3, :3] @ x_tip + Tp[:3, 3]) + cam.t.ravel())

        fd = _central(pix, q, [1e-6] * 3)
        assert np.abs(J - fd).max() < 1e-7 * np.abs(fd).max()
        # the moved lines give the same (the kernel on the current configuration)
        Jl = C.visual_jacobian(cam, lines=arm.lines(q), point=xw, case="eye_to_hand")
        assert np.allclose(Jl, J, rtol=0, atol=1e-12 * np.abs(J).max())
        # and the Multivector reference form of (113)
        Jr = C.visual_jacobian_lines(cam, arm.lines(q), xw, "eye_to_hand", True)
        assert np.allclose(Jr, J, rtol=0, atol=1e-12 * np.abs(J).max())


def test_visual_jacobian_eye_in_hand_and_stereo(rng):
    arm = _arm()
    rel = _look_at(np.array([0.0, 0.05, 0.0]), np.array([0.0, 0.05, 1.0]), K0)  # camera pose in the tip frame
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, 3)
        T = arm.fk(q)
        zc = T[:3, :3] @ rel.R[2]
        x = T[:3, :3] @ rel.center.ravel() + T[:3, 3] + rng.uniform(1.0, 2.0) * zc + rng.uniform(-.1, .1, 3)

        def pix(p):
            Tp = arm.fk(p)
            xt = Tp[:3, :3].T @ (x - Tp[:3, 3])
            return _pixel(rel.K, rel.R @ xt + rel.t.ravel())

        J = C.visual_jacobian(rel, arm, q, x, case="eye_in_hand")
        fd = _central(pix, q, [1e-6] * 3)
        assert np.abs(J - fd).max() < 1e-7 * np.abs(fd).max()
    # a StereoRig stacks both cameras: (4, dof)
    head = _head()
    rig = head.rig([0.1, 0.2])
    x = head.fixation_point([0.1, 0.2], 1.0)
    Js = C.visual_jacobian(rig, lines=head.chain().lines([0.1, 0.2]), point=x, case="eye_in_hand")
    assert np.allclose(Js, head.visual_jacobian([0.1, 0.2], x), rtol=0, atol=1e-10)
    with pytest.raises(ValueError):
        C.visual_jacobian(rig, lines=head.chain().lines([0.1, 0.2]), point=x, case="eye")


# ---------------------------------------------------------------- wedges (137-148)

def test_wedge_formulas_equal_numpy(rng):
    head = _head()
    for _ in range(200):
        q = np.r_[rng.uniform([-3, -1.4], [3, 1.4]), rng.uniform(0.3, 3)]
        _, J = head.fixation_jacobian(q)
        V = rng.normal(size=3)
        ref = np.linalg.solve(J, V)
        assert np.linalg.norm(C.wedge_solve3(J, V) - ref) < 1e-12 * np.linalg.norm(ref) * max(1, np.linalg.cond(J) / 100)
        J2 = J[:, :2]
        P = np.linalg.pinv(J2)
        assert np.abs(C.wedge_pinv2(J2) - P).max() < 1e-12 * np.abs(P).max() * max(1, np.linalg.cond(J2) ** 2 / 1e4)
        assert np.allclose(C.wedge_pinv2_apply(J2, V), P @ V, rtol=1e-12, atol=1e-12 * np.linalg.norm(P @ V))


def test_controller_step_equals_numpy(rng):
    head = _head()
    ctl = C.PanTiltController(head, gain=1.3, max_rate=1e9)
    n = 0
    for _ in range(200):
        q = np.r_[rng.uniform([-3, -1.4], [3, 1.4]), rng.uniform(0.5, 3)]
        target = head.fixation_point(q[:2], q[2]) + rng.uniform(-0.3, 0.3, 3)
        r = ctl.step(q, target, 1e-9)
        xp, J = head.fixation_jacobian(q)
        assert np.allclose(r.error, xp - target, atol=1e-15)
        if r.status != "tracking":
            continue
        n += 1
        ref = np.linalg.solve(J, -1.3 * (xp - target))
        assert np.linalg.norm(r.rates - ref) < 1e-12 * np.linalg.norm(ref)
        r2 = ctl.step(q[:2], target, 1e-9)  # the 2-DOF law: pseudo-inverse at the target's depth
        if r2.status == "tracking":
            _, Jd = head.fixation_jacobian(np.r_[q[:2], r2.depth])
            ref2 = np.linalg.pinv(Jd[:, :2]) @ (-1.3 * r2.error)
            assert r2.rates.shape == (2,)
            assert np.linalg.norm(r2.rates - ref2) < 1e-12 * np.linalg.norm(ref2)
    assert n > 150


# ---------------------------------------------------------------- closed loops

@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_exact_linearization_ode(rng, scale):
    """Constant target, perfect measurements, integrated by DOP853: e(t) = e(0) exp(-k t) to 1e-9."""
    head = _head(scale)
    k = 1.5
    ctl = C.PanTiltController(head, gain=k, max_rate=1e9)
    for _ in range(5):
        q0 = np.r_[rng.uniform([-1, -0.6], [1, 0.6]), rng.uniform(0.8, 2.0) * scale]
        target = head.fixation_point(q0[:2], q0[2]) + rng.uniform(-0.2, 0.2, 3) * scale
        e0 = head.fixation_point(q0[:2], q0[2]) - target

        def f(t, q):
            r = ctl.step(q, target, 1e-9)
            assert r.status == "tracking"
            return r.rates

        ts = np.linspace(0, 4, 41)
        sol = solve_ivp(f, (0, 4), q0, method="DOP853", t_eval=ts, rtol=1e-13, atol=1e-13 * scale)
        assert sol.success
        for t, q in zip(ts, sol.y.T):
            e = head.fixation_point(q[:2], q[2]) - target
            assert np.linalg.norm(e - e0 * np.exp(-k * t)) < 1e-9 * np.linalg.norm(e0), t


def test_euler_steps_within_the_stated_bound_and_converge(rng):
    """q_{n+1} = q_n + U_n dt.  Since J U = -k e and the second derivative of x'_p(q) along U is
    at most r (|u1| + |u2|)^2 + 2 (|u1| + |u2|) |u3| (a rotation's second derivative is the
    distance from its axis, r = |x'_p| + |p1| bounds both axes' distances; the depth is linear
    and rotated), each step obeys
        |e_{n+1} - (1 - k dt) e_n| <= dt^2 / 2 (r (|u1| + |u2|)^2 + 2 (|u1| + |u2|) |u3|),
    (plus 1e-14 m of rounding per step), so |e_n - (1 - k dt)^n e_0| <= sum_m (1 - k dt)^(n-1-m) B_m; and |e| < 1e-9 |e0| within
    2 ln(1e-9) / ln(1 - k dt) steps."""
    head = _head()
    k, dt = 2.0, 0.02
    ctl = C.PanTiltController(head, gain=k, max_rate=1e9)
    p1 = np.array([0.0, 0.30, 0.0])
    n_max = int(2 * np.ceil(np.log(1e-9) / np.log(1 - k * dt)))
    for _ in range(10):
        q = np.r_[rng.uniform([-1, -0.6], [1, 0.6]), rng.uniform(0.8, 2.0)]
        target = head.fixation_point(q[:2], q[2]) + rng.uniform(-0.25, 0.25, 3)
        e = head.fixation_point(q[:2], q[2]) - target
        e0, acc = e.copy(), 0.0
        for n in range(n_max):
            r = ctl.step(q, target, dt)
            assert r.status == "tracking"
            u = r.rates
            xp = head.fixation_point(q[:2], q[2])
            rr = np.linalg.norm(xp) + np.linalg.norm(p1) + np.linalg.norm(u) * dt * 2  # slack for the step's path
            B = 0.5 * dt**2 * (rr * (abs(u[0]) + abs(u[1])) ** 2 + 2 * (abs(u[0]) + abs(u[1])) * abs(u[2]))
            q = q + u * dt
            e_next = head.fixation_point(q[:2], q[2]) - target
            B += 1e-14  # rounding of x'_p (|x'_p| ~ 1 m)
            assert np.linalg.norm(e_next - (1 - k * dt) * e) <= B * (1 + 1e-9)
            acc = (1 - k * dt) * acc + B
            assert np.linalg.norm(e_next - (1 - k * dt) ** (n + 1) * e0) <= acc * (1 + 1e-9)
            e = e_next
            if np.linalg.norm(e) < 1e-9 * np.linalg.norm(e0):
                break
        assert np.linalg.norm(e) < 1e-9 * np.linalg.norm(e0)


def test_two_dof_loop_fixates(rng):
    """The 2-DOF law from 10 starts: the target on the optical axis within 1e-6 m in 600 steps."""
    head = _head()
    ctl = C.PanTiltController(head, gain=2.0)
    for _ in range(10):
        q = rng.uniform([-1, -0.6], [1, 0.6])
        target = head.fixation_point(q, rng.uniform(0.8, 2)) + rng.uniform(-0.25, 0.25, 3)
        for _ in range(600):
            r = ctl.step(q, target, 0.02)
            q = q + 0.02 * r.rates
            if np.linalg.norm(r.error) < 1e-6:
                break
        assert np.linalg.norm(r.error) < 1e-6


def test_ibvs_equals_numpy_and_converges(rng):
    head = _head()
    ib = C.IbvsController(head, gain=1.0, max_rate=1e9)
    q = np.array([0.1, 0.2])
    uvl, uvr, dl, dr = np.array([340.0, 250]), np.array([300.0, 252]), np.array([355.5, 239.5]), np.array([283.5, 239.5])
    r = ib.step(q, uvl, uvr, dl, dr, depth=[1.1, 1.2], dt=0.01)
    LJ = np.vstack([ib.feature_jacobian(q, 0, uvl, 1.1), ib.feature_jacobian(q, 1, uvr, 1.2)])
    ref = -np.linalg.pinv(LJ) @ np.r_[uvl - dl, uvr - dr]
    assert np.linalg.norm(r.rates - ref) < 1e-12 * np.linalg.norm(ref)
    assert r.error.shape == (4,) and r.status == "tracking"
    # one camera lost: the other's rows only; both lost: hold
    r1 = ib.step(q, None, uvr, dl, dr, depth=1.2, dt=0.01)
    assert r1.cameras == 1 and np.isnan(r1.error[:2]).all()
    assert np.allclose(r1.rates, -np.linalg.pinv(LJ[2:]) @ (uvr - dr), rtol=1e-12)
    r0 = ib.step(q, None, None, dl, dr, depth=1.0)
    assert r0.status == "no_target" and not r0 and np.all(r0.rates == 0)
    # closed loop on perfect projections from 10 starts: within 1 px in 300 steps of 0.02 s
    for _ in range(10):
        q = rng.uniform([-1, -0.5], [1, 0.5])
        x = head.fixation_point(q, rng.uniform(0.8, 2)) + rng.uniform(-0.15, 0.15, 3)
        for _ in range(300):
            rig = head.rig(q)
            Z = (rig.left.R @ x + rig.left.t.ravel())[2]
            r = ib.step(q, rig.left.project(x), rig.right.project(x), depth=Z, dt=0.02)
            if np.linalg.norm(r.error) < 1.0:
                break
            q = q + 0.02 * r.rates
        assert np.linalg.norm(r.error) < 1.0


# ---------------------------------------------------------------- bad input and edge cases

def test_lost_target_holds():
    ctl = C.PanTiltController(_head())
    r = ctl.step([0.1, 0.2, 1.0], None, 0.01)
    assert r.status == "no_target" and not r
    assert np.all(r.rates == 0) and r.rates.shape == (3,)
    assert np.isnan(r.error).all()
    assert ctl.step([0.1, 0.2], None, 0.01).rates.shape == (2,)


def test_bad_input_raises_value_error():
    ctl = C.PanTiltController(_head())
    with pytest.raises(ValueError, match="target"):
        ctl.step([0.1, 0.2, 1.0], [np.nan, 0, 1], 0.01)
    with pytest.raises(ValueError, match="q"):
        ctl.step([0.1, np.nan, 1.0], [0, 0.3, 1], 0.01)
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        ctl.step([0.1, 0.2, 1.0, 0.0], [0, 0.3, 1], 0.01)
    with pytest.raises(ValueError):
        ctl.step(np.zeros((3, 3)), [0, 0.3, 1], 0.01)
    with pytest.raises(ValueError, match="target"):
        ctl.step([0.1, 0.2, 1.0], [0, 0.3], 0.01)
    with pytest.raises(ValueError, match="dt"):
        ctl.step([0.1, 0.2, 1.0], [0, 0.3, 1], 0.0)
    with pytest.raises(ValueError):
        C.PanTiltController(_head(), gain=-1)
    with pytest.raises(ValueError):
        C.PanTiltController(_head(), max_rate=[1, 2, 3, 4])
    head = _head()
    with pytest.raises(ValueError):
        head.rig([0.1])
    with pytest.raises(ValueError):
        head.visual_jacobian([0.1, 0.2], [np.nan, 0, 1])
    ib = C.IbvsController(head)
    with pytest.raises(ValueError):
        ib.step([0, 0], [np.nan, 1], [300, 240])
    with pytest.raises(ValueError):
        ib.step([0, 0, 0], [300, 240], [300, 240])
    with pytest.raises(ValueError):
        ib.step([0, 0], [300, 240], [300, 240], depth=0.0)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_singular_configuration_is_damped_and_bounded(scale):
    """The target straight above the head with the fixation point near the pan axis: the
    damped solve acts (status singular), the rates are finite and within |V| / (2 lambda) (with the
    depth rate in units of the head's size)
    and the rate bound, at every step of a loop that drives the fixation point onto the axis."""
    head = _head(scale)
    ctl = C.PanTiltController(head, gain=2.0, max_rate=2.0)
    free = C.PanTiltController(head, gain=2.0, max_rate=1e9)
    lam_max = ctl.options["damping"]
    assert lam_max == pytest.approx(0.15 * 0.35 * scale)
    q = np.array([0.4, -1.2, 0.8 * scale])
    target = np.array([0.0, 1.5 * scale, 0.0])  # on the pan axis
    seen_singular = False
    for _ in range(400):
        r, u = ctl.step(q, target, 0.02), free.step(q, target, 0.02)
        assert np.all(np.isfinite(r.rates)) and np.all(np.isfinite(u.rates))
        assert np.all(np.abs(r.rates[:2]) <= 2.0 * (1 + 1e-12))
        if u.damping > 0:
            seen_singular = True
            assert u.status == "singular"
            V = 2.0 * np.linalg.norm(u.error)
            Us = u.rates / [1, 1, head.size]  # the solve on the depth column scaled by the head's size
            assert np.linalg.norm(Us) <= V / (2 * u.damping) * (1 + 1e-9)
        q = q + 0.02 * r.rates
    assert seen_singular
    assert np.linalg.norm(r.error) < 0.05 * scale  # it still gets close


def test_joint_limits_respected():
    head = C.StereoHead(PanTilt(0.3, 0.05, limits=([-0.5, -0.3], [0.5, 0.3])))
    ctl = C.PanTiltController(head, gain=5.0, max_rate=5.0)
    q = np.array([0.0, 0.0, 1.0])
    target = np.array([3.0, -2.0, 1.0])  # far beyond the pan and tilt limits
    for _ in range(200):
        r = ctl.step(q, target, 0.02)
        q = q + 0.02 * r.rates
        assert -0.5 - 1e-12 <= q[0] <= 0.5 + 1e-12 and -0.3 - 1e-12 <= q[1] <= 0.3 + 1e-12
    assert r.limited and r.status == "saturated"
    assert q[0] == pytest.approx(0.5) and q[1] == pytest.approx(0.3)


def test_objects_pickle():
    head = _head()
    h2 = pickle.loads(pickle.dumps(head))
    assert np.allclose(h2.visual_jacobian([0.1, 0.2], [0.1, 0.3, 1.0]), head.visual_jacobian([0.1, 0.2], [0.1, 0.3, 1.0]))
    ctl = C.PanTiltController(head, gain=1.1, max_rate=[1, 2], damping=0.03)
    c2 = pickle.loads(pickle.dumps(ctl))
    assert c2.options == ctl.options
    r1, r2 = ctl.step([0.1, 0.2, 1.0], [0.2, 0.3, 1.1], 0.01), c2.step([0.1, 0.2, 1.0], [0.2, 0.3, 1.1], 0.01)
    assert np.array_equal(r1.rates, r2.rates)
    ib = pickle.loads(pickle.dumps(C.IbvsController(head, gain=0.7)))
    assert ib.options["gain"] == 0.7


def test_fixation_loop_on_rendered_frames():
    head = _head()
    ctl = C.PanTiltController(head)
    # the paper's loop: no acquisition (the default would search while no ball is seen)
    loop = C.FixationLoop(ctl, n=4, min_mass=200.0, acquisition=C.Acquisition(head, acquire=False, search=False))
    q = np.array([0.1, 0.05, 1.0])
    rend = StereoRenderer(head.rig(q[:2]))
    scene = Scene()
    left, right, _ = rend.render(scene)
    for _ in range(4):
        r, track = loop.iterate(left, right, q, 0.02)
        assert r.status == "no_target" and not track["found"]
    ball = head.fixation_point(q[:2], 1.2) + np.array([0.08, -0.05, 0.0])
    scene.add_ball(ball, 0.04, (255, 255, 255))
    left, right, truth = rend.render(scene)
    r, track = loop.iterate(left, right, q, 0.02)
    assert track["found"]
    el = np.hypot(*(np.array(track["uv_left"]) - truth["uv_left"][-1]))
    er = np.hypot(*(np.array(track["uv_right"]) - truth["uv_right"][-1]))
    assert el < 1.0 and er < 1.0
    assert np.linalg.norm(track["target"] - ball) < 0.02 * (el + er) + 0.005
    assert np.array_equal(r.rates, ctl.step(q, track["target"], 0.02).rates)


def test_head_accepts_the_three_dof_state_and_desired_features(rng):
    head = _head()
    ib = C.IbvsController(head)
    for _ in range(10):
        q = np.r_[rng.uniform([-3, -1.4], [3, 1.4]), rng.uniform(0.3, 3)]
        assert np.array_equal(head.rig(q).left.P, head.rig(q[:2]).left.P)
        x = head.fixation_point(q)
        assert np.allclose(x, head.fixation_point(q[:2], q[2]))
        assert head.axis_depth(q, x) == pytest.approx(q[2], abs=1e-14)
        assert np.array_equal(head.visual_jacobian(q, x + 0.1), head.visual_jacobian(q[:2], x + 0.1))
        # the default s*: the fixation point's pixels in both cameras (projected by the vision layer)
        dl, dr = ib.desired_features(q[2])
        rig = head.rig(q)
        assert np.allclose(dl, rig.left.project(x), atol=1e-9) and np.allclose(dr, rig.right.project(x), atol=1e-9)
    with pytest.raises(ValueError):
        head.fixation_point([0.1, 0.2])  # no depth
    with pytest.raises(ValueError):
        head.rig([0.1, 0.2, 0.3, 0.4])


@given(arrays(np.float64, (3, 3), elements=st.floats(-1, 1)), arrays(np.float64, (3,), elements=st.floats(-1, 1)))
def test_wedge_solve_property(J, V):
    """Cramer's rule in wedges (137) against numpy on arbitrary matrices with condition < 1e3."""
    s = np.linalg.svd(J, compute_uv=False)
    assume(s[-1] > 1e-3 * s[0])
    ref = np.linalg.solve(J, V)
    assert np.linalg.norm(C.wedge_solve3(J, V) - ref) <= 1e-12 * max(np.linalg.norm(ref), 1e-300) * s[0] / s[-1]


def test_wedge_solve_singular_raises():
    with pytest.raises(ValueError, match="singular"):
        C.wedge_solve3(np.array([[1.0, 2, 3], [2, 4, 6], [0, 0, 1]]).T, [1, 2, 3])
    with pytest.raises(ValueError):
        C.wedge_pinv2(np.array([[1.0, 2], [2, 4], [3, 6]]))


# ---------------------------------------------------------------- targets far off the optical axis
# A target the head cannot fixate by the linearized law is a status with rates that act on
# it, never a silent "tracking" with zero pan and tilt rates.
HEAD = C.StereoHead()


@pytest.mark.parametrize("q", [np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0])], ids=["3-DOF", "2-DOF"])
def test_pan_tilt_target_behind_the_head_turns_towards_it(q):
    r = C.PanTiltController(HEAD).step(q, [0.0, 0.35, -1.0], 0.04)
    assert r.status == "turning"
    assert abs(r.off_axis - np.pi) < 1e-9  # straight behind: the angle to the optical axis
    assert abs(r.rates[0]) > 1.0  # the pan turns (at its rate bound), it does not wait
    assert np.isfinite(r.rates).all()


@pytest.mark.parametrize("q", [np.array([0.3, -0.2, 1.0]), np.array([0.3, -0.2])], ids=["3-DOF", "2-DOF"])
def test_pan_tilt_target_at_the_cameras_centre_has_no_direction(q):
    centre = HEAD.fixation_point(q[:2], 0.0)  # depth 0: the cameras' centre
    r = C.PanTiltController(HEAD).step(q, centre, 0.04)
    assert r.status == "no_direction" and np.array_equal(r.rates, np.zeros_like(r.rates))
    # within d2 of the tilt centre no optical axis passes through the target
    r = C.PanTiltController(HEAD).step(q, [0.0, HEAD.pan_tilt.h, 0.01], 0.04)
    assert r.status == "no_direction" and np.array_equal(r.rates, np.zeros_like(r.rates))
