"""Kinematics layer: Chain from URDF / DH / lines, fk, jacobian, batch, IK.

Independent truths: Pinocchio (``pin``) on example-robot-data's UR5 and Panda,
central finite differences of fk, a hand-derived two-link arm, and fk of the
IK's own answer.
"""
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from cgakin import Multivector, e1, e2, e3, einf, up
from cgakin.kinematics import Chain

DATA = Path(__file__).resolve().parents[1] / "data"


def _erd_path(rel):
    try:
        import example_robot_data as erd  # noqa: F401

        root = Path(erd.getModelPath(rel.split("/")[-1]))
        cand = root / rel
        if cand.exists():
            return cand
    except Exception:
        pass
    for p in sys.path:
        cand = Path(p) / "cmeel.prefix/share/example-robot-data/robots" / rel
        if cand.exists():
            return cand
    return None


ROBOTS = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "ee_link"),
    "panda": ("panda_description/urdf/panda.urdf", "panda_hand_tcp"),
}


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def robot(request):
    import pinocchio as pin  # the oracle: a missing oracle fails the test, never skips it
    rel, tip = ROBOTS[request.param]
    path = _erd_path(rel)
    assert path is not None, f"example-robot-data's {rel} not found (pip install example-robot-data)"
    chain = Chain.from_urdf(str(path), tip=tip)
    model = pin.buildModelFromUrdf(str(path))
    return request.param, chain, model, pin


def _pin_q(chain, model, pin, q):
    qp = pin.neutral(model)
    for j, name in enumerate(chain.joint_names):
        jm = model.joints[model.getJointId(name)]
        assert jm.nq == 1, name
        qp[jm.idx_q] = q[j]
    return qp


def _random_q(chain, rng, n):
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    return rng.uniform(lo, hi, size=(n, chain.dof))


def test_fk_and_frame_jacobian_match_pinocchio(robot, rng):
    name, chain, model, pin = robot
    assert chain.dof == {"ur5": 6, "panda": 7}[name]
    data = model.createData()
    fid = model.getFrameId(chain.tip)
    idx_v = [model.joints[model.getJointId(n)].idx_v for n in chain.joint_names]
    Q = _random_q(chain, rng, 1000)
    T_batch, J_batch = chain.fk_batch(Q), chain.jacobian_batch(Q)
    assert T_batch.shape == (1000, 4, 4) and J_batch.shape == (1000, 6, chain.dof)
    for i, q in enumerate(Q):
        qp = _pin_q(chain, model, pin, q)
        pin.framesForwardKinematics(model, data, qp)
        T_ref = data.oMf[fid].homogeneous
        J_ref = pin.computeFrameJacobian(model, data, qp, fid, pin.LOCAL_WORLD_ALIGNED)[:, idx_v]
        np.testing.assert_allclose(chain.fk(q), T_ref, rtol=0, atol=1e-10)
        np.testing.assert_allclose(chain.jacobian(q), J_ref, rtol=0, atol=1e-10)
        np.testing.assert_allclose(T_batch[i], T_ref, rtol=0, atol=1e-10)
        np.testing.assert_allclose(J_batch[i], J_ref, rtol=0, atol=1e-10)


def test_joint_poses_match_pinocchio(robot, rng):
    _, chain, model, pin = robot
    data = model.createData()
    jids = [model.getJointId(n) for n in chain.joint_names]
    for q in _random_q(chain, rng, 50):
        pin.forwardKinematics(model, data, _pin_q(chain, model, pin, q))
        poses = chain.joint_poses(q)
        for k, jid in enumerate(jids):
            np.testing.assert_allclose(poses[k], data.oMi[jid].homogeneous, atol=1e-10)


def test_large_batch_uses_threads_and_matches_single(rng):
    chain = Chain.from_urdf(str(DATA / "tree_rpr.urdf"))
    Q = _random_q(chain, rng, 5000)  # above the two-thread threshold
    T, J = chain.fk_batch(Q), chain.jacobian_batch(Q)
    for i in (0, 1, 2499, 2500, 4999):
        # The batch calls run SIMD across configurations: equal up to rounding.
        np.testing.assert_allclose(T[i], chain.fk(Q[i]), rtol=0, atol=1e-13)
        np.testing.assert_allclose(J[i], chain.jacobian(Q[i]), rtol=0, atol=1e-13)
    np.testing.assert_array_equal(chain.fk(Q), T)  # batch in, batch out


def _fd_jacobian(chain, q, h=1e-5):
    J = np.zeros((6, chain.dof))
    T0 = chain.fk(q)
    for j in range(chain.dof):
        dq = np.zeros(chain.dof)
        dq[j] = h
        Tp, Tm = chain.fk(q + dq), chain.fk(q - dq)
        J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T0[:3, :3].T
        J[3:, j] = W[2, 1], W[0, 2], W[1, 0]
    return J


@pytest.mark.parametrize("urdf", ["tree_rpr.urdf", "six_r.urdf"])
def test_jacobian_matches_finite_differences(urdf, rng):
    chain = Chain.from_urdf(str(DATA / urdf))
    for q in _random_q(chain, rng, 50):
        np.testing.assert_allclose(chain.jacobian(q), _fd_jacobian(chain, q), atol=1e-7)


def test_point_jacobian_is_eq72_and_matches_fd(rng):
    chain = Chain.from_urdf(str(DATA / "tree_rpr.urdf"))
    assert "prismatic" in chain.joint_types
    for q in _random_q(chain, rng, 20):
        x_tip = rng.uniform(-0.3, 0.3, 3)
        Jp = chain.point_jacobian(q, x_tip)
        # eq (72): column j is the Euclidean part of x' . L'_j (left contraction).
        T = chain.fk(q)
        x = T[:3, :3] @ x_tip + T[:3, 3]
        X = up(x)
        for j, L in enumerate(chain.lines(q)):
            v = X | L
            np.testing.assert_allclose(Jp[:, j], [v["e1"], v["e2"], v["e3"]], atol=1e-12)
        # and it is the derivative of the carried point
        h = 1e-6
        for j in range(chain.dof):
            dq = np.zeros(chain.dof)
            dq[j] = h
            xp = chain.fk(q + dq) @ np.r_[x_tip, 1]
            xm = chain.fk(q - dq) @ np.r_[x_tip, 1]
            np.testing.assert_allclose(Jp[:, j], (xp[:3] - xm[:3]) / (2 * h), atol=1e-7)


def test_two_link_arm_dh_closed_form_and_urdf(rng):
    l1, l2 = 0.7, 0.4
    std = Chain.from_dh([[l1, 0, 0, 0], [l2, 0, 0, 0]], convention="standard")
    urdf = Chain.from_urdf(str(DATA / "two_link.urdf"))
    mod = Chain.from_dh([[0, 0, 0, 0], [l1, 0, 0, 0]], convention="modified")
    for q1, q2 in rng.uniform(-3, 3, (100, 2)):
        a = q1 + q2
        want = np.array([[np.cos(a), -np.sin(a), 0, l1 * np.cos(q1) + l2 * np.cos(a)],
                         [np.sin(a), np.cos(a), 0, l1 * np.sin(q1) + l2 * np.sin(a)],
                         [0, 0, 1, 0], [0, 0, 0, 1]])
        np.testing.assert_allclose(std.fk([q1, q2]), want, atol=1e-13)
        np.testing.assert_allclose(urdf.fk([q1, q2]), want, atol=1e-13)
        np.testing.assert_allclose(mod.fk([q1, q2])[:2, 3], [l1 * np.cos(q1), l1 * np.sin(q1)], atol=1e-13)
        # hand-derived planar Jacobian: v = [-y, x] per joint about z
        J = std.jacobian([q1, q2])
        np.testing.assert_allclose(J[:2, 0], [-(l1 * np.sin(q1) + l2 * np.sin(a)), l1 * np.cos(q1) + l2 * np.cos(a)], atol=1e-13)
        np.testing.assert_allclose(J[:2, 1], [-l2 * np.sin(a), l2 * np.cos(a)], atol=1e-13)
        np.testing.assert_allclose(J[3:, :], [[0, 0], [0, 0], [1, 1]], atol=1e-15)


def test_dh_of_ur5_matches_its_urdf(rng):
    """UR5's published standard DH table against example-robot-data's URDF:
    same tip position, and the same orientation up to the fixed ee_link offset."""
    path = _erd_path(ROBOTS["ur5"][0])
    assert path is not None, "example-robot-data's UR5 not found (pip install example-robot-data)"
    d1, a2, a3, d4, d5, d6 = 0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823
    h = np.pi / 2
    dh = Chain.from_dh([[0, h, d1, 0], [a2, 0, 0, 0], [a3, 0, 0, 0], [0, h, d4, 0], [0, -h, d5, 0], [0, 0, d6, 0]])
    urdf = Chain.from_urdf(str(path), tip="ee_link")
    # The URDF's base frame is DH's frame 0 turned by pi about z (same joint zeros).
    Q = rng.uniform(-3, 3, (100, 6))
    offset = np.zeros(6)
    Rz = np.diag([-1.0, -1.0, 1.0])
    fixed = None
    for q in Q:
        Tu, Td = urdf.fk(q + offset), dh.fk(q)
        np.testing.assert_allclose(Rz @ Tu[:3, 3], Td[:3, 3], atol=1e-9)
        F = np.linalg.inv(np.block([[Rz, np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]]) @ Tu) @ Td
        if fixed is None:
            fixed = F
        np.testing.assert_allclose(F, fixed, atol=1e-9)  # a constant tool offset


def test_from_lines_revolute_and_prismatic(rng):
    # z-axis through (1,0,0), then a prismatic joint along e1 (eq 127: L = e1 einf).
    chain = Chain.from_lines([np.r_[1, 0, 0, 0, 0, 1], e1 * einf], joint_types="RP")
    assert chain.joint_types == ["revolute", "prismatic"]
    for q1, q2 in rng.uniform(-2, 2, (20, 2)):
        T = chain.fk([q1, q2])
        # point at origin: rotate about the axis through (1,0,0) by q1, after translating by q2 e1
        p = np.array([q2 - 1, 0, 0])
        c, s = np.cos(q1), np.sin(q1)
        want = np.array([c * p[0] - s * p[1] + 1, s * p[0] + c * p[1], 0])
        np.testing.assert_allclose(T[:3, 3], want, atol=1e-13)
    # a Multivector line gives the same chain as (point, direction)
    line = Chain.from_lines([np.r_[1, 0, 0, 0, 0, 1]]).home_lines[0]
    np.testing.assert_allclose(Chain.from_lines([line]).fk([0.3]), Chain.from_lines([np.r_[1, 0, 0, 0, 0, 1]]).fk([0.3]))


def test_transform_entities_follow_the_chain(rng):
    chain = Chain.from_urdf(str(DATA / "tree_rpr.urdf"))
    q = _random_q(chain, rng, 1)[0]
    T = chain.fk(q)
    x = np.array([0.1, -0.2, 0.3])
    img = chain.transform(q, up(x))
    xs = T[:3, :3] @ x + T[:3, 3]
    assert img.isclose(up(xs), rtol=1e-9, atol=1e-12)
    plane = e3 + 0.5 * einf  # IPNS plane z = -0.5 ... any vector entity
    moved = chain.transform(q, plane)
    M = chain.tip_motor(q)
    assert moved.isclose(M * plane * ~M, rtol=1e-9, atol=1e-12)


def test_bad_input_raises_clear_errors(tmp_path):
    chain = Chain.from_urdf(str(DATA / "six_r.urdf"))
    with pytest.raises(ValueError, match=r"expected shape \(6,\) or \(N,6\).*got \(5,\)"):
        chain.fk(np.zeros(5))
    with pytest.raises(ValueError, match="NaN"):
        chain.fk([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="NaN"):
        chain.jacobian_batch(np.full((3, 6), np.inf))
    with pytest.raises(ValueError, match=r"\(N,6\)"):
        chain.fk_batch(np.zeros(6))
    with pytest.raises(ValueError, match="x_tip"):
        chain.point_jacobian(np.zeros(6), [1, 2])
    with pytest.raises(ValueError, match=r"out: expected .*\(4,4\)"):
        chain.fk(np.zeros(6), out=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="not found"):
        Chain.from_urdf(str(tmp_path / "missing.urdf"))
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(ValueError, match="not well-formed"):
        Chain.from_urdf(str(bad))
    loop = ("<robot name='r'><link name='a'/><link name='b'/>"
            "<joint name='j1' type='fixed'><parent link='a'/><child link='b'/></joint>"
            "<joint name='j2' type='fixed'><parent link='b'/><child link='a'/></joint></robot>")
    with pytest.raises(ValueError, match="loop"):
        Chain.from_urdf_string(loop)
    with pytest.raises(ValueError, match="no path from base link 'side' to tip link 'tool'"):
        Chain.from_urdf(str(DATA / "tree_rpr.urdf"), tip="tool", base="side")
    with pytest.raises(ValueError, match="unknown joint type 'ball'"):
        Chain.from_urdf_string("<robot name='r'><link name='a'/><link name='b'/>"
                               "<joint name='j' type='ball'><parent link='a'/><child link='b'/></joint></robot>")
    with pytest.raises(ValueError, match="convention"):
        Chain.from_dh([[0, 0, 0, 0]], convention="craig")
    with pytest.raises(ValueError, match=r"\(n,4\)"):
        Chain.from_dh([[0, 0, 0]])
    with pytest.raises(ValueError, match="not a line"):
        Chain.from_lines([Multivector({"e12": 1.0, "e1i": 1.0, "e3i": 0.5})])  # moment not normal to e3
    with pytest.raises(ValueError, match=r"shape \(4,4\)"):
        chain.ik(np.eye(3))


def test_ik_success_rate_and_time(robot, rng):
    """>= 99 % on random reachable poses (fk of random q within the limits);
    1000 poses per robot (well under a second each)."""
    name, chain, _, _ = robot
    Q = _random_q(chain, rng, 1000)
    ok, times = 0, []
    for i, q in enumerate(Q):
        T = chain.fk(q)
        t0 = time.perf_counter()
        r = chain.ik(T, seed=i)
        times.append(time.perf_counter() - t0)
        if r.converged:
            ok += 1
            np.testing.assert_allclose(chain.fk(r.q), T, atol=1e-5)  # independent: fk of the answer
            assert np.all(r.q >= chain.lower) and np.all(r.q <= chain.upper)
            assert r.residual < 2e-6
    print(f"\n{name}: IK success {ok}/{len(Q)}, median {np.median(times) * 1e6:.0f} us")
    assert ok >= 0.99 * len(Q)


def test_ik_position_only_and_unreachable():
    chain = Chain.from_urdf(str(DATA / "six_r.urdf"))
    target = chain.fk(np.full(6, 0.3))[:3, 3]
    r = chain.ik(target, position_only=True)
    assert r.converged and np.linalg.norm(chain.fk(r.q)[:3, 3] - target) < 1e-6
    far = chain.ik([5.0, 0, 0], position_only=True, max_attempts=2)
    assert not far.converged and far.position_error > 3


def test_batch_out_arrays_are_filled_in_place(rng):
    chain = Chain.from_urdf(str(DATA / "six_r.urdf"))
    Q = rng.uniform(-2, 2, (3000, chain.dof))
    T, J = np.empty((3000, 4, 4)), np.empty((3000, 6, chain.dof))
    assert chain.fk_batch(Q, out=T) is T and chain.jacobian_batch(Q, out=J) is J
    np.testing.assert_allclose(T, chain.fk_batch(Q), rtol=0, atol=0)
    np.testing.assert_allclose(J, chain.jacobian_batch(Q), rtol=0, atol=0)
    with pytest.raises(ValueError, match=r"\(3000,4,4\)"):
        chain.fk_batch(Q, out=np.empty((3000, 4, 3)))
    with pytest.raises(ValueError, match="float64"):
        chain.jacobian_batch(Q, out=np.empty((3000, 6, chain.dof), np.float32))
