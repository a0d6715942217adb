"""cgakin.ik.UrArm against independent truths: Pinocchio on example-robot-data's UR3,
UR5 and UR10 URDFs (the flange pose of every answer), and the solution sets of EAIK
(subproblem decomposition, `eaik`) and ik-geo (`ik-geo`) on the same poses.  The
oracles are required: a missing one fails, never skips."""
import pickle

import numpy as np
import pytest
from eaik.IK_DH import DhRobot  # the oracles: a missing one is a failure
import ik_geo

from cgakin.ik import REACH_VERDICTS, UrArm
from test_kinematics import _erd_path

TWO_PI = 2.0 * np.pi
URDFS = {"ur3": "ur_description/urdf/ur3_robot.urdf", "ur5": "ur_description/urdf/ur5_robot.urdf",
         "ur10": "ur_description/urdf/ur10_robot.urdf"}
RZ_PI = np.diag([-1.0, -1.0, 1.0, 1.0])  # the URDF's base is DH frame 0 turned by pi about z


def _wrap(x):
    return np.pi - np.mod(np.pi - np.asarray(x), TWO_PI)


def _gap(a, b):
    return float(np.max(np.abs(_wrap(np.asarray(a) - np.asarray(b)))))


def _same_set(A, B, tol=1e-8):
    """Every row of A is within tol (mod 2 pi) of a row of B and vice versa."""
    return (all(min((_gap(a, b) for b in B), default=np.inf) < tol for a in A)
            and all(min((_gap(a, b) for a in A), default=np.inf) < tol for b in B))


def _dh(arm):
    p = arm.parameters
    return (np.array([np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0]), np.array([0, p["a2"], p["a3"], 0, 0, 0]),
            np.array([p["d1"], 0, 0, p["d4"], p["d5"], p["d6"]]))


@pytest.mark.parametrize("name", sorted(URDFS))
def test_every_answer_reproduces_the_urdf_pose_in_pinocchio(name):
    """Pinocchio's fk of the URDF = RZ_PI^-1 UrArm.fk F^-1 (a fixed tool offset F), then
    for 2000 random q: ik of the DH pose holds q, and Pinocchio's fk of every answer is
    the URDF pose to 1e-10."""
    import pinocchio as pin

    path = _erd_path(URDFS[name])
    assert path is not None, f"example-robot-data's {URDFS[name]} not found"
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    fid = model.getFrameId("ee_link")
    arm = UrArm.preset(name)

    def urdf_pose(q):
        pin.framesForwardKinematics(model, data, np.asarray(q, float))
        return data.oMf[fid].homogeneous.copy()

    F = np.linalg.inv(RZ_PI @ urdf_pose(np.zeros(6))) @ arm.fk(np.zeros(6))
    rng = np.random.default_rng(5)
    for q in rng.uniform(-np.pi, np.pi, (2000, 6)):
        Tu = urdf_pose(q)
        T = RZ_PI @ Tu @ F
        np.testing.assert_allclose(T, arm.fk(q), atol=1e-11)  # the published table is the URDF's geometry
        r = arm.ik(T)
        assert r.reach in REACH_VERDICTS and r.reach != "unreachable"
        assert min(_gap(q, s) for s in r.solutions) < 1e-7
        for s in r.solutions:
            np.testing.assert_allclose(urdf_pose(s), Tu, atol=1e-10)


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10", "ur5e"])
def test_solution_sets_agree_with_eaik_and_ik_geo(name):
    """The same 1000 poses: cgakin's answers, EAIK's exact ones (not is_LS) and
    ik-geo's exact ones are the same sets (mod 2 pi, 1e-8), including the poses with
    fewer than eight branches.  |sin q5| >= 1e-4: the oracles lose the wrist near its
    singularity (cgakin's verdict there is tested in C++)."""
    arm = UrArm.preset(name)
    alpha, a, d = _dh(arm)
    eaik = DhRobot(alpha, a, d)
    T0 = [np.eye(4)]
    for i in range(6):  # ik-geo's axes H and offsets P at q = 0, from the DH frames
        ca, sa = np.cos(alpha[i]), np.sin(alpha[i])
        T0.append(T0[-1] @ np.array([[1, 0, 0, a[i]], [0, ca, -sa, 0], [0, sa, ca, d[i]], [0, 0, 0, 1.0]]))
    H = np.array([T0[i][:3, 2] for i in range(6)])
    P = np.array([T0[0][:3, 3]] + [T0[i][:3, 3] - T0[i - 1][:3, 3] for i in range(1, 7)])
    RM = T0[6][:3, :3]
    geo = ik_geo.Robot.three_parallel_two_intersecting(H, P)
    rng = np.random.default_rng(9)
    counts = set()
    n = 0
    while n < 1000:
        q = rng.uniform(-np.pi, np.pi, 6)
        if abs(np.sin(q[4])) < 1e-4:
            continue
        n += 1
        T = arm.fk(q)
        mine = arm.ik(T).solutions
        s = eaik.IK(np.ascontiguousarray(T))
        Qe = np.asarray(s.Q, float).reshape(-1, 6)[~np.asarray(s.is_LS, bool).reshape(-1)]
        sols = geo.get_ik((T[:3, :3] @ RM.T).T, T[:3, 3])  # ik-geo 1.0.3 reads the rotation transposed
        Qg = np.array([x[0] for x in sols if not x[1]]).reshape(-1, 6)
        assert _same_set(mine, Qe), (q, mine, Qe)
        assert _same_set(mine, Qg), (q, mine, Qg)
        counts.add(len(mine))
    assert {8, 4} <= counts  # poses of both kinds were compared


def test_batch_equals_single_calls_and_the_arm_pickles():
    arm = UrArm.preset("ur10e")
    rng = np.random.default_rng(2)
    Q = rng.uniform(-np.pi, np.pi, (300, 6))
    T = arm.fk(Q)
    assert T.shape == (300, 4, 4)
    b = arm.ik_batch(T)
    assert b.solutions.shape == (300, 8, 6) and len(b.labels) == 8 and b.labels[0] == "left/up/up"
    for i in range(300):
        r = arm.ik(T[i])
        assert REACH_VERDICTS[b.reach_code[i]] == r.reach
        got = b.solutions[i][b.valid[i]]
        assert _same_set(got, r.solutions, 0.0 + 1e-15)
        for lab, s in zip(r.labels, r.solutions):
            np.testing.assert_array_equal(b.solutions[i, b.labels.index(lab)], s)
    arm2 = pickle.loads(pickle.dumps(arm))
    assert arm2.parameters == arm.parameters
    np.testing.assert_array_equal(arm2.fk(Q[:5]), arm.fk(Q[:5]))
    np.testing.assert_allclose(arm.chain().fk(Q[0]), arm.fk(Q[0]), atol=1e-13)


def test_millimetres_give_the_same_angles():
    m, mm = UrArm.preset("ur5"), UrArm(*[v * 1e3 for v in UrArm.preset("ur5").parameters.values()])
    rng = np.random.default_rng(4)
    for q in rng.uniform(-np.pi, np.pi, (200, 6)):
        a, b = m.ik(m.fk(q)), mm.ik(mm.fk(q))
        assert a.labels == b.labels and a.reach == b.reach
        np.testing.assert_allclose(a.solutions, b.solutions, atol=1e-9)


def test_bad_input_raises_value_error():
    arm = UrArm()
    T = arm.fk(np.zeros(6))
    for bad in (T * 2.0, np.full((4, 4), np.nan), T[:3], np.eye(3)):
        with pytest.raises(ValueError):
            arm.ik(bad)
    with pytest.raises(ValueError):
        arm.ik_batch(T)  # (4,4) is not (N,4,4)
    with pytest.raises(ValueError):
        UrArm(a2=0.0)
    with pytest.raises(ValueError):
        UrArm.preset("ur7")
    with pytest.raises(ValueError):
        UrArm(limits=(np.zeros(6), -np.ones(6)))
    with pytest.raises(ValueError):
        arm.fk(np.zeros(5))
